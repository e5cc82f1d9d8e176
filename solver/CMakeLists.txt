# The solver: plain C++17, no DDS, no I/O threads. Four libraries, one per layer (docs/architecture.md);
# sources are globbed per folder so that adding a model is adding a file.
#   canyon_gnss        (canyon::gnss)        time, measurements, geodesy, refusals and the GNSS models
#                                            (solver/*.cpp, solver/gnss/): systems, signals, broadcast
#                                            ephemerides, ionosphere and troposphere, SPP, weighting
#   canyon_solver      (canyon::solver)      estimation: the vocabulary (solver/core/: factor, robust
#                                            loss, state layout, smoother interface, options), the
#                                            factors, the sparse and incremental smoothers, the EKF and
#                                            the estimators (solver/estimation/)
#   canyon_log         (canyon::log)         the canonical log format: reading, writing, checks
#   canyon_evaluation  (canyon::evaluation)  recordings, the offline runner, statistics, CSV tables
function(canyon_solver_library name alias)
  set(sources "")
  foreach(glob ${ARGN})
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${glob})
    list(APPEND sources ${found})
  endforeach()
  add_library(${name} STATIC ${sources})
  add_library(${alias} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${CANYON_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

canyon_solver_library(canyon_gnss canyon::gnss *.cpp gnss/*.cpp)
target_link_libraries(canyon_gnss PUBLIC Eigen3::Eigen fmt::fmt PRIVATE canyon::geographiclib)

canyon_solver_library(canyon_solver canyon::solver
  ins/*.cpp core/*.cpp factors/*.cpp sparse/*.cpp incremental/*.cpp estimation/*.cpp)
target_link_libraries(canyon_solver
  PUBLIC canyon_gnss Eigen3::Eigen fmt::fmt yaml-cpp
  PRIVATE canyon::spqr canyon::cholmod canyon::suitesparseconfig)

canyon_solver_library(canyon_log canyon::log log/*.cpp)
target_link_libraries(canyon_log PUBLIC canyon_gnss fmt::fmt)

canyon_solver_library(canyon_evaluation canyon::evaluation evaluation/*.cpp)
target_link_libraries(canyon_evaluation PUBLIC canyon_solver canyon_log fmt::fmt)
