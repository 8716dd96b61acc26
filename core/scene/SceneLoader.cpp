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
LoadedScenario scenarioFromJson(const Json& doc) {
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

LoadedScenario loadScenarioFile(const std::string& path) {
    return scenarioFromJson(readSceneFile(path));
}

} // namespace maxload
