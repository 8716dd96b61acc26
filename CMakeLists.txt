cmake_minimum_required(VERSION 3.25)
project(MaxLoad VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Maximum load carrying capacity of mobile manipulators")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(MAXLOAD_BUILD_TESTS "Build the tests" ON)
# OFF: the engine (core), maxload-cli and the tests that need no Qt, for a server or a cluster
# node with only Eigen, lp_solve, Clp, Bullet and nlohmann-json installed.
option(MAXLOAD_GUI "Build the desktop app, its widgets and the Qt test suites (Qt 6.4)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(LpSolve REQUIRED)
find_package(Clp 1.17 REQUIRED)
find_package(Threads REQUIRED)
find_package(BulletDouble REQUIRED)
find_package(urdfdom REQUIRED) # liburdfdom-dev: the URDF importer (core/urdf)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt) # coinor-libipopt-dev: core/refine
find_package(assimp REQUIRED)  # libassimp-dev: a URDF's collision meshes (core/urdf/MeshFile)
if(MAXLOAD_GUI)
    find_package(Qt6 6.4 REQUIRED COMPONENTS Core Widgets Charts Svg Test 3DCore 3DRender 3DExtras)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

add_subdirectory(core)
add_subdirectory(app)
if(MAXLOAD_GUI)
    add_subdirectory(widgets)
    add_subdirectory(tools)
endif()
add_subdirectory(packaging)
message(STATUS "MaxLoad: desktop app and Qt test suites ${MAXLOAD_GUI} (MAXLOAD_GUI)")

if(MAXLOAD_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
