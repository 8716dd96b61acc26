// Changing a scene's base kind (docs/scene-format.md, "Changing the base's kind"): the rail's
// slide and a differential drive's pose joints exchanged in the document, with the redundancy
// functions, the seed, the motors and the stability polygon the other kind needs.

#include "scene/BaseConversion.h"

#include "dynamics/GroundReaction.h"
#include "support/Format.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace maxload {

namespace {

/// The index of the joint named `name` in the document's joints array (-1 if none).
int jointAt(const Json& joints, const std::string& name) {
    for (size_t i = 0; i < joints.size(); ++i)
        if (joints[i].is_object() && joints[i].value("name", std::string()) == name)
            return static_cast<int>(i);
    return -1;
}

/// `wanted`, or wanted + "_base" (and a number) where another joint of the document has it.
std::string freshJointName(const Json& joints, const std::string& wanted,
                           const std::set<std::string>& leaving) {
    std::string name = wanted;
    for (int k = 1; jointAt(joints, name) >= 0 && !leaving.count(name); ++k)
        name = wanted + "_base" + (k > 1 ? std::to_string(k) : std::string());
    return name;
}

/// A massless slide of the pose: the body the loader needs, of no mass to speak of.
Json poseSlide(const std::string& name, const char* parent, Json axis, const char* bodyName) {
    Json j = {{"name", name}, {"type", "prismatic"}};
    j["parent"] = parent ? Json(parent) : Json(nullptr);
    j["axis"] = std::move(axis);
    j["body"] = {{"name", bodyName},
                 {"mass", 1e-6},
                 {"com", {0, 0, 0}},
                 {"inertia", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}}};
    return j;
}

/// The joints that name `from` as parent ride on `to` instead.
void reparent(Json& joints, const std::string& from, const std::string& to) {
    for (auto& j : joints)
        if (j.is_object() && j.contains("parent") && j["parent"] == from) j["parent"] = to;
}

/// /geometry/ignore_pairs naming `from` name `to`; those naming a joint in `gone`, or that
/// become one joint twice, are removed.
void moveIgnoredPairs(Json& geometry, const std::string& from, const std::string& to,
                      const std::set<std::string>& gone) {
    if (!geometry.contains("ignore_pairs") || !geometry["ignore_pairs"].is_array()) return;
    Json kept = Json::array();
    for (Json pair : geometry["ignore_pairs"]) {
        if (!pair.is_array() || pair.size() != 2) continue; // (the reader says why)
        for (auto& name : pair)
            if (name == from) name = to;
        const bool lost = std::any_of(pair.begin(), pair.end(), [&](const Json& n) {
            return n.is_string() && gone.count(n.get<std::string>());
        });
        if (!lost && pair[0] != pair[1]) kept.push_back(pair);
    }
    geometry["ignore_pairs"] = kept;
}

/// /geometry/links on joint `from` are carried by `to`; those on a joint in `gone` are removed.
void moveLinkGeometry(Json& doc, const std::string& from, const std::string& to,
                      const std::set<std::string>& gone, std::vector<std::string>& notes) {
    if (!doc.contains("geometry") || !doc["geometry"].is_object()) return;
    moveIgnoredPairs(doc["geometry"], from, to, gone);
    if (!doc["geometry"].contains("links") || !doc["geometry"]["links"].is_array()) return;
    Json kept = Json::array();
    for (auto& l : doc["geometry"]["links"]) {
        const std::string j = l.is_object() ? l.value("joint", std::string()) : std::string();
        if (gone.count(j)) {
            notes.push_back("/geometry/links: the body on '" + j + "' removed (the joint is gone)");
            continue;
        }
        if (j == from) l["joint"] = to;
        kept.push_back(l);
    }
    doc["geometry"]["links"] = kept;
}

/// The scene's base as the core reads it, or why the conversion cannot start.
Scenario readScenario(const Json& doc) {
    return scenarioFromJson(doc).scenario;
}

/// The converted document, validated by the core: its errors are the conversion's, said as such.
void validate(const Json& out, const char* kind) {
    try {
        scenarioFromJson(out);
    } catch (const ScenarioError& e) {
        std::vector<SceneIssue> issues = e.issues();
        for (auto& i : issues)
            i.message = std::string("on ") + kind + " the scene would not hold: " + i.message;
        throw ScenarioError(issues);
    }
}

