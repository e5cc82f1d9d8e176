# canyon_dds_tests: the wire contract and the C++ layer over Cyclone DDS. DDS traffic only over
# the bundled loopback config (the test main calls ensureDdsConfig() before anything else).
# Domain: $CANYON_DDS_DOMAIN or 37; every test run uses its own DDS partition.
if(TARGET canyon_wire)
  find_package(Threads REQUIRED)

  # Peer process for the cross-process test: publishes IMU samples, then exits.
  add_executable(canyon_dds_test_publisher imu_publisher_main.cpp)
  target_link_libraries(canyon_dds_test_publisher PRIVATE canyon_wire_conversions)

  file(GLOB CANYON_DDS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(canyon_dds_tests ${CANYON_DDS_TEST_SOURCES} test_main.cpp test_support.cpp)
  target_link_libraries(canyon_dds_tests PRIVATE canyon_wire_conversions GTest::gtest Threads::Threads)
  target_compile_definitions(canyon_dds_tests PRIVATE
    CANYON_DDS_TEST_PUBLISHER="$<TARGET_FILE:canyon_dds_test_publisher>")
  add_dependencies(canyon_dds_tests canyon_dds_test_publisher)
  gtest_discover_tests(canyon_dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)
endif()
