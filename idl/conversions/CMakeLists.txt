# libcanyon_wire_conversions: the solver's measurement types to and from their wire samples, the
# checks a received sample passes (Decoded<T>), the Diagnostic of a refused one, and the wire codes
# of the solver's enums (systems, refusals). The one place that knows both the contract and the
# solver; the server and the DDS clients link it.
file(GLOB CANYON_WIRE_CONVERSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(canyon_wire_conversions STATIC ${CANYON_WIRE_CONVERSION_SOURCES})
target_link_libraries(canyon_wire_conversions PUBLIC canyon_wire canyon::gnss canyon::log fmt::fmt)
set_target_properties(canyon_wire_conversions PROPERTIES POSITION_INDEPENDENT_CODE ON)