/// The redundancy function that holds the arm's first free revolute joint on the chassis at its
/// seed: the coordinate J_a needs once J_c is one of its rows.
void addHoldingFunction(Json& out, const Scenario& sc, const std::string& chassis,
                        std::vector<std::string>& notes) {
    const RobotModel& m = sc.model;
    std::set<int> prescribed;
    for (const auto& f : m.redundancy())
        if (f.prescribed >= 0) prescribed.insert(f.prescribed);
    int held = -1; // a revolute joint on the chassis first, then any free revolute joint
    for (int pass = 0; pass < 2 && held < 0; ++pass)
        for (int i = 0; i < m.dof() && held < 0; ++i) {
            const Joint& J = m.joint(i);
            const bool onChassis =
                J.parent >= 0 && m.base().contains(J.parent); // the slide, soon the chassis
            if (J.type == JointType::Revolute && !m.base().contains(i) && !prescribed.count(i) &&
                (pass == 1 || onChassis))
                held = i;
        }
    if (held < 0)
        throw ScenarioError("/redundancy", "on a differential drive J_a gains the row J_c, so one "
                                           "more joint must be prescribed; every revolute joint "
                                           "is prescribed already (add a joint or a function)");
    const std::string name = m.joint(held).name;
    std::string fname = "hold_" + name;
    for (int k = 2; [&] {
             for (const auto& f : m.redundancy())
                 if (f.name == fname) return true;
             return false;
         }();
         ++k)
        fname = "hold_" + name + std::to_string(k);
    const double value = held < sc.task.ikSeed.size() ? sc.task.ikSeed(held) : 0.0;
    if (!out.contains("redundancy") || !out["redundancy"].is_array())
        out["redundancy"] = Json::array();
    out["redundancy"].push_back(
        {{"name", fname}, {"offset", 0}, {"coefficients", {{name, 1}}}, {"prescribes", name}});
    out["task"]["redundancy"][fname] = {{"start", value}, {"end", value}};
    notes.push_back("/redundancy: '" + fname + "' holds " + name + " at its seed " +
                    numberText(value, 6) +
                    " rad (J_a gains J_c, so one more coordinate is "
                    "prescribed; " +
                    chassis + " carries " + name + ")");
}

/// The task's seed on the drive's pose: the slide's travel along its axis as (x_b, y_b),
/// heading 0.
void seedThePose(Json& out, const Joint& slide, double travel, const std::string names[3],
                 std::vector<std::string>& notes) {
    Json& task = out["task"];
    if (!task.contains("branch") || !task["branch"].is_object()) return;
    Json& branch = task["branch"];
    if (branch.contains("seed") && branch["seed"].is_object()) {
        Json& seed = branch["seed"];
        seed.erase(slide.name);
        seed[names[0]] = travel * slide.axis.x();
        seed[names[1]] = travel * slide.axis.y();
        seed[names[2]] = 0;
    }
    if (branch.contains("det_sign")) {
        branch.erase("det_sign");
        notes.push_back("/task/branch/det_sign removed: J_a has other rows on wheels; the seed "
                        "picks the branch");
    }
}

} // namespace

BaseConversion toDifferentialDrive(const Json& doc) {
    const Scenario sc = readScenario(doc);
    const RobotModel& m = sc.model;
    const BaseDescription& b = m.base();
    if (b.kind == BaseKind::DifferentialDrive)
        throw ScenarioError("/base/kind", "the base is a differential drive already");
    if (b.kind == BaseKind::Fixed || b.joints.empty())
        throw ScenarioError("/base/kind", "a fixed base has no slide to put on wheels: give the "
                                          "arm a rail joint first, or write the drive's pose "
                                          "joints by hand (docs/scene-format.md)");
    if (b.joints.size() != 1)
        throw ScenarioError("/base/joints", "a rail of " + std::to_string(b.joints.size()) +
                                                " slides: only a one-slide rail is put on "
                                                "wheels here; write the pose joints by hand");
    const Joint& slide = m.joint(b.joints[0]);
    BaseConversion c;
    Json& out = c.doc = doc;
    Json& joints = out["joints"];
    const int si = jointAt(joints, slide.name);
    const std::string sp = "/joints/" + std::to_string(si);
    if (!slide.origin.isZero() || !slide.rotation.isIdentity())
        throw ScenarioError(sp, "the slide '" + slide.name +
                                    "' has an origin or a rotation: the chassis' frame would "
                                    "differ from the carriage's; set both to zero first");
    if (m.toolParent() == b.joints[0])
        throw ScenarioError("/tool/joint", "the tool rides on the slide itself");
    for (size_t k = 0; k < m.redundancy().size(); ++k)
        if (m.redundancy()[k].coefficients(b.joints[0]) != 0)
            throw ScenarioError("/redundancy/" + std::to_string(k) + "/coefficients",
                                "uses the slide '" + slide.name +
                                    "': a differential drive's pose is not a redundancy "
                                    "coordinate; remove it first");
    const std::set<std::string> leaving{slide.name};
    const std::string names[3] = {freshJointName(joints, "x_b", leaving),
                                  freshJointName(joints, "y_b", leaving),
                                  freshJointName(joints, "phi_b", leaving)};
    Json chassis = {{"name", names[2]}, {"type", "revolute"}, {"parent", names[1]}};
    chassis["axis"] = {0, 0, 1};
    chassis["body"] = joints[size_t(si)]["body"];
    if (slide.hasLimits())
        c.notes.push_back(sp + "/limits: the slide's travel limits dropped (a wheeled base's "
                               "pose has none)");
    c.notes.push_back(sp + "/motor: the slide's motor removed: the wheels drive the base");
    joints.erase(size_t(si));
    reparent(joints, slide.name, names[2]); // before the pose joints come: x_b may keep its name
    joints.insert(joints.begin() + si,
                  {poseSlide(names[0], nullptr, {1, 0, 0}, "x slide (massless)"),
                   poseSlide(names[1], names[0].c_str(), {0, 1, 0}, "y slide (massless)"),
                   chassis});
    moveLinkGeometry(out, slide.name, names[2], {}, c.notes);
    if (out.contains("geometry") && out["geometry"].is_object() &&
        out["geometry"].contains("track")) {
        out["geometry"].erase("track");
        c.notes.push_back("/geometry/track removed: a wheeled base runs on the floor");
    }
    out["base"] = {{"kind", "differential_drive"},
                   {"joints", {names[0], names[1], names[2]}},
                   {"wheel_radius", 0.1},
                   {"track_width", 0.5},
                   {"axle_offset", 0.25},
                   {"wheel_inertia", 0.04},
                   {"wheel_motor", {{"K1", 20.0}, {"K2", 0.5}}},
                   {"casters", {{0.45, 0}}}};
    c.notes.push_back("/base: the wheels take starting values (r = 0.1 m, b = 0.5 m, d = 0.25 m, "
                      "I_w = 0.04 kg·m², K1 = 20 N·m, K2 = 0.5 N·m·s/rad, a caster at (0.45, 0) "
                      "m): set your robot's");
    const int s = b.joints[0];
    seedThePose(out, slide, s < sc.task.ikSeed.size() ? sc.task.ikSeed(s) : 0.0, names, c.notes);
    addHoldingFunction(out, sc, names[2], c.notes);
    validate(out, "a differential drive");
    return c;
}

