// The "robot" section: a robot described by a URDF (urdf/UrdfImporter.h), mounted on the
// world or on a joint of the scene's own (a rail's slide, a wheeled base's heading), expanded
// into the "joints" and "tool" sections the rest of the loader reads. docs/urdf.md.

#include "geometry/CollisionWorld.h"
#include "scene/SceneLoader.h"
#include "scene/SceneSections.h"
#include "urdf/MeshFile.h"
#include "urdf/UrdfImporter.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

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
    bool collision = false; ///< the URDF's <collision> shapes as the scene's link bodies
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

/// A link body as the clearance will pose it: its shape in the frame `pose` of joint `joint`.
struct PlacedBody {
    std::string joint;
    ShapeSpec shape;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};
Eigen::Isometry3d isometry(const Mat3& R, const Vec3& p) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R, T.translation() = p;
    return T;
}
/// A capsule body along from..to (a sphere where they meet), as the scene reads it.
PlacedBody capsuleBody(const std::string& joint, double radius, const Vec3& from, const Vec3& to) {
    const Vec3 d = to - from;
    const Mat3 R =
        d.norm() > 1e-12
            ? Mat3(Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix())
            : Mat3::Identity();
    return {joint,
            d.norm() > 1e-12 ? ShapeSpec::capsule(radius, 0.5 * d.norm())
                             : ShapeSpec::sphere(radius),
            isometry(R, 0.5 * (from + to))};
}

/// What addCollisionBodies made of the URDF's <collision> shapes, for the notes.
struct CollisionSummary {
    int boxes = 0, spheres = 0, cylinders = 0, hulls = 0, standIns = 0, left = 0;
    std::vector<std::string> warnings; ///< one per mesh not read
    std::vector<PlacedBody> bodies;    ///< the bodies added, as /geometry/links has them
    std::string text() const {
        return std::to_string(boxes) + " box(es), " + std::to_string(spheres) + " sphere(s), " +
               std::to_string(cylinders) + " cylinder(s) (as their bounding capsules) and " +
               std::to_string(hulls) + " mesh(es) (as their convex hulls) of <collision> as " +
               "link bodies" +
               (standIns ? ", " + std::to_string(standIns) +
                               " stand-in capsule(s) for meshes "
                               "not read"
                         : std::string()) +
               (left ? "; " + std::to_string(left) +
                           " left out (shapes of no size, or on a base fixed to the world)"
                     : std::string());
    }
};

/// Where a link group's bodies are: the scene joint and, for the base link's group (placed by
/// the mount), the mount's pose.
struct BodyPlace {
    std::string joint;
    Vec3 origin = Vec3::Zero();
    Mat3 rotation = Mat3::Identity();
    Vec3 point(const Vec3& p) const { return rotation * p + origin; }
    Mat3 axes(const Mat3& R) const { return rotation * R; }
};

/// The capsule that stands for a link group's mesh where the mesh cannot be read: along the
/// link, from its joint's origin to the farthest of what it carries (its child joints'
/// origins, the tool point) and its centre of mass, as thick as a solid cylinder of the
/// link's mass with its smallest principal moment of inertia, I = m r^2 / 2 (5 cm for a link
/// without mass), but no thicker than half its length, nor thinner than 1 cm: a URDF's
/// inertias are often a generator's rough cylinders, and a capsule wider than its link would
/// meet the links two joints away. In the group's frame, m.
struct StandIn {
    Vec3 from = Vec3::Zero(), to = Vec3::Zero();
    double radius = 0.05;
};
StandIn standInCapsule(const UrdfRobot& robot, int group) {
    StandIn c;
    const RigidBody& body = group < 0 ? robot.baseBody : robot.joints[size_t(group)].body;
    double reach = -1.0;
    auto consider = [&](const Vec3& p) {
        if (p.norm() > reach) reach = p.norm(), c.to = p;
    };
    for (const Joint& J : robot.joints)
        if (J.parent == group) consider(J.origin);
    if (group >= 0 && group == robot.toolJoint) consider(robot.toolPoint);
    if (body.mass > 0) consider(body.com); // (a link that hangs below its joint, as a column)
    if (body.mass > 0) {
        const double smallest = Eigen::SelfAdjointEigenSolver<Mat3>(body.inertia).eigenvalues()(0);
        c.radius = std::sqrt(std::max(0.0, 2.0 * smallest / body.mass));
    }
    c.radius = std::max(0.01, std::min(c.radius, 0.5 * (c.to - c.from).norm()));
    return c;
}

