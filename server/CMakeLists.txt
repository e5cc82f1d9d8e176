# canyon-server: the DDS server. canyon_server_core holds everything but main() (the time
# aligner, the per-vehicle sessions, the wire outputs and the DDS loop), so tests can drive it.
file(GLOB CANYON_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CANYON_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(canyon_server_core STATIC ${CANYON_SERVER_SOURCES})
target_include_directories(canyon_server_core PUBLIC ${CANYON_SOURCE_DIR})
find_package(ZLIB REQUIRED)  # CRC-32 of the journal's rows
target_link_libraries(canyon_server_core PUBLIC canyon_wire_conversions canyon::solver canyon::log yaml-cpp fmt::fmt spdlog::spdlog
                      PRIVATE canyon::storage ZLIB::ZLIB)

add_executable(canyon-server main.cpp)
target_link_libraries(canyon-server PRIVATE canyon_server_core CLI11::CLI11)
install(TARGETS canyon-server)
