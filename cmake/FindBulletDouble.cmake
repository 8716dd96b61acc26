# FindBulletDouble
# ----------------
# Finds Bullet's collision library in double precision as Debian ships it (libbullet-dev:
# libBulletCollision-float64 and libLinearMath-float64, headers under /usr/include/bullet).
# Double precision matters here: clearances are checked to 1e-6 m, and single precision
# leaves ~1e-7 relative on every transform.
#
# Provides the imported target Bullet::CollisionDouble (with BT_USE_DOUBLE_PRECISION) and
# BulletDouble_FOUND.

find_path(BulletDouble_INCLUDE_DIR NAMES btBulletCollisionCommon.h PATH_SUFFIXES bullet)
find_library(BulletDouble_COLLISION_LIBRARY NAMES BulletCollision-float64)
find_library(BulletDouble_LINEARMATH_LIBRARY NAMES LinearMath-float64)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(BulletDouble
    REQUIRED_VARS BulletDouble_COLLISION_LIBRARY BulletDouble_LINEARMATH_LIBRARY
                  BulletDouble_INCLUDE_DIR)

if(BulletDouble_FOUND AND NOT TARGET Bullet::CollisionDouble)
    add_library(Bullet::CollisionDouble UNKNOWN IMPORTED)
    set_target_properties(Bullet::CollisionDouble PROPERTIES
        IMPORTED_LOCATION "${BulletDouble_COLLISION_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${BulletDouble_INCLUDE_DIR}"
        INTERFACE_COMPILE_DEFINITIONS "BT_USE_DOUBLE_PRECISION"
        INTERFACE_LINK_LIBRARIES "${BulletDouble_LINEARMATH_LIBRARY}")
endif()
mark_as_advanced(BulletDouble_INCLUDE_DIR BulletDouble_COLLISION_LIBRARY
                 BulletDouble_LINEARMATH_LIBRARY)