/// A <collision> mesh as a hull body, read where the file is found; else (missing or not
/// readable) the link's stand-in capsule, once per link group, with a warning naming the file.
void addMeshBody(Json& links, const UrdfShape& sh, const UrdfRobot& robot, const BodyPlace& at,
                 const std::string& urdfDirectory, std::set<int>& standIns,
                 CollisionSummary& summary) {
    const MeshLocation where = findMeshFile(sh.mesh, urdfDirectory);
    std::string why;
    if (where.path.empty()) {
        why = "not found (looked in " + std::to_string(where.tried.size()) + " place(s)" +
              (where.tried.empty() ? std::string() : ", the first " + where.tried.front()) + ")";
    } else {
        try {
            const HullPoints hull = meshHull(where.path, sh.meshScale);
            Json points = Json::array();
            for (const auto& v : hull) points.push_back(vec3Json(v));
            links.push_back(Json{{"joint", at.joint},
                                 {"shape", "hull"},
                                 {"source", sh.mesh},
                                 {"center", vec3Json(at.point(sh.position))},
                                 {"rotation", mat3Json(at.axes(sh.rotation))},
                                 {"points", points}});
            summary.bodies.push_back({at.joint, ShapeSpec::hull(std::make_shared<HullPoints>(hull)),
                                      isometry(at.axes(sh.rotation), at.point(sh.position))});
            ++summary.hulls;
            return;
        } catch (const MeshError& e) {
            why = e.what();
            const std::string label = "mesh '" + where.path + "': "; // (said once, below)
            if (why.compare(0, label.size(), label) == 0) why = why.substr(label.size());
        }
    }
    std::string instead = "its link's stand-in capsule is there already";
    if (standIns.insert(sh.joint).second) {
        const StandIn c = standInCapsule(robot, sh.joint);
        links.push_back(Json{{"joint", at.joint},
                             {"radius", c.radius},
                             {"from", vec3Json(at.point(c.from))},
                             {"to", vec3Json(at.point(c.to))}});
        summary.bodies.push_back(capsuleBody(at.joint, c.radius, at.point(c.from), at.point(c.to)));
        instead = "a capsule along the link stands for it (radius " + numberText(c.radius, 3) +
                  " m, from the link's inertia and length)";
        ++summary.standIns;
    }
    summary.warnings.push_back("<collision> mesh '" + sh.mesh + "' of link '" + sh.link +
                               "': " + why + "; " + instead);
}

/// The URDF's <collision> shapes as /geometry/links bodies on their joints
/// (docs/scene-format.md): a box as a box, a sphere as a capsule of no length, a cylinder as
/// its bounding capsule (the caps reach r past its ends), a mesh as its convex hull (or a
/// stand-in capsule, addMeshBody). The base link's shapes ride on the scene joint it is
/// mounted on, placed by the mount; fixed to the world they are left out, as are shapes of no
/// size.
CollisionSummary addCollisionBodies(Json& doc, const UrdfRobot& robot, const std::string& mount,
                                    const Vec3& origin, const Mat3& rotation,
                                    const std::string& urdfDirectory) {
    if (!doc.contains("geometry") || !doc["geometry"].is_object()) doc["geometry"] = Json::object();
    Json& links = doc["geometry"]["links"];
    if (!links.is_array()) links = Json::array();
    CollisionSummary n;
    std::set<int> standIns;
    for (const UrdfShape& sh : robot.shapes) {
        if (sh.joint < 0 && mount.empty()) {
            ++n.left;
            continue;
        }
        const BodyPlace at = sh.joint < 0 ? BodyPlace{mount, origin, rotation}
                                          : BodyPlace{robot.joints[size_t(sh.joint)].name};
        const Vec3 p = at.point(sh.position);
        const Mat3 R = at.axes(sh.rotation);
        Json b = Json::object();
        b["joint"] = at.joint;
        if (sh.kind == UrdfShape::Kind::Mesh) {
            addMeshBody(links, sh, robot, at, urdfDirectory, standIns, n);
            continue;
        } else if (sh.kind == UrdfShape::Kind::Box && (sh.halfExtents.array() > 0).all()) {
            b["shape"] = "box", b["half_extents"] = vec3Json(sh.halfExtents);
            b["center"] = vec3Json(p), b["rotation"] = mat3Json(R), ++n.boxes;
            n.bodies.push_back({at.joint, ShapeSpec::box(sh.halfExtents), isometry(R, p)});
        } else if (sh.kind == UrdfShape::Kind::Sphere && sh.radius > 0) {
            b["radius"] = sh.radius, b["from"] = vec3Json(p), b["to"] = vec3Json(p), ++n.spheres;
            n.bodies.push_back(capsuleBody(at.joint, sh.radius, p, p));
        } else if (sh.kind == UrdfShape::Kind::Cylinder && sh.radius > 0 && sh.length >= 0) {
            const Vec3 half = 0.5 * sh.length * R.col(2);
            b["radius"] = sh.radius, b["from"] = vec3Json(p - half), b["to"] = vec3Json(p + half);
            n.bodies.push_back(capsuleBody(at.joint, sh.radius, p - half, p + half));
            ++n.cylinders;
        } else {
            ++n.left;
            continue;
        }
        links.push_back(b);
    }
    return n;
}