namespace {
/// The redundancy function a differential drive needs that a rail does not: the last one held
/// at a constant value (start = end), else the last one. Its index, or -1 if there is none.
int functionToDrop(const Json& doc) {
    const Json& red = doc["redundancy"];
    const Json* prof = doc.contains("task") && doc["task"].contains("redundancy")
                           ? &doc["task"]["redundancy"]
                           : nullptr;
    for (int k = static_cast<int>(red.size()) - 1; k >= 0; --k) {
        const std::string n = red[size_t(k)].value("name", std::string());
        if (prof && prof->contains(n) && (*prof)[n].is_object() && (*prof)[n].contains("start") &&
            (*prof)[n].value("start", Json()) == (*prof)[n].value("end", Json()))
            return k;
    }
    return static_cast<int>(red.size()) - 1;
}
} // namespace

BaseConversion toRail(const Json& doc) {
    const Scenario sc = readScenario(doc);
    const RobotModel& m = sc.model;
    const BaseDescription& b = m.base();
    if (b.kind != BaseKind::DifferentialDrive)
        throw ScenarioError("/base/kind", "the base is not a differential drive");
    const DifferentialDrive& d = b.drive;
    BaseConversion c;
    Json& out = c.doc = doc;
    Json& joints = out["joints"];
    const std::string x = m.joint(d.x).name, y = m.joint(d.y).name, phi = m.joint(d.phi).name;
    const int xi = jointAt(joints, x);
    Json slide = poseSlide(x, nullptr, {1, 0, 0}, "");
    slide["body"] = joints[size_t(jointAt(joints, phi))]["body"];
    const double r = d.wheelRadius;
    slide["motor"] = {{"K1", 2 * d.leftMotor.K1 / r}, {"K2", 2 * d.leftMotor.K2 / (r * r)}};
    c.notes.push_back("/joints/" + std::to_string(xi) +
                      "/motor: the two wheel motors' straight-"
                      "line equivalent, K1 = 2 K1_w / r = " +
                      numberText(2 * d.leftMotor.K1 / r, 6) + " N, K2 = 2 K2_w / r² = " +
                      numberText(2 * d.leftMotor.K2 / (r * r), 6) + " N·s/m");
    joints[size_t(xi)] = slide;
    joints.erase(size_t(jointAt(joints, phi)));
    joints.erase(size_t(jointAt(joints, y)));
    reparent(joints, phi, x);
    moveLinkGeometry(out, phi, x, {y}, c.notes);
    if (sc.stability.enabled || out.contains("stability")) {
        Json& st = out["stability"];
        if (!st.contains("polygon")) {
            Json poly = Json::array();
            for (const auto& v : basePolygon(sc)) poly.push_back({v.x(), v.y()});
            st["polygon"] = poly;
            c.notes.push_back("/stability/polygon: the wheels' and casters' hull, kept for the "
                              "carriage");
        }
    }
    out["base"] = {{"kind", "rail"}, {"joints", {x}}};
    const int drop = functionToDrop(out);
    if (drop >= 0) {
        const std::string n = out["redundancy"][size_t(drop)].value("name", std::string());
        out["redundancy"].erase(size_t(drop));
        if (out["task"].contains("redundancy")) out["task"]["redundancy"].erase(n);
        c.notes.push_back("/redundancy: '" + n +
                          "' removed (J_a loses J_c: one coordinate fewer "
                          "is prescribed)");
    }
    if (out["task"].contains("branch") && out["task"]["branch"].contains("seed")) {
        Json& seed = out["task"]["branch"]["seed"];
        seed.erase(y), seed.erase(phi);
    }
    validate(out, "a rail");
    return c;
}

} // namespace maxload
