// A scene for a URDF robot (UrdfScene.h): the robot section filled in and expanded, and for a
// starter scene the redundancy functions and a task that sets up.

#include "scene/UrdfScene.h"

#include "scene/SceneSections.h"

#include "kinematics/Kinematics.h"
#include "support/Format.h"
#include "trajectory/InitialTrajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

namespace maxload {

namespace {

using scene::vec3Json;

/// The caller's options over the section's own values.
void fillRobotSection(Json& ro, const std::string& urdfPath, const UrdfImportOptions& o) {
    ro["urdf"] = urdfPath;
    if (!o.baseLink.empty()) ro["base_link"] = o.baseLink;
    if (!o.toolLink.empty()) ro["tool_link"] = o.toolLink;
    if (!o.toolPoint.isZero(0.0)) ro["tool_point"] = vec3Json(o.toolPoint);
    for (const auto& [name, m] : o.motors) ro["motors"][name] = Json{{"K1", m.K1}, {"K2", m.K2}};
    for (const auto& [name, v] : o.locked) ro["locked"][name] = v;
}

/// A joint's range for the candidate poses: its limits within half a turn either way
/// (revolute) or half a metre (prismatic).
std::pair<double, double> range(const Joint& J) {
    // (past half a turn a revolute joint's pose repeats; a range the limits leave wholly
    // outside that window is taken as the limits give it)
    const double wide = J.type == JointType::Revolute ? std::numbers::pi : 0.5;
    const double lo = std::max(J.lower, -wide), hi = std::min(J.upper, wide);
    if (lo < hi) return {lo, hi};
    return {std::isfinite(J.lower) ? J.lower : J.upper - 2 * wide,
            std::isfinite(J.upper) ? J.upper : J.lower + 2 * wide};
}

/// Candidate k of the start pose: k = 0 the middle of every range, then points spread over the
/// ranges by a fixed generator (the same candidates on every machine).
VecX candidatePose(const std::vector<Joint>& joints, int k) {
    VecX q(static_cast<int>(joints.size()));
    std::mt19937 gen(static_cast<unsigned>(k));
    for (size_t i = 0; i < joints.size(); ++i) {
        const auto [lo, hi] = range(joints[i]);
        const double u = k == 0 ? 0.5 : std::generate_canonical<double, 53>(gen);
        q(static_cast<int>(i)) = lo + (0.1 + 0.8 * u) * (hi - lo); // off the limits
    }
    return q;
}

/// The goal's pose: each free joint moved a little, away from its nearer limit.
VecX goalPose(const std::vector<Joint>& joints, const VecX& q, const std::vector<int>& held) {
    VecX g = q;
    for (size_t i = 0; i < joints.size(); ++i) {
        if (std::find(held.begin(), held.end(), static_cast<int>(i)) != held.end()) continue;
        const double step = joints[i].type == JointType::Revolute ? 0.3 : 0.1;
        const auto [lo, hi] = range(joints[i]);
        const double qi = q(static_cast<int>(i));
        g(static_cast<int>(i)) = std::clamp(qi + (hi - qi > qi - lo ? step : -step), lo, hi);
    }
    return g;
}

struct StarterTask {
    VecX start, goal;
    std::vector<int> held; ///< the joints the redundancy functions hold (all but three)
    double score = 0.0;    ///< |det(J_a)| at the start
};

/// At pose q, the three joints whose tool-Jacobian columns span the most volume (|det|, the
/// later joints on ties), the others held: J_a is then those columns over unit rows, and its
/// determinant theirs. (Holding the joints farthest from the base is no rule: a Panda's first
/// three turn about axes through its shoulder and leave the reach to the fourth.)
StarterTask bestSplit(const RobotModel& kinematic, const VecX& q) {
    const int n = kinematic.dof();
    const MatX J = toolJacobian(kinematic, q);
    StarterTask t;
    t.start = q;
    int best[3] = {0, 1, 2};
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            for (int c = b + 1; c < n; ++c) {
                Mat3 S;
                S << J.col(a), J.col(b), J.col(c);
                const double d = std::fabs(S.determinant());
                if (d >= t.score) t.score = d, best[0] = a, best[1] = b, best[2] = c;
            }
    for (int i = 0; i < n; ++i)
        if (i != best[0] && i != best[1] && i != best[2]) t.held.push_back(i);
    return t;
}

void writeStarterTask(Json& doc, const std::vector<Joint>& joints, const RobotModel& model,
                      const StarterTask& t) {
    const std::vector<int>& held = t.held;
    Json red = Json::array(), profiles = Json::object(), seed = Json::object();
    for (int i : held) {
        const std::string& name = joints[static_cast<size_t>(i)].name;
        red.push_back(Json{
            {"name", "hold_" + name}, {"coefficients", Json{{name, 1}}}, {"prescribes", name}});
        profiles["hold_" + name] = Json{{"start", t.start(i)}, {"end", t.start(i)}};
    }
    for (size_t i = 0; i < joints.size(); ++i) seed[joints[i].name] = t.start(static_cast<int>(i));
    doc["redundancy"] = red;
    Json task = Json::object();
    task["start"] = vec3Json(toolPosition(model, t.start));
    task["goal"] = vec3Json(toolPosition(model, t.goal));
    task["duration"] = 2.0;
    task["points"] = 50;
    task["time_law"] = "cubic";
    if (!held.empty()) task["redundancy"] = profiles;
    task["branch"] = Json{{"seed", seed}};
    task["torque_reserve"] = 0.05;
    doc["task"] = task;
}

/// The starter scene's redundancy functions and task: the candidates by |det(J_a)|, the first
/// whose initial trajectory sets up, holds the robot's own weight and keeps |det(J_a)| above
/// the singularity threshold (else the first that holds its weight, else the first that sets
/// up).
void addStarterTask(SceneDocument& sd, const UrdfRobot& robot) {
    const std::vector<Joint>& joints = robot.joints;
    const int n = static_cast<int>(joints.size());
    if (n < 3)
        throw ScenarioError("/robot/urdf", "the URDF has " + std::to_string(n) +
                                               " moving joint(s): the tool point's three "
                                               "coordinates need three at least");
    const RobotModel model(joints, robot.toolJoint, robot.toolPoint, Vec3(0, 0, -9.81), {});
    std::vector<StarterTask> candidates;
    for (int k = 0; k < 64; ++k) {
        StarterTask t = bestSplit(model, candidatePose(joints, k));
        t.goal = goalPose(joints, t.start, t.held);
        if (std::isfinite(t.score) && t.score > kSingularDet) candidates.push_back(t);
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const StarterTask& a, const StarterTask& b) { return a.score > b.score; });
    // the first candidate of each tier: 0 sets up, holds its own weight (the initial
    // trajectory's capacity is feasible) and stays away from singularities; 1 holds its
    // weight; 2 sets up
    std::string lastWhy = "every candidate pose is singular";
    std::optional<SceneDocument> tier[3];
    std::string chosen[3];
    for (const StarterTask& t : candidates) {
        SceneDocument trial = sd;
        writeStarterTask(trial.doc, joints, model, t);
        Scenario sc;
        try {
            sc = scenarioFromDocument(trial).scenario;
        } catch (const ScenarioError& e) { // (a start or goal out of the range the scene takes)
            lastWhy = e.issues().empty() ? e.what() : e.issues().front().text();
            continue;
        }
        const InitialOutcome io = tryInitialTrajectory(sc);
        if (!io.trajectory) {
            if (!io.issues.empty()) lastWhy = io.issues.front().text();
            continue;
        }
        const bool holds = fixedPathCapacity(sc, *io.trajectory).feasible;
        const bool clear =
            singularityReport(sc, *io.trajectory).minAbsDet >= sc.solver.singularityThreshold;
        const int k = holds && clear ? 0 : holds ? 1 : 2;
        if (tier[k]) continue;
        std::string heldNames;
        for (int i : t.held)
            heldNames += (heldNames.empty() ? "" : ", ") + joints[static_cast<size_t>(i)].name;
        chosen[k] = "a starter task: the tool from a pose with |det(J_a)| " +
                    numberText(t.score, 3) + " (of " + std::to_string(candidates.size()) +
                    " candidates) to a point near it" +
                    (t.held.empty() ? "" : ", " + heldNames + " held") +
                    (k == 1 ? "; it passes near a singularity of J_a" : "") +
                    (k == 2 ? "; the robot cannot hold its own weight along it" : "") +
                    "; edit it to the task you mean";
        tier[k] = std::move(trial);
        if (k == 0) break;
    }
    for (int k = 0; k < 3; ++k)
        if (tier[k]) {
            tier[k]->warnings.push_back({"/task", chosen[k]});
            sd = std::move(*tier[k]);
            return;
        }
    throw ScenarioError("/task", "no starter task sets up for this robot (" + lastWhy +
                                     "); give a scene to take the task from (--scene)");
}

} // namespace