/// The joint frames with every joint at 0 (the pose the URDF draws), in the world: each the
/// parent's turned by the joint's rotation and moved by its origin (kinematics/FramePass.h).
std::vector<Eigen::Isometry3d> zeroPoseFrames(const std::vector<Joint>& joints) {
    std::vector<Eigen::Isometry3d> T(joints.size(), Eigen::Isometry3d::Identity());
    for (size_t i = 0; i < joints.size(); ++i) {
        const Joint& J = joints[i];
        const Eigen::Isometry3d parent = J.parent >= 0 && size_t(J.parent) < i
                                             ? T[size_t(J.parent)]
                                             : Eigen::Isometry3d::Identity();
        T[i] = parent * isometry(J.rotation, J.origin);
    }
    return T;
}

/// The pairs of the bodies added that overlap with every joint at 0, or come closer there than
/// the scene's clearance, become /geometry/ignore_pairs: bodies that meet by construction
/// (MoveIt's setup assistant disables the pairs "in collision by default" the same way); a pair
/// that is parent and child, or already listed, is not checked anyway. Returns the notes.
std::vector<std::string> ignoreOverlapsAtZero(Json& doc, const std::vector<PlacedBody>& bodies,
                                              const std::vector<Joint>& joints) {
    std::vector<std::string> notes;
    Json& geometry = doc["geometry"];
    const double clearance = geometry.contains("clearance") && geometry["clearance"].is_number()
                                 ? std::max(0.0, geometry["clearance"].get<double>())
                                 : 0.0;
    auto index = [&](const std::string& name) { return jointIndex(joints, name); };
    const std::vector<Eigen::Isometry3d> T = zeroPoseFrames(joints);
    CollisionWorld world;
    std::vector<int> id, joint;
    for (const PlacedBody& b : bodies) {
        const int j = index(b.joint);
        if (j < 0) continue;
        id.push_back(world.addBody(b.joint, b.shape, T[size_t(j)] * b.pose));
        joint.push_back(j);
    }
    std::set<std::pair<std::string, std::string>> listed;
    if (geometry.contains("ignore_pairs") && geometry["ignore_pairs"].is_array())
        for (const Json& p : geometry["ignore_pairs"])
            if (p.is_array() && p.size() == 2 && p[0].is_string() && p[1].is_string())
                listed.insert(std::minmax(p[0].get<std::string>(), p[1].get<std::string>()));
    for (size_t a = 0; a < id.size(); ++a)
        for (size_t b = a + 1; b < id.size(); ++b) {
            const int ja = joint[a], jb = joint[b];
            if (ja == jb || joints[size_t(ja)].parent == jb || joints[size_t(jb)].parent == ja)
                continue;
            const auto names = std::minmax(joints[size_t(ja)].name, joints[size_t(jb)].name);
            if (listed.count(names)) continue;
            const ClosestPoints c = world.closest(id[a], id[b]);
            if (!c.valid || c.distance >= clearance) continue;
            listed.insert(names);
            geometry["ignore_pairs"].push_back(Json::array({names.first, names.second}));
            notes.push_back("the link bodies on '" + names.first + "' and '" + names.second + "' " +
                            // (no depth: EPA's, deep inside two boxes, can be off by half)
                            (c.distance < 0 ? std::string("overlap")
                                            : "are " + numberText(c.distance, 3) + " m apart") +
                            " with every joint at 0: not checked against each other "
                            "(geometry.ignore_pairs)");
        }
    return notes;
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
    if (s.collision) {
        const std::string urdfPath = resolved(s.urdf, directory);
        const CollisionSummary c =
            addCollisionBodies(out.doc, robot, parent < 0 ? "" : s.parent, s.origin, s.rotation,
                               std::filesystem::path(urdfPath).parent_path().string());
        robot.notes.push_back(c.text());
        for (const auto& w : c.warnings) robot.notes.push_back(w);
        Reader all; // the expanded joints, as the loader will read them
        out.doc["joints"] = joints;
        const std::vector<Joint> expanded = readJoints(all, out.doc);
        if (all.errors.empty())
            for (const auto& note : ignoreOverlapsAtZero(out.doc, c.bodies, expanded))
                robot.notes.push_back(note);
    }
    out.doc["joints"] = joints;
    out.doc["tool"] = Json{{"joint", robot.joints[static_cast<size_t>(robot.toolJoint)].name},
                           {"point", vec3Json(robot.toolPoint)}};
    for (const auto& n : robot.notes) out.warnings.push_back({"/robot", n});
    if (imported) *imported = robot;
    return out;
}

} // namespace maxload
