# canyon-record: writes a canyon-server's outputs (DDS) as a recording for canyon-eval
# (docs/recording-format.md), optionally also as SQLite (Debian's libsqlite3).
if(TARGET canyon_wire)
  file(GLOB CANYON_RECORD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(REMOVE_ITEM CANYON_RECORD_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_library(canyon_record STATIC ${CANYON_RECORD_SOURCES})
  target_include_directories(canyon_record PUBLIC ${CANYON_SOURCE_DIR})
  target_link_libraries(canyon_record PUBLIC canyon_client_common canyon::evaluation canyon::storage fmt::fmt)

  add_executable(canyon-record main.cpp)
  target_link_libraries(canyon-record PRIVATE canyon_record CLI11::CLI11)
  install(TARGETS canyon-record)
endif()
