# canyon_client_common: what the DDS clients (replay, ctl, record) share: streaming a canonical log
# into the server with flow control, tracking the server's epoch acknowledgements, progress output,
# the control client (one ControlRequest out, its replies back) that ctl and replay --resume use,
# and the SIGINT/SIGTERM stop signal of record and xcdr1-bridge.
if(TARGET canyon_wire)
  file(GLOB CANYON_CLIENT_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(canyon_client_common STATIC ${CANYON_CLIENT_COMMON_SOURCES})
  target_include_directories(canyon_client_common PUBLIC ${CANYON_SOURCE_DIR})
  target_link_libraries(canyon_client_common PUBLIC canyon_wire_conversions canyon::log fmt::fmt)
endif()
