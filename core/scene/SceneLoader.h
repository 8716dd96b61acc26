#pragma once
// Scene files: versioned JSON <-> Scenario. Every error names its field by JSON pointer; all
// errors of a document are reported together. Unknown keys are warnings (a newer file or a
// typo), never silently accepted; a near miss of a known key is named as the likely typo.
// See docs/scene-format.md.

#include "model/Scenario.h"
#include "support/SceneError.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace maxload {

using Json = nlohmann::ordered_json;

constexpr int kSceneFormatVersion = 1;

struct LoadedScenario {
    Scenario scenario;
    std::vector<SceneIssue> warnings;
};

/// Containers nested deeper than this are refused (the pointer names the first such value).
constexpr int kMaxSceneDepth = 64;
/// Objects with more keys than this are refused (a scene's objects have a few dozen).
constexpr size_t kMaxObjectKeys = 10000;
/// Scene files larger than this are refused without reading further.
constexpr size_t kMaxSceneBytes = size_t(16) << 20;
/// Parse JSON text; a syntax error becomes a ScenarioError naming line and column, a value
/// nested deeper than kMaxSceneDepth one naming its pointer.
Json parseSceneText(const std::string& text);
/// Read and parse a regular file of at most kMaxSceneBytes; a missing, unreadable, too large
/// or not regular file (a directory, a FIFO, a device) is a ScenarioError too.
Json readSceneFile(const std::string& path);

/// Set the value at a dotted path ("joints.theta1.motor.K1"); array elements are addressed by
/// their "name" or by index. The value is read as JSON when it parses, else as a string (so
/// "2*pi/5" and "sparse" work unquoted). Throws ScenarioError naming the path, where it stopped
/// and the keys (or the elements' names) there.
void applyOverride(Json& doc, const std::string& dottedPath, const std::string& value);

/// A scene document as the loader reads it, with what was noted on the way.
struct SceneDocument {
    Json doc;
    std::vector<SceneIssue> warnings;
    /// /joints/k from this k on came from the URDF (-1: none did): their errors are said of
    /// the URDF's joints (scenarioFromDocument).
    int urdfJointsFrom = -1;
};
/// The "robot" section (a URDF, docs/urdf.md) expanded into "joints" and "tool": the document
/// every other reader, editor and override then sees (the URDF's joints by their names). Its
/// urdf path is taken from `directory` when relative ("": the working directory). A document
/// without "robot" comes back as it is. Throws ScenarioError (a URDF's error at /robot/urdf).
SceneDocument expandRobot(const Json& doc, const std::string& directory);
/// readSceneFile, then expandRobot from the file's folder.
SceneDocument readSceneDocument(const std::string& path);
/// The folder of a scene file, as expandRobot takes it ("" for a bare file name).
std::string sceneDirectory(const std::string& path);

/// Build and validate the scenario. Throws ScenarioError with every problem found. A "robot"
/// section is expanded first (expandRobot from the working directory; its notes become
/// warnings).
LoadedScenario scenarioFromJson(const Json& doc);
/// scenarioFromJson of sd.doc (edited since, perhaps), with sd's warnings first and the errors
/// of the URDF's joints said of them.
LoadedScenario scenarioFromDocument(const SceneDocument& sd);
LoadedScenario loadScenarioFile(const std::string& path);

/// A JSON value a user typed (a --set value, a table cell) parsed with the scene's nesting
/// limit: Json::parse_error if it is not JSON, ScenarioError at `pointer` if nested too deep.
Json parseSceneValue(const std::string& text, const std::string& pointer);

/// JSON pointer of a dotted path in this document ("task.duration" -> "/task/duration").
std::string pointerOfPath(const Json& doc, const std::string& dottedPath);
/// Why a dotted path names nothing in this document: `deepest` is set to the pointer of the
/// last element it reaches ("" for the document) and the text says what that element lacks and
/// what it has ("has no element named 'elbow'; the joints are theta0, ..."); empty when the
/// path exists.
std::string pathProblem(const Json& doc, const std::string& dottedPath, std::string& deepest);

} // namespace maxload
