# The solver: plain C++17, no DDS, no I/O threads. Five libraries, one per layer (docs/architecture.md);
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
#   canyon_storage     (canyon::storage)     SQLite databases and statements, owned (solver/storage/)
include(GNUInstallDirs)

function(canyon_solver_library name alias)
  set(sources "")
  foreach(glob ${ARGN})
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${glob})
    list(APPEND sources ${found})
  endforeach()
  add_library(${name} STATIC ${sources})
  add_library(${alias} ALIAS ${name})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CANYON_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/canyon>)
  string(REPLACE "canyon::" "" export_name ${alias})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name})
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

# SQLite, owned: the server's journal and canyon-record's database (not part of the installed package).
canyon_solver_library(canyon_storage canyon::storage storage/*.cpp)
target_link_libraries(canyon_storage PUBLIC SQLite::SQLite3 PRIVATE fmt::fmt)

# The installed package (docs/library.md): the four libraries, their headers under
# include/canyon/solver/, a CMake package config (find_package(canyon)) and a pkg-config file.
include(CMakePackageConfigHelpers)
set(CANYON_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/canyon)
install(TARGETS canyon_gnss canyon_solver canyon_log canyon_evaluation EXPORT canyonTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/canyon/solver
        FILES_MATCHING PATTERN "*.h" PATTERN "package" EXCLUDE)
install(EXPORT canyonTargets NAMESPACE canyon:: DESTINATION ${CANYON_PACKAGE_DIR})
configure_package_config_file(package/canyonConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/canyonConfig.cmake
                              INSTALL_DESTINATION ${CANYON_PACKAGE_DIR})
# Before 1.0 a minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/canyonConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/canyonConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/canyonConfigVersion.cmake
              package/canyon_third_party.cmake
        DESTINATION ${CANYON_PACKAGE_DIR})
set(CANYON_PC_THIRD_PARTY_LIBS "")
foreach(library ${SUITESPARSE_SPQR_LIBRARY} ${SUITESPARSE_CHOLMOD_LIBRARY} ${SUITESPARSE_SUITESPARSECONFIG_LIBRARY}
        ${GEOGRAPHICLIB_LIBRARY})
  get_filename_component(library_dir ${library} DIRECTORY)
  get_filename_component(library_name ${library} NAME_WE)
  string(REGEX REPLACE "^lib" "" library_name ${library_name})
  string(APPEND CANYON_PC_THIRD_PARTY_LIBS " -L${library_dir} -l${library_name}")
endforeach()
configure_file(package/canyon.pc.in ${CMAKE_CURRENT_BINARY_DIR}/canyon.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/canyon.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