SceneDocument sceneFromUrdf(const std::string& urdfPath, const UrdfImportOptions& options,
                            const Json* templateDoc, bool collisionBodies) {
    Json doc;
    if (templateDoc) {
        if (!templateDoc->is_object() || !templateDoc->contains("robot"))
            throw ScenarioError("/robot", "the template scene has no robot section to put the "
                                          "URDF in");
        doc = *templateDoc;
    } else {
        doc = Json::object();
        doc["format_version"] = kSceneFormatVersion;
        doc["robot"] = Json::object();
    }
    fillRobotSection(doc["robot"], urdfPath, options);
    if (collisionBodies) doc["robot"]["collision"] = true;
    UrdfRobot robot; // the robot the expansion read
    SceneDocument sd = scene::expandRobotSection(doc, "", &robot);
    if (!templateDoc) {
        const auto slash = urdfPath.rfind('/');
        sd.doc["name"] = robot.name + " (imported from " + urdfPath.substr(slash + 1) + ")";
        sd.doc["description"] =
            "Imported from the URDF " + urdfPath.substr(slash + 1) +
            " by maxload-cli import-urdf: its joints, bodies and motors (K1 = effort, K2 = "
            "effort / velocity) as the scene's, on a fixed base. The task is a starter; edit it. "
            "docs/urdf.md.";
        // (name and description first, as in the bundled scenes)
        Json ordered = Json::object();
        for (const char* k : {"format_version", "name", "description"}) ordered[k] = sd.doc[k];
        for (auto it = sd.doc.begin(); it != sd.doc.end(); ++it)
            if (!ordered.contains(it.key())) ordered[it.key()] = it.value();
        sd.doc = std::move(ordered);
        addStarterTask(sd, robot);
    }
    scenarioFromDocument(sd); // valid, or the error
    return sd;
}

} // namespace maxload
