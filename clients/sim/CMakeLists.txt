# canyon_sim: the deterministic urban-canyon simulator as a library (tests and benchmarks call
# simulate() directly), and canyon-sim, the program that writes its log.
file(GLOB CANYON_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CANYON_SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(canyon_sim STATIC ${CANYON_SIM_SOURCES})
target_include_directories(canyon_sim PUBLIC ${CANYON_SOURCE_DIR})
target_link_libraries(canyon_sim PUBLIC canyon::gnss canyon::log yaml-cpp fmt::fmt)
# Where the bundled scenarios live, for tests and tools that load them.
target_compile_definitions(canyon_sim PUBLIC CANYON_SCENARIO_DIR="${CANYON_SOURCE_DIR}/config/scenarios")

add_executable(canyon-sim main.cpp)
target_link_libraries(canyon-sim PRIVATE canyon_sim CLI11::CLI11)
install(TARGETS canyon-sim)
