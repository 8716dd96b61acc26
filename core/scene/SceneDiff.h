#pragma once
// What changed between two scene documents, in words: one line per changed value, its dotted
// path with the elements of an array named by their "name" ("joints.theta1.motor.K1: 30 ->
// 33"), for the app's run list ("the scene's change against the previous run").

#include "scene/SceneLoader.h"

#include <string>
#include <vector>

namespace maxload {

/// The changes from `before` to `after` (JSON Patch, RFC 6902, as nlohmann::json::diff finds
/// them): "path: old -> new", "path: added (value)", "path: removed"; values shortened to 40
/// characters. Empty when the documents are equal.
std::vector<std::string> sceneChanges(const Json& before, const Json& after);

} // namespace maxload
