# canyon-replay: streams a canonical log into canyon-server over DDS.
if(TARGET canyon_client_common AND TARGET canyon_ctl)
  add_executable(canyon-replay main.cpp)
  target_link_libraries(canyon-replay PRIVATE canyon_client_common canyon_ctl CLI11::CLI11 fmt::fmt)
  install(TARGETS canyon-replay)
endif()
