# FindLpSolve
# -----------
# Finds lp_solve 5.5 as Debian ships it (liblpsolve55-dev): a static archive
# /usr/lib/liblpsolve55.a with headers under <lpsolve/lp_lib.h>. The archive
# needs colamd (SuiteSparse), libdl and libm at link time.
#
# Provides the imported target LpSolve::LpSolve and LpSolve_FOUND.

find_path(LpSolve_INCLUDE_DIR NAMES lpsolve/lp_lib.h)
find_library(LpSolve_LIBRARY NAMES liblpsolve55.a lpsolve55)
find_library(LpSolve_COLAMD_LIBRARY NAMES colamd)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(LpSolve
    REQUIRED_VARS LpSolve_LIBRARY LpSolve_INCLUDE_DIR LpSolve_COLAMD_LIBRARY)

if(LpSolve_FOUND AND NOT TARGET LpSolve::LpSolve)
    add_library(LpSolve::LpSolve UNKNOWN IMPORTED)
    set_target_properties(LpSolve::LpSolve PROPERTIES
        IMPORTED_LOCATION "${LpSolve_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${LpSolve_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${LpSolve_COLAMD_LIBRARY};${CMAKE_DL_LIBS};m")
endif()
mark_as_advanced(LpSolve_INCLUDE_DIR LpSolve_LIBRARY LpSolve_COLAMD_LIBRARY)
