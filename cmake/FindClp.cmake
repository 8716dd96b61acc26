# FindClp
# -------
# COIN-OR Clp (Debian: coinor-libclp-dev), found through its pkg-config file clp.pc.
#
# Provides the imported target Clp::Clp and Clp_FOUND.

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
    pkg_check_modules(PC_CLP QUIET IMPORTED_TARGET clp)
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Clp
    REQUIRED_VARS PC_CLP_FOUND
    VERSION_VAR PC_CLP_VERSION)

if(Clp_FOUND AND NOT TARGET Clp::Clp)
    add_library(Clp::Clp INTERFACE IMPORTED)
    target_link_libraries(Clp::Clp INTERFACE PkgConfig::PC_CLP)
endif()
