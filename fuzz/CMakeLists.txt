# libFuzzer targets of the scene reader, the URDF importer, its mesh reader and the expression evaluator, built with clang and
# AddressSanitizer + UndefinedBehaviorSanitizer. A project of its own, since the main build
# may use g++: tools/fuzz.sh configures it, builds it and runs each target for a bounded time.
cmake_minimum_required(VERSION 3.20)
project(maxload_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/../cmake)
find_package(BulletDouble REQUIRED) # the hulls of a URDF's meshes, their overlaps at zero

set(SANITIZERS address,undefined)
set(CORE ${CMAKE_CURRENT_SOURCE_DIR}/../core)
# the loader and what it builds (the robot model), instrumented for coverage
add_library(fuzz_scene_core STATIC
    ${CORE}/model/RobotModel.cpp
    ${CORE}/model/Scenario.cpp
    ${CORE}/scene/Expression.cpp
    ${CORE}/scene/SceneLoader.cpp
    ${CORE}/scene/SceneText.cpp
    ${CORE}/scene/SceneOverride.cpp
    ${CORE}/scene/ReadJoints.cpp
    ${CORE}/scene/ReadTask.cpp
    ${CORE}/scene/ReadSolver.cpp
    ${CORE}/scene/ReadGeometry.cpp
    ${CORE}/scene/ReadBase.cpp
    ${CORE}/scene/ReadStability.cpp
    ${CORE}/scene/ReadRobot.cpp
    ${CORE}/urdf/UrdfImporter.cpp
    ${CORE}/urdf/MeshFile.cpp
    ${CORE}/geometry/ConvexHull.cpp
    ${CORE}/geometry/CollisionWorld.cpp
    ${CORE}/io/InputFile.cpp
    ${CORE}/support/Format.cpp
)
target_include_directories(fuzz_scene_core PUBLIC ${CORE})
target_link_libraries(fuzz_scene_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                             urdfdom::urdfdom_model assimp::assimp
                                             Bullet::CollisionDouble)
target_compile_options(fuzz_scene_core PUBLIC -g -O1 -fno-omit-frame-pointer
                       -fsanitize=fuzzer-no-link,${SANITIZERS} -fno-sanitize-recover=all)
target_link_options(fuzz_scene_core PUBLIC -fsanitize=fuzzer,${SANITIZERS})

foreach(target fuzz_scene fuzz_urdf fuzz_expression fuzz_mesh)
    add_executable(${target} ${target}.cpp)
    target_link_libraries(${target} PRIVATE fuzz_scene_core)
endforeach()
