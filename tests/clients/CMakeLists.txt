# canyon_client_tests: canyon-ctl and canyon-record over DDS against a fake server in the test
# process, their offline parts (row conversion, append, SQLite) and, when canyon-server,
# canyon-replay and canyon-sim are built, the end-to-end run. DDS only on the bundled loopback
# config; domain $CANYON_CLIENT_TEST_DOMAIN or 71 (the end-to-end test uses the next one).
if(TARGET canyon_wire AND TARGET canyon_ctl AND TARGET canyon_record)
  find_package(Threads REQUIRED)
  file(GLOB CANYON_CLIENT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(canyon_client_tests ${CANYON_CLIENT_TEST_SOURCES})
  canyon_test_program(canyon_client_tests)
  target_link_libraries(canyon_client_tests PRIVATE canyon_ctl canyon_record GTest::gtest Threads::Threads)
  add_dependencies(canyon_client_tests canyon-ctl canyon-record)
  target_compile_definitions(canyon_client_tests PRIVATE
    CANYON_CTL_EXE="$<TARGET_FILE:canyon-ctl>"
    CANYON_RECORD_EXE="$<TARGET_FILE:canyon-record>"
    CANYON_CLIENT_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
  # The end-to-end test (and the canyon-rinex2log one) run only with the programs they need;
  # otherwise they skip and say why.
  foreach(program canyon-server canyon-replay canyon-sim canyon-rinex2log)
    if(TARGET ${program})
      string(TOUPPER ${program} macro)
      string(REPLACE "-" "_" macro ${macro})
      target_compile_definitions(canyon_client_tests PRIVATE ${macro}_EXE="$<TARGET_FILE:${program}>")
      add_dependencies(canyon_client_tests ${program})
    endif()
  endforeach()
  gtest_discover_tests(canyon_client_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS clients)
endif()
