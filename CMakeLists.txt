cmake_minimum_required(VERSION 3.22)
project(canyon VERSION 0.1.0 LANGUAGES C CXX)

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

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CANYON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CANYON_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Every library the targets link is instrumented for coverage and checked by the sanitizers.
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# GeographicLib and SuiteSparse 5.12 ship no usable CMake config on Debian 12: find them by hand.
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/Geocentric.hpp REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
add_library(canyon::geographiclib UNKNOWN IMPORTED)
set_target_properties(canyon::geographiclib PROPERTIES
  IMPORTED_LOCATION "${GEOGRAPHICLIB_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${GEOGRAPHICLIB_INCLUDE_DIR}")

find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod spqr suitesparseconfig)
  string(TOUPPER ${lib} LIBU)
  find_library(SUITESPARSE_${LIBU}_LIBRARY NAMES ${lib} REQUIRED)
  add_library(canyon::${lib} UNKNOWN IMPORTED)
  set_target_properties(canyon::${lib} PROPERTIES
    IMPORTED_LOCATION "${SUITESPARSE_${LIBU}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}")
endforeach()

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
