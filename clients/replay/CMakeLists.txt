# canyon-replay: streams a canonical log into canyon-server over DDS.
if(TARGET canyon_client_common)
  add_executable(canyon-replay main.cpp)
  target_link_libraries(canyon-replay PRIVATE canyon_client_common CLI11::CLI11 fmt::fmt)
  install(TARGETS canyon-replay)
endif()
