#pragma once
// A scene for a URDF robot, for editing (maxload-cli import-urdf, the app's File > Import
// URDF): the robot's joints, bodies, motors and tool written out as the scene's own, with a
// task to start from. docs/urdf.md.

#include "scene/SceneLoader.h"
#include "urdf/UrdfImporter.h"

#include <string>

namespace maxload {

/// With `templateDoc` (a scene: its task, redundancy functions, base joints, solver, checks
/// and geometry are kept), its "robot" section becomes the URDF at `urdfPath` with `options`
/// over the section's own values; without one, a starter scene: the robot on a fixed base, all
/// joints but three held at a value by redundancy functions, and a short task: among a fixed
/// set of candidate poses and every choice of the three free joints, the one whose J_a is
/// farthest from singular (the start: the tool there; the goal: the tool with the free joints
/// turned by 0.3 rad or slid by 0.1 m), checked by building its initial trajectory. Either way the
/// result is expanded (no "robot" section: the URDF's joints are the scene's) and valid; its
/// warnings say what was merged, locked and chosen. `collisionBodies` sets the robot section's
/// "collision" (the URDF's <collision> shapes and meshes as link bodies; docs/urdf.md). Throws
/// ScenarioError (the URDF's errors at /robot/urdf).
SceneDocument sceneFromUrdf(const std::string& urdfPath, const UrdfImportOptions& options,
                            const Json* templateDoc = nullptr, bool collisionBodies = false);

} // namespace maxload
