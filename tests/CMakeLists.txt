include(GoogleTest)

# Test programs compile at -O1 in a Release build: their own code is set-up and assertions, the
# work they test runs in the libraries at -O3, and -O1 compiles a test file in about 60 % of the
# time (CI builds every one of them from scratch). Benchmarks keep the build type's flags.
function(canyon_test_program target)
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# Unit tests: every tests/unit/*.cpp goes into one GoogleTest binary.
file(GLOB CANYON_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(canyon_unit_tests ${CANYON_UNIT_TEST_SOURCES})
canyon_test_program(canyon_unit_tests)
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
