# canyon-xcdr1-bridge: relays canyon's topics between canyon (XCDR2, @appendable types) and DDS
# peers that speak only XCDR1, such as Fast DDS 2.9 (docs/dds.md, "Other DDS implementations").
# Its XCDR1 side uses a twin of canyon.idl with the structs @final, generated at build time.
if(TARGET canyon_wire)
  find_program(CANYON_IDLC idlc REQUIRED)  # Debian's cyclonedds-tools, as for canyon.idl
  set(twin_dir ${CMAKE_CURRENT_BINARY_DIR}/xcdr1)
  add_custom_command(
    OUTPUT ${twin_dir}/canyon_xcdr1.c ${twin_dir}/canyon_xcdr1.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${twin_dir}
    COMMAND ${CMAKE_COMMAND} -DIN=${CANYON_SOURCE_DIR}/idl/canyon.idl -DOUT=${twin_dir}/canyon_xcdr1.idl
            -P ${CMAKE_CURRENT_SOURCE_DIR}/final_idl.cmake
    COMMAND ${CANYON_IDLC} -o ${twin_dir} ${twin_dir}/canyon_xcdr1.idl
    COMMAND ${CMAKE_COMMAND} -DFILE=${twin_dir}/canyon_xcdr1.c -P ${CMAKE_CURRENT_SOURCE_DIR}/type_names.cmake
    DEPENDS ${CANYON_SOURCE_DIR}/idl/canyon.idl final_idl.cmake type_names.cmake
    COMMENT "idlc: the XCDR1 (@final) twin of idl/canyon.idl")

  add_executable(canyon-xcdr1-bridge main.cpp relay.cpp ${twin_dir}/canyon_xcdr1.c)
  target_include_directories(canyon-xcdr1-bridge PRIVATE ${twin_dir})
  target_link_libraries(canyon-xcdr1-bridge PRIVATE canyon_client_common CLI11::CLI11 fmt::fmt)
  install(TARGETS canyon-xcdr1-bridge)
endif()
