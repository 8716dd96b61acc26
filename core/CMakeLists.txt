# The engine: plain C++20 with Eigen, lp_solve, Clp, Bullet, urdfdom, assimp and nlohmann-json. No Qt
# here, so the CLI, the app and the tests all link the same pure library.
add_library(maxload_core STATIC
    model/RobotModel.cpp
    model/Scenario.cpp
    scene/Expression.cpp
    scene/SceneLoader.cpp
    scene/SceneText.cpp
    scene/SceneOverride.cpp
    scene/SceneDiff.cpp
    scene/ReadJoints.cpp
    scene/ReadTask.cpp
    scene/ReadSolver.cpp
    scene/ReadGeometry.cpp
    scene/ReadBase.cpp
    scene/ReadStability.cpp
    scene/ReadRobot.cpp
    scene/UrdfScene.cpp
    scene/BaseConversion.cpp
    urdf/UrdfImporter.cpp
    urdf/MeshFile.cpp
    kinematics/Kinematics.cpp
    dynamics/Dynamics.cpp
    dynamics/ConstrainedDynamics.cpp
    dynamics/GroundReaction.cpp
    trajectory/InitialTrajectory.cpp
    lp/LpSolveModel.cpp
    lp/StaticLdlt.cpp
    lp/InteriorPoint.cpp
    lp/ClpModel.cpp
    lp/LpCertificate.cpp
    lp/LpPolicy.cpp
    sweep/ParameterSweep.cpp
    geometry/CollisionWorld.cpp
    geometry/ConvexHull.cpp
    geometry/Clearance.cpp
    lp/LinearizedProblem.cpp
    transcription/Transcription.cpp
    transcription/Trajectory.cpp
    checks/SolutionChecks.cpp
    checks/Tracking.cpp
    checks/Utilization.cpp
    checks/ActiveSet.cpp
    constraints/ConstraintFamily.cpp
    constraints/TorqueWindows.cpp
    constraints/ClearanceRows.cpp
    constraints/JointLimits.cpp
    constraints/NoSlipRows.cpp
    constraints/StabilityRows.cpp
    constraints/EndState.cpp
    ilp/IlpSolver.cpp
    ilp/TranscribedNlp.cpp
    ilp/Optimality.cpp
    ilp/Refinement.cpp
    sensitivity/Sensitivity.cpp
    sensitivity/WhatIf.cpp
    report/Export.cpp
    io/OutputFile.cpp
    io/InputFile.cpp
    report/ResultReport.cpp
    support/Format.cpp
    support/Profile.cpp
    support/Versions.cpp
)
target_include_directories(maxload_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxload_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                                   PRIVATE LpSolve::LpSolve Clp::Clp Bullet::CollisionDouble
                                           urdfdom::urdfdom_model assimp::assimp
                                           PkgConfig::IPOPT)
set_target_properties(maxload_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
