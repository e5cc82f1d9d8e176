# canyon-ubx2log: u-blox UBX (+ IMU CSV with RTKLIB time tags, + RTKLIB .pos) -> canonical log.
add_executable(canyon-ubx2log main.cpp byte_source.cpp conversion_report.cpp)
target_link_libraries(canyon-ubx2log PRIVATE canyon_adapters canyon::log CLI11::CLI11 fmt::fmt)
install(TARGETS canyon-ubx2log)
