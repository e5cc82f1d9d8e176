include(GoogleTest)

# Unit tests: every tests/unit/*.cpp goes into one GoogleTest binary.
file(GLOB CANYON_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(canyon_unit_tests ${CANYON_UNIT_TEST_SOURCES})
target_link_libraries(canyon_unit_tests PRIVATE canyon::solver canyon::evaluation canyon_adapters GTest::gtest GTest::gtest_main)
# Test-only programs and libraries from clients/ (simulator) link here when they exist.
if(TARGET canyon_sim)
  target_link_libraries(canyon_unit_tests PRIVATE canyon_sim)
endif()
target_compile_definitions(canyon_unit_tests PRIVATE
  CANYON_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CANYON_CONFIG_DIR="${CANYON_SOURCE_DIR}/config"
  CANYON_SHARED_DATA_DEFAULT="${CANYON_SOURCE_DIR}/../shared/data"
  CANYON_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(canyon_unit_tests DISCOVERY_TIMEOUT 60)

# Further suites (accuracy, integration over DDS, benchmarks) add their own folders.
file(GLOB CANYON_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${CANYON_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
