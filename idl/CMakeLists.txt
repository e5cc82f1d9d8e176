# libcanyon_wire: canyon's DDS wire contract (C types generated from canyon.idl by idlc) and the
# thin C++ layer over the Cyclone DDS C API (participant, topics, readers, writers, QoS presets,
# the bundled loopback-only config). It knows nothing of the solver: the conversions between wire
# samples and the solver's types are conversions/ (canyon_wire_conversions).

# Generated files land in <build>/idl/idl/canyon.{c,h}, so code includes "idl/canyon.h" like any
# other header of the repository.
idlc_generate(TARGET canyon_idl
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/canyon.idl
  BASE_DIR ${CANYON_SOURCE_DIR})
get_target_property(CANYON_IDL_GENERATED canyon_idl INTERFACE_SOURCES)

file(GLOB CANYON_WIRE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The generated sources are compiled here only (not linked through the INTERFACE target, which
# would compile them again into every consumer).
add_library(canyon_wire STATIC ${CANYON_WIRE_SOURCES} ${CANYON_IDL_GENERATED})
add_dependencies(canyon_wire canyon_idl_generate)
target_include_directories(canyon_wire PUBLIC ${CANYON_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(canyon_wire PUBLIC CycloneDDS::ddsc)
set_target_properties(canyon_wire PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
set(CANYON_DDS_CONFIG_FILE ${CANYON_SOURCE_DIR}/config/cyclonedds-loopback.xml)
target_compile_definitions(canyon_wire PRIVATE
  CANYON_DDS_CONFIG_SOURCE_PATH="${CANYON_DDS_CONFIG_FILE}"
  CANYON_DDS_CONFIG_INSTALL_SUFFIX="${CMAKE_INSTALL_DATADIR}/canyon/cyclonedds-loopback.xml")
install(FILES ${CANYON_DDS_CONFIG_FILE} DESTINATION ${CMAKE_INSTALL_DATADIR}/canyon)

add_subdirectory(conversions)
