#include "scene/SceneSections.h"

namespace maxload {

using namespace scene;

namespace scene {
/// The top level: the format version, the name and description, gravity.
void readHeader(Reader& rd, const Json& doc, Scenario& sc, Vec3& gravity) {
    rd.checkKeys(doc, "",
                 {"format_version", "name", "description", "gravity", "joints", "tool",
                  "redundancy", "task", "solver", "checks", "geometry", "base", "stability"});
    if (auto v = rd.integer(doc, "", "format_version")) {
        if (*v != kSceneFormatVersion)
            rd.error("/format_version", "version " + std::to_string(*v) +
                                            " is not supported (this MaxLoad reads version " +
                                            std::to_string(kSceneFormatVersion) + ")");
    }
    sc.name = rd.string(doc, "", "name", std::string("unnamed scene")).value_or("");
    sc.description = rd.string(doc, "", "description", std::string()).value_or("");
    gravity = rd.vec3(doc, "", "gravity", Vec3(0, 0, -9.81), ranges::kGravity)
                  .value_or(Vec3(0, 0, -9.81));
}
} // namespace scene

// Every section is read before the first error is thrown, so that a file with several
// mistakes lists them all (ScenarioError).
namespace {
/// An error at /joints/k of a joint the URDF wrote, said of the URDF's joint.
std::vector<SceneIssue> ofTheUrdf(std::vector<SceneIssue> issues, const Json& expanded,
                                  size_t ownJoints) {
    if (!expanded.is_object() || !expanded.contains("joints") || !expanded["joints"].is_array())
        return issues;
    for (SceneIssue& is : issues) {
        size_t k = 0, used = 0;
        if (is.pointer.rfind("/tool", 0) == 0) { // the tool the URDF's tool link gave
            is.pointer = "/robot/tool_link";
            continue;
        }
        if (is.pointer.rfind("/joints/", 0) != 0) continue;
        try {
            k = std::stoul(is.pointer.substr(8), &used);
        } catch (const std::exception&) {
            continue;
        }
        if (k < ownJoints || k >= expanded["joints"].size() || !expanded["joints"][k].is_object())
            continue;
        const Json& name = expanded["joints"][k]["name"];
        const std::string rest = is.pointer.substr(8 + used);
        is.message = "URDF joint '" + (name.is_string() ? name.get<std::string>() : "?") + "'" +
                     (rest.empty() ? "" : " (" + rest.substr(1) + ")") + ": " + is.message;
        is.pointer = "/robot/urdf";
    }
    return issues;
}
} // namespace

LoadedScenario scenarioFromDocument(const SceneDocument& sd) {
    try {
        LoadedScenario ls = scenarioFromJson(sd.doc);
        ls.warnings.insert(ls.warnings.begin(), sd.warnings.begin(), sd.warnings.end());
        return ls;
    } catch (const ScenarioError& e) {
        if (sd.urdfJointsFrom < 0) throw;
        throw ScenarioError(ofTheUrdf(e.issues(), sd.doc, static_cast<size_t>(sd.urdfJointsFrom)));
    }
}

LoadedScenario scenarioFromJson(const Json& doc) {
    if (doc.is_object() && doc.contains("robot")) return scenarioFromDocument(expandRobot(doc, ""));
    Reader rd;
    LoadedScenario out;
    Scenario& sc = out.scenario;
    if (!rd.isObject(doc, "")) throw ScenarioError(rd.errors);
    Vec3 gravity;
    readHeader(rd, doc, sc, gravity);
    std::vector<Joint> joints = readJoints(rd, doc);
    const ToolSpec tool = readTool(rd, doc, joints);
    std::optional<BaseDescription> base = readBase(rd, doc, joints);
    checkJointMotors(rd, doc, joints, base);
    std::vector<RedundancyFunction> red =
        readRedundancy(rd, doc, joints, base ? base->constraintCount() : 0);
    checkPrescribedJoints(rd, joints, red, base);
    readTask(rd, doc, joints, red, sc.task);
    readSolver(rd, doc, sc.solver);
    readChecks(rd, doc, sc.tracking);
    if (sc.solver.lp == LpForm::Condensed && sc.task.points > kMaxCondensedPoints)
        rd.error("/solver/lp",
                 "the condensed form's rows are dense (O(m^2) non-zeros): it is limited to m <= " +
                     std::to_string(kMaxCondensedPoints) + " intervals (got " +
                     std::to_string(sc.task.points) + "); use \"sparse\"");
    if (!rd.errors.empty()) throw ScenarioError(rd.errors);
    sc.model = RobotModel(std::move(joints), tool.parent, tool.point, gravity, std::move(red),
                          std::move(base));
    readStability(rd, doc, sc);
    if (const Json* gj = rd.member(doc, "", "geometry", false); gj && rd.isObject(*gj, "/geometry"))
        readGeometry(rd, *gj, sc);
    if (!rd.errors.empty()) throw ScenarioError(rd.errors);
    out.warnings = std::move(rd.warnings);
    return out;
}

std::string sceneDirectory(const std::string& path) {
    const auto slash = path.rfind('/');
    return slash == std::string::npos ? "" : slash == 0 ? "/" : path.substr(0, slash);
}

SceneDocument readSceneDocument(const std::string& path) {
    return expandRobot(readSceneFile(path), sceneDirectory(path));
}

LoadedScenario loadScenarioFile(const std::string& path) {
    return scenarioFromDocument(readSceneDocument(path));
}

} // namespace maxload
