# A project outside canyon's tree that uses the installed library: docs/library.md shows it.
cmake_minimum_required(VERSION 3.22)
project(fgo_tc_on_a_log LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(canyon 0.1 REQUIRED)
add_executable(fgo_tc_on_a_log fgo_tc_on_a_log.cpp)
target_link_libraries(fgo_tc_on_a_log PRIVATE canyon::solver canyon::log)
