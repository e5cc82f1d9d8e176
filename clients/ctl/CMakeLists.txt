# canyon-ctl: get/set the window, enable/disable estimators, reset a vehicle and show the server's
# status over DDS (ControlRequest/ControlReply, Status). Needs the DDS layer (CANYON_BUILD_DDS).
if(TARGET canyon_client_common)
  file(GLOB CANYON_CTL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(REMOVE_ITEM CANYON_CTL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_library(canyon_ctl STATIC ${CANYON_CTL_SOURCES})
  target_include_directories(canyon_ctl PUBLIC ${CANYON_SOURCE_DIR})
  target_link_libraries(canyon_ctl PUBLIC canyon_client_common fmt::fmt)

  add_executable(canyon-ctl main.cpp)
  target_link_libraries(canyon-ctl PRIVATE canyon_ctl CLI11::CLI11)
  install(TARGETS canyon-ctl)
endif()
