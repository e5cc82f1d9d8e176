# GeographicLib and SuiteSparse 5.12 ship no usable CMake config on Debian 12: find them by hand
# and name them canyon::geographiclib, canyon::cholmod, canyon::spqr, canyon::suitesparseconfig.
# canyon's own build includes this file, and so does the installed package (canyonConfig.cmake),
# because the static solver libraries carry these as link dependencies.
if(NOT TARGET canyon::geographiclib)
  find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/Geocentric.hpp REQUIRED)
  find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
  add_library(canyon::geographiclib UNKNOWN IMPORTED)
  set_target_properties(canyon::geographiclib PROPERTIES
    IMPORTED_LOCATION "${GEOGRAPHICLIB_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${GEOGRAPHICLIB_INCLUDE_DIR}")
endif()

if(NOT TARGET canyon::cholmod)
  find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  foreach(lib cholmod spqr suitesparseconfig)
    string(TOUPPER ${lib} LIBU)
    find_library(SUITESPARSE_${LIBU}_LIBRARY NAMES ${lib} REQUIRED)
    add_library(canyon::${lib} UNKNOWN IMPORTED)
    set_target_properties(canyon::${lib} PROPERTIES
      IMPORTED_LOCATION "${SUITESPARSE_${LIBU}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}")
  endforeach()
endif()
