# canyon-rinex2log: RINEX 3 observation + navigation files -> canonical log.
add_executable(canyon-rinex2log main.cpp)
target_link_libraries(canyon-rinex2log PRIVATE canyon_adapters canyon::log CLI11::CLI11 fmt::fmt)
install(TARGETS canyon-rinex2log)
