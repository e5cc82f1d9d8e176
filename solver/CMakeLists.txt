# libcanyon_solver: the estimation library (no DDS, no I/O threads). Sources are globbed so
# that adding a model is adding a file.
file(GLOB_RECURSE CANYON_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(canyon_solver STATIC ${CANYON_SOLVER_SOURCES})
add_library(canyon::solver ALIAS canyon_solver)
target_include_directories(canyon_solver PUBLIC ${CANYON_SOURCE_DIR})
target_link_libraries(canyon_solver
  PUBLIC Eigen3::Eigen fmt::fmt yaml-cpp
  PRIVATE canyon::geographiclib canyon::spqr canyon::cholmod canyon::suitesparseconfig)
set_target_properties(canyon_solver PROPERTIES POSITION_INDEPENDENT_CODE ON)
