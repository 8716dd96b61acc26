#pragma once
// The scene loader's section readers (internal to scene/), one file each: scenarioFromJson
// (SceneLoader.cpp) calls them in turn. A new section (a base, the stability) is one file with
// one entry here.

#include "scene/SceneReader.h"

namespace maxload {
struct UrdfRobot;
}

namespace maxload::scene {

/// A 3-vector, and a 3x3 matrix as its rows, as the scene files write them (ReadRobot.cpp).
Json vec3Json(const Vec3& v);
Json mat3Json(const Mat3& m);
/// expandRobot (SceneLoader.h), and the robot it imported (`imported` null: not wanted), for
/// what builds on it without reading the URDF twice (UrdfScene.cpp).
SceneDocument expandRobotSection(const Json& doc, const std::string& directory,
                                 UrdfRobot* imported);

/// The top level: the format version, the name and description, gravity (SceneLoader.cpp).
void readHeader(Reader& rd, const Json& doc, Scenario& sc, Vec3& gravity);
/// /joints (ReadJoints.cpp).
std::vector<Joint> readJoints(Reader& rd, const Json& doc);
/// The tool point and the joint it rides on (/tool).
struct ToolSpec {
    int parent = -1;
    Vec3 point = Vec3::Zero();
};
/// /base, if the scene has one (ReadBase.cpp); none: the tree implies the base.
std::optional<BaseDescription> readBase(Reader& rd, const Json& doc,
                                        const std::vector<Joint>& joints);
/// [x, y] points of the array `arr` at `ptr` (m in `frame`, each within the coordinates' range);
/// none if any is bad (its error given).
std::optional<std::vector<Eigen::Vector2d>>
readPlanarPoints(Reader& rd, const Json& arr, const std::string& ptr, const std::string& frame);
/// A motor's K1 and K2 at `mp` (ReadJoints.cpp; a joint's, a wheel's).
void readMotor(Reader& rd, const Json& mo, const std::string& mp, TorqueSpeedLimits& motor);
/// Every joint has its /joints/i/motor but a differential drive's pose joints, which have none
/// (ReadBase.cpp).
void checkJointMotors(Reader& rd, const Json& doc, const std::vector<Joint>& joints,
                      const std::optional<BaseDescription>& base);
/// A redundancy function prescribes no pose joint of a differential drive (ReadBase.cpp).
void checkPrescribedJoints(Reader& rd, const std::vector<Joint>& joints,
                           const std::vector<RedundancyFunction>& red,
                           const std::optional<BaseDescription>& base);
/// /tool (ReadJoints.cpp).
ToolSpec readTool(Reader& rd, const Json& doc, const std::vector<Joint>& joints);
/// /redundancy (ReadTask.cpp): with the base's c rows of J_c, 3 + r + c = n (J_a square).
std::vector<RedundancyFunction>
readRedundancy(Reader& rd, const Json& doc, const std::vector<Joint>& joints, int constraintRows);
/// /task (ReadTask.cpp).
void readTask(Reader& rd, const Json& doc, const std::vector<Joint>& joints,
              const std::vector<RedundancyFunction>& red, Task& T);
/// /solver (ReadSolver.cpp).
void readSolver(Reader& rd, const Json& doc, SolverSettings& S);
/// /checks (ReadSolver.cpp).
void readChecks(Reader& rd, const Json& doc, TrackingSettings& t);
/// /stability, after the model is built (ReadStability.cpp): a rail or a fixed base needs
/// its polygon; a differential drive's defaults to its contacts' hull.
void readStability(Reader& rd, const Json& doc, Scenario& sc);
/// /geometry, after the model is built (ReadGeometry.cpp).
void readGeometry(Reader& rd, const Json& gj, Scenario& sc);

} // namespace maxload::scene
