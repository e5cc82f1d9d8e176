# canyon-server's tests.
#   canyon_server_core_tests   the server's logic without DDS: time alignment, sessions against
#                              the offline runner, late-epoch insertion, control, options.
#   canyon_integration_tests   the real canyon-server process over DDS on the loopback config:
#                              ctest starts and stops it (each test spawns its own server with a
#                              test-specific domain and a partition of its own, and stops it with
#                              SIGTERM, expecting exit code 0).
# Domain: $CANYON_INTEGRATION_DOMAIN or 43.
if(TARGET canyon-server AND TARGET canyon-replay AND TARGET canyon_sim AND TARGET canyon_client_common)
  find_package(Threads REQUIRED)

  add_library(canyon_integration_support STATIC support/simulated_drive.cpp support/smoothed_states.cpp)
  canyon_test_program(canyon_integration_support)
  target_include_directories(canyon_integration_support PUBLIC ${CANYON_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(canyon_integration_support PUBLIC canyon_sim canyon::evaluation)

  file(GLOB CANYON_SERVER_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
  add_executable(canyon_server_core_tests ${CANYON_SERVER_CORE_TEST_SOURCES})
  canyon_test_program(canyon_server_core_tests)
  target_link_libraries(canyon_server_core_tests PRIVATE canyon_server_core canyon_client_common canyon_integration_support
                        SQLite::SQLite3 GTest::gtest GTest::gtest_main)
  target_compile_definitions(canyon_server_core_tests PRIVATE CANYON_CONFIG_DIR="${CANYON_SOURCE_DIR}/config")
  gtest_discover_tests(canyon_server_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

  file(GLOB CANYON_INTEGRATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/over_dds/*.cpp)
  add_executable(canyon_integration_tests ${CANYON_INTEGRATION_TEST_SOURCES})
  canyon_test_program(canyon_integration_tests)
  target_link_libraries(canyon_integration_tests PRIVATE canyon_client_common canyon_server_core
                        canyon_integration_support GTest::gtest Threads::Threads)
  target_compile_definitions(canyon_integration_tests PRIVATE
    CANYON_SERVER_EXE="$<TARGET_FILE:canyon-server>"
    CANYON_REPLAY_EXE="$<TARGET_FILE:canyon-replay>"
    CANYON_CONFIG_DIR="${CANYON_SOURCE_DIR}/config")
  add_dependencies(canyon_integration_tests canyon-server canyon-replay)
  gtest_discover_tests(canyon_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# canyon-bench-server: the server's latency and throughput benchmark (docs/performance.md, "## Server").
if(CANYON_BUILD_BENCHMARKS AND TARGET canyon-server AND TARGET canyon_sim AND TARGET canyon_client_common)
  add_executable(canyon-bench-server bench/bench_server_main.cpp over_dds/server_process.cpp)
  target_include_directories(canyon-bench-server PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(canyon-bench-server PRIVATE canyon_client_common canyon_server_core canyon_sim CLI11::CLI11)
  target_compile_definitions(canyon-bench-server PRIVATE CANYON_SERVER_EXE="$<TARGET_FILE:canyon-server>")
  add_dependencies(canyon-bench-server canyon-server)
endif()

# canyon-bench-journal: the cost of the server's input journal per GNSS step (docs/performance.md).
if(CANYON_BUILD_BENCHMARKS AND TARGET canyon_server_core)
  find_package(benchmark REQUIRED)
  add_executable(canyon-bench-journal bench/bench_journal_main.cpp)
  target_link_libraries(canyon-bench-journal PRIVATE canyon_server_core benchmark::benchmark)
endif()

