// The "robot" section: a robot described by a URDF (urdf/UrdfImporter.h), mounted on the
// world or on a joint of the scene's own (a rail's slide, a wheeled base's heading), expanded
// into the "joints" and "tool" sections the rest of the loader reads. docs/urdf.md.

#include "scene/SceneLoader.h"
#include "scene/SceneSections.h"
#include "urdf/UrdfImporter.h"

namespace maxload {

using namespace scene;

Json scene::vec3Json(const Vec3& v) {
    return Json::array({v.x(), v.y(), v.z()});
}
Json scene::mat3Json(const Mat3& m) {
    Json rows = Json::array();
    for (int r = 0; r < 3; ++r) rows.push_back(Json::array({m(r, 0), m(r, 1), m(r, 2)}));
    return rows;
}

namespace {
Json bodyJson(const RigidBody& b) {
    Json j = Json::object();
    j["name"] = b.name;
    j["mass"] = b.mass;
    j["com"] = vec3Json(b.com);
    j["inertia"] = mat3Json(0.5 * (b.inertia + b.inertia.transpose()));
    return j;
}

/// One imported joint as a scene joint (docs/scene-format.md, joints[]).
Json jointJson(const Joint& J, const Json& parent) {
    Json j = Json::object();
    j["name"] = J.name;
    j["type"] = J.type == JointType::Prismatic ? "prismatic" : "revolute";
    j["parent"] = parent;
    j["origin"] = vec3Json(J.origin);
    if (!J.rotation.isIdentity(0.0)) j["rotation"] = mat3Json(J.rotation);
    j["axis"] = vec3Json(J.axis);
    if (J.hasLimits()) {
        Json lim = Json::object();
        lim["lower"] = std::isfinite(J.lower) ? Json(J.lower) : Json(nullptr);
        lim["upper"] = std::isfinite(J.upper) ? Json(J.upper) : Json(nullptr);
        j["limits"] = lim;
    }
    j["motor"] = Json{{"K1", J.motor.K1}, {"K2", J.motor.K2}};
    j["body"] = bodyJson(J.body);
    return j;
}

/// The section's own values (the mount, the tool, the motors and locks given by the scene).
struct RobotSection {
    std::string urdf;
    UrdfImportOptions options;
    std::string parent;     ///< the scene joint the base link rides on ("": the world)
    bool collision = false; ///< the URDF's <collision> primitives as the scene's link bodies
    Vec3 origin = Vec3::Zero();
    Mat3 rotation = Mat3::Identity();
};

RobotSection readSection(Reader& rd, const Json& ro) {
    const std::string p = "/robot";
    RobotSection s;
    if (!rd.isObject(ro, p)) return s;
    rd.checkKeys(ro, p,
                 {"urdf", "base_link", "tool_link", "tool_point", "parent", "origin", "rotation",
                  "motors", "locked", "collision"});
    s.collision = rd.boolean(ro, p, "collision", false).value_or(false);
    s.urdf = rd.string(ro, p, "urdf").value_or("");
    if (s.urdf.empty() && ro.contains("urdf")) rd.error("/robot/urdf", "must not be empty");
    s.options.baseLink = rd.string(ro, p, "base_link", std::string()).value_or("");
    s.options.toolLink = rd.string(ro, p, "tool_link", std::string()).value_or("");
    s.options.toolPoint =
        rd.vec3(ro, p, "tool_point", Vec3::Zero(), ranges::kCoordinate).value_or(Vec3::Zero());
    if (const Json* pv = rd.member(ro, p, "parent", false); pv && !pv->is_null()) {
        if (pv->is_string())
            s.parent = pv->get<std::string>();
        else
            rd.error("/robot/parent", "must be a joint name of /joints or null (the world)");
    }
    s.origin = rd.vec3(ro, p, "origin", Vec3::Zero(), ranges::kCoordinate).value_or(Vec3::Zero());
    s.rotation = rd.rotation(ro, p, "rotation").value_or(Mat3::Identity());
    if (const Json* mo = rd.member(ro, p, "motors", false); mo && rd.isObject(*mo, p + "/motors"))
        for (auto it = mo->begin(); it != mo->end(); ++it) {
            TorqueSpeedLimits m;
            const size_t before = rd.errors.size();
            readMotor(rd, it.value(), child(p + "/motors", it.key()), m);
            if (rd.errors.size() == before) s.options.motors[it.key()] = m;
        }
    if (const Json* lo = rd.member(ro, p, "locked", false); lo && rd.isObject(*lo, p + "/locked"))
        for (auto it = lo->begin(); it != lo->end(); ++it) {
            const std::string lp = child(p + "/locked", it.key());
            if (auto v = rd.number(it.value(), lp); v && rd.within(lp, *v, ranges::kJointValue))
                s.options.locked[it.key()] = *v;
        }
    return s;
}

std::string resolved(const std::string& path, const std::string& directory) {
    if (path.empty() || path[0] == '/' || directory.empty()) return path;
    return directory.back() == '/' ? directory + path : directory + "/" + path;
}

/// The URDF's <collision> boxes, spheres and cylinders as /geometry/links bodies on their
/// joints (docs/scene-format.md): a box as a box, a sphere as a capsule of no length, a cylinder
/// as its bounding capsule (the caps reach r past its ends). The base link's shapes ride on the
/// scene joint it is mounted on, placed by the mount; fixed to the world they are left out, as
/// are meshes and shapes of no size. Returns what was done, for the notes.
std::string addCollisionBodies(Json& doc, const UrdfRobot& robot, const std::string& mount,
                               const Vec3& origin, const Mat3& rotation) {
    if (!doc.contains("geometry") || !doc["geometry"].is_object()) doc["geometry"] = Json::object();
    Json& links = doc["geometry"]["links"];
    if (!links.is_array()) links = Json::array();
    int boxes = 0, spheres = 0, cylinders = 0, left = 0;
    for (const UrdfShape& sh : robot.shapes) {
        if (sh.joint < 0 && mount.empty()) {
            ++left;
            continue;
        }
        const std::string joint = sh.joint < 0 ? mount : robot.joints[size_t(sh.joint)].name;
        const Vec3 p = sh.joint < 0 ? Vec3(rotation * sh.position + origin) : sh.position;
        const Mat3 R = sh.joint < 0 ? Mat3(rotation * sh.rotation) : sh.rotation;
        Json b = Json::object();
        b["joint"] = joint;
        if (sh.kind == UrdfShape::Kind::Box && (sh.halfExtents.array() > 0).all()) {
            b["shape"] = "box", b["half_extents"] = vec3Json(sh.halfExtents);
            b["center"] = vec3Json(p), b["rotation"] = mat3Json(R), ++boxes;
        } else if (sh.kind == UrdfShape::Kind::Sphere && sh.radius > 0) {
            b["radius"] = sh.radius, b["from"] = vec3Json(p), b["to"] = vec3Json(p), ++spheres;
        } else if (sh.kind == UrdfShape::Kind::Cylinder && sh.radius > 0 && sh.length >= 0) {
            const Vec3 half = 0.5 * sh.length * R.col(2);
            b["radius"] = sh.radius, b["from"] = vec3Json(p - half), b["to"] = vec3Json(p + half);
            ++cylinders;
        } else {
            ++left;
            continue;
        }
        links.push_back(b);
    }
    return std::to_string(boxes) + " box(es), " + std::to_string(spheres) + " sphere(s) and " +
           std::to_string(cylinders) +
           " cylinder(s) (as their bounding capsules) of <collision> "
           "as link bodies" +
           (left ? "; " + std::to_string(left) +
                       " left out (meshes, shapes of no size, or on a base "
                       "fixed to the world)"
                 : std::string());
}

/// The base link's own mass joins the body of the scene joint it rides on (both in that
/// joint's frame): a rail carries the robot's base.
void addBaseBody(Json& parentJoint, const Joint& parsed, const RigidBody& base) {
    RigidBody b = parsed.body;
    b = combinedBody(b, base);
    b.name = parsed.body.name;
    parentJoint["body"] = bodyJson(b);
}

} // namespace

SceneDocument expandRobot(const Json& doc, const std::string& directory) {
    return scene::expandRobotSection(doc, directory, nullptr);
}

SceneDocument scene::expandRobotSection(const Json& doc, const std::string& directory,
                                        UrdfRobot* imported) {
    SceneDocument out{doc, {}};
    if (!doc.is_object() || !doc.contains("robot")) return out;
    Reader rd;
    const RobotSection s = readSection(rd, doc["robot"]);
    if (doc.contains("tool"))
        rd.error("/tool", "the tool of a URDF robot is robot.tool_link and robot.tool_point; "
                          "remove /tool");
    // the scene's own joints (a base under the robot), as the loader reads them
    std::vector<Joint> own;
    if (doc.contains("joints")) own = readJoints(rd, doc);
    const int parent = s.parent.empty() ? -1 : jointIndex(own, s.parent);
    if (!s.parent.empty() && parent < 0)
        rd.error("/robot/parent", "no joint named '" + s.parent + "' in /joints");
    if (!rd.errors.empty()) throw ScenarioError(rd.errors);

    UrdfRobot robot;
    try {
        robot = importUrdfFile(resolved(s.urdf, directory), s.options);
    } catch (const UrdfError& e) {
        throw ScenarioError("/robot/urdf", e.what());
    }
    if (own.size() + robot.joints.size() > static_cast<size_t>(kMaxJoints))
        rd.error("/robot/urdf", "the URDF's " + std::to_string(robot.joints.size()) +
                                    " moving joints and the scene's " + std::to_string(own.size()) +
                                    " are more than " + std::to_string(kMaxJoints) +
                                    "; lock the ones the task does not use (robot.locked)");
    for (const Joint& J : robot.joints)
        if (jointIndex(own, J.name) >= 0)
            rd.error("/robot/urdf", "URDF joint '" + J.name + "' has the name of a joint of " +
                                        "/joints; rename one of them");
    for (const auto& name : s.options.motors)
        if (std::none_of(robot.joints.begin(), robot.joints.end(),
                         [&](const Joint& J) { return J.name == name.first; }))
            rd.error(child("/robot/motors", name.first),
                     "no moving joint of the URDF is named '" + name.first + "'");
    if (!rd.errors.empty()) throw ScenarioError(rd.errors);

    Json joints = doc.contains("joints") ? doc["joints"] : Json::array();
    out.urdfJointsFrom = static_cast<int>(joints.size());
    const Json mount = parent < 0 ? Json(nullptr) : Json(s.parent);
    for (Joint J : robot.joints) {
        if (J.parent < 0) { // on the base link: placed by the mount
            J.origin = s.rotation * J.origin + s.origin;
            J.rotation = s.rotation * J.rotation;
        }
        joints.push_back(jointJson(J, J.parent < 0 ? mount : Json(robot.joints[J.parent].name)));
    }
    if (robot.baseBody.mass > 0) {
        if (parent >= 0) {
            RigidBody base = robot.baseBody;
            base.com = s.rotation * base.com + s.origin;
            base.inertia = s.rotation * base.inertia * s.rotation.transpose();
            addBaseBody(joints[static_cast<size_t>(parent)], own[static_cast<size_t>(parent)],
                        base);
            robot.notes.push_back(
                "base link '" + robot.baseLink + "' (" + numberText(robot.baseBody.mass, 6) +
                " kg with the links fixed to it) rides on '" + s.parent + "': added to its body");
        } else {
            robot.notes.push_back("base link '" + robot.baseLink +
                                  "' is fixed to the world: its mass takes no part");
        }
    }
    out.doc = doc;
    out.doc.erase("robot");
    if (s.collision)
        robot.notes.push_back(
            addCollisionBodies(out.doc, robot, parent < 0 ? "" : s.parent, s.origin, s.rotation));
    out.doc["joints"] = joints;
    out.doc["tool"] = Json{{"joint", robot.joints[static_cast<size_t>(robot.toolJoint)].name},
                           {"point", vec3Json(robot.toolPoint)}};
    for (const auto& n : robot.notes) out.warnings.push_back({"/robot", n});
    if (imported) *imported = robot;
    return out;
}

} // namespace maxload
