#pragma once
// The scene loader's section readers (internal to scene/), one file each: scenarioFromJson
// (SceneLoader.cpp) calls them in turn. A new section (a base, the stability) is one file with
// one entry here.

#include "scene/SceneReader.h"

namespace maxload::scene {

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
/// /tool (ReadJoints.cpp).
ToolSpec readTool(Reader& rd, const Json& doc, const std::vector<Joint>& joints);
/// /redundancy (ReadTask.cpp).
std::vector<RedundancyFunction> readRedundancy(Reader& rd, const Json& doc,
                                               const std::vector<Joint>& joints);
/// /task (ReadTask.cpp).
void readTask(Reader& rd, const Json& doc, const std::vector<Joint>& joints,
              const std::vector<RedundancyFunction>& red, Task& T);
/// /solver (ReadSolver.cpp).
void readSolver(Reader& rd, const Json& doc, SolverSettings& S);
/// /checks (ReadSolver.cpp).
void readChecks(Reader& rd, const Json& doc, TrackingSettings& t);
/// /geometry, after the model is built (ReadGeometry.cpp).
void readGeometry(Reader& rd, const Json& gj, Scenario& sc);

} // namespace maxload::scene
