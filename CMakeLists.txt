cmake_minimum_required(VERSION 3.22)
project(canyon VERSION 0.1.0 LANGUAGES C CXX)
# The wire contract's version: the IDL module canyon::v1 (docs/library.md says what breaks it).
set(CANYON_IDL_VERSION 1)

# canyon: GNSS/INS estimation server (EKF and factor-graph smoothing) over Cyclone DDS.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CANYON_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CANYON_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CANYON_BUILD_DDS "Build the DDS server and clients (needs Cyclone DDS)" ON)
option(CANYON_FUZZ "Build the libFuzzer targets with ASan + UBSan (clang; scripts/fuzz)" OFF)
set(CANYON_FUZZ_PREBUILT "" CACHE PATH "With CANYON_FUZZ: a Release build of this tree whose objects the fuzz build links instead of compiling what it does not fuzz")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CANYON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CANYON_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # The code the targets fuzz (the decoders, tests/fuzz/CMakeLists.txt names them) is instrumented
  # for coverage, checked by the sanitizers and optimised (-O1). Everything else the targets only
  # link (the estimators, the server) is built plain and unoptimised: instrumenting it doubled the
  # fuzz build's time for code the fuzzers never run. The sanitizer runtimes are linked into every
  # program; uninstrumented code runs beside them unchecked.
  set(CANYON_FUZZ_INSTRUMENT -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -O1)
  add_compile_options(-O0 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)

include(solver/package/canyon_third_party.cmake)

set(CANYON_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_subdirectory(solver)
if(CANYON_BUILD_DDS)
  find_package(CycloneDDS REQUIRED)
  add_subdirectory(idl)
  add_subdirectory(server)
endif()
add_subdirectory(clients)

if(CANYON_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
elseif(CANYON_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
