add_executable(canyon-offline main.cpp outage_report.cpp)
target_link_libraries(canyon-offline PRIVATE canyon::evaluation CLI11::CLI11 fmt::fmt)
install(TARGETS canyon-offline)
