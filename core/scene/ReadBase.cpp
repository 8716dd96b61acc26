// The "base" section: what carries the arm, and which joints are the base's
// (docs/scene-format.md). Without it the joint tree implies the base (impliedBase).

#include "scene/SceneSections.h"

#include <algorithm>
#include <set>

namespace maxload::scene {

namespace {
/// /base/joints: names of joints, each once; a rail's are prismatic and stand at the root of
/// the tree or on another of the base's joints.
std::vector<int> readBaseJoints(Reader& rd, const Json& bj, const std::string& p,
                                const std::vector<Joint>& joints) {
    std::vector<int> out;
    const Json* ja = rd.member(bj, p, "joints", true);
    if (!ja) return out;
    const std::string jp = child(p, "joints");
    if (!ja->is_array() || ja->empty()) {
        rd.error(jp, std::string("must be a non-empty array of joint names, not ") +
                         (ja->is_array() ? "an empty array" : typeName(*ja)));
        return out;
    }
    for (size_t k = 0; k < ja->size(); ++k) {
        const std::string ep = child(jp, k);
        const Json& e = (*ja)[k];
        if (!e.is_string()) {
            rd.error(ep, std::string("must be a joint's name, not ") + typeName(e));
            continue;
        }
        const int i = jointIndex(joints, e.get<std::string>());
        if (i < 0)
            rd.error(ep, "no joint named '" + e.get<std::string>() + "'");
        else if (std::find(out.begin(), out.end(), i) != out.end())
            rd.error(ep, "'" + e.get<std::string>() + "' is named twice");
        else
            out.push_back(i);
    }
    for (size_t k = 0; k < out.size(); ++k) {
        const Joint& J = joints[static_cast<size_t>(out[k])];
        const std::string ep = child(jp, k);
        if (J.type != JointType::Prismatic)
            rd.error(ep, "'" + J.name + "' is revolute; a rail's joints slide (prismatic)");
        else if (J.parent >= 0 && std::find(out.begin(), out.end(), J.parent) == out.end())
            rd.error(ep, "'" + J.name + "' rides on '" +
                             joints[static_cast<size_t>(J.parent)].name +
                             "', not on the world or another of the base's joints");
    }
    return out;
}

/// /base/joints of a differential drive: x_b, y_b, phi_b in that order, as
/// docs/scene-format.md draws them (x_b sliding along world x at the root, y_b along world y on
/// it, phi_b turning about world z on y_b, every origin at zero and no rotation), so that
/// (x_b, y_b) is the reference point and phi_b the heading.
std::vector<int> readDriveJoints(Reader& rd, const Json& bj, const std::string& p,
                                 const std::vector<Joint>& joints) {
    const Json* ja = rd.member(bj, p, "joints", true);
    const std::string jp = child(p, "joints");
    if (!ja) return {};
    if (!ja->is_array() || ja->size() != 3) {
        rd.error(jp, "must name the base's three pose joints x_b, y_b, phi_b in that order");
        return {};
    }
    std::vector<int> out;
    for (size_t k = 0; k < 3; ++k) {
        const Json& e = (*ja)[k];
        const int i = e.is_string() ? jointIndex(joints, e.get<std::string>()) : -1;
        if (!e.is_string())
            rd.error(child(jp, k), std::string("must be a joint's name, not ") + typeName(e));
        else if (i < 0)
            rd.error(child(jp, k), "no joint named '" + e.get<std::string>() + "'");
        else if (std::find(out.begin(), out.end(), i) != out.end())
            rd.error(child(jp, k), "'" + e.get<std::string>() + "' is named twice");
        out.push_back(i);
    }
    if (std::count(out.begin(), out.end(), -1) > 0 ||
        std::set<int>(out.begin(), out.end()).size() != 3)
        return {};
    const char* role[3] = {"x_b", "y_b", "phi_b"};
    const Vec3 axis[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    for (size_t k = 0; k < 3; ++k) {
        const Joint& J = joints[static_cast<size_t>(out[k])];
        const std::string ep = child(jp, k);
        const JointType type = k < 2 ? JointType::Prismatic : JointType::Revolute;
        const int parent = k == 0 ? -1 : out[k - 1];
        const Vec3 worldAxis = J.rotation * J.axis;
        std::string why;
        if (J.type != type)
            why = std::string("must be ") + (k < 2 ? "prismatic" : "revolute");
        else if (J.parent != parent)
            why = k == 0 ? "must stand at the root of the tree (no parent)"
                         : "must ride on '" + joints[static_cast<size_t>(parent)].name + "'";
        else if ((worldAxis - axis[k]).norm() > 1e-9)
            why = std::string("must ") + (k < 2 ? "slide along world " : "turn about world ") +
                  "xyz"[k] + " (axis [" +
                  (k == 0   ? "1, 0, 0"
                   : k == 1 ? "0, 1, 0"
                            : "0, 0, 1") +
                  "] with no rotation)";
        else if (J.origin.norm() > 0 || !J.rotation.isIdentity(0))
            why = "must have a zero origin and no rotation (the reference point and heading)";
        if (!why.empty()) rd.error(ep, "'" + J.name + "', the base's " + role[k] + ", " + why);
    }
    return out;
}

/// A positive length of the drive at /base/<key>, m.
double driveLength(Reader& rd, const Json& bj, const std::string& p, const char* key,
                   std::optional<double> fallback = std::nullopt) {
    const auto v = rd.number(bj, p, key, fallback);
    if (!v) return 0.0;
    if (!(*v > 0) && !fallback)
        rd.error(child(p, key), "must be > 0 (got " + numberText(*v, 10) + " m)");
    else
        rd.within(child(p, key), *v, fallback ? ranges::kCoordinate : ranges::kSize);
    return *v;
}

/// /base/casters: one or more [x, y] contacts in the chassis frame, which with the wheels'
/// contacts span a support polygon.
void readCasters(Reader& rd, const Json& bj, const std::string& p, DifferentialDrive& w) {
    const Json* ca = rd.member(bj, p, "casters", true);
    const std::string cp = child(p, "casters");
    if (!ca) return;
    if (!ca->is_array() || ca->empty()) {
        rd.error(cp, "must be a non-empty array of [x, y] contacts in the chassis frame (m)");
        return;
    }
    const auto points = readPlanarPoints(rd, *ca, cp, "the chassis frame");
    if (points) w.casters = *points;
    const bool ok = points.has_value();
    if (!ok || !(w.trackWidth > 0)) return;
    const double area = polygonArea(w.contactHull());
    if (!(area > 1e-6))
        rd.error(cp, "the casters and the two wheels' contacts leave no support polygon (its "
                     "area is " +
                         numberText(area, 4) + " m^2: they lie on one line)");
}

/// A differential drive's wheels, motors and casters (docs/scene-format.md).
void readDrive(Reader& rd, const Json& bj, const std::string& p, DifferentialDrive& w) {
    w.wheelRadius = driveLength(rd, bj, p, "wheel_radius");
    w.trackWidth = driveLength(rd, bj, p, "track_width");
    w.axleOffset = driveLength(rd, bj, p, "axle_offset", 0.0);
    if (const auto I = rd.number(bj, p, "wheel_inertia", 0.0)) {
        w.wheelInertia = *I;
        if (*I < 0)
            rd.error(child(p, "wheel_inertia"),
                     "must be >= 0 (got " + numberText(*I, 10) + " kg·m^2)");
        else
            rd.within(child(p, "wheel_inertia"), *I, ranges::kInertia);
    }
    if (const Json* mo = rd.member(bj, p, "wheel_motor", true)) {
        readMotor(rd, *mo, child(p, "wheel_motor"), w.leftMotor);
        w.rightMotor = w.leftMotor;
    }
    readCasters(rd, bj, p, w);
    // null: no rows between the nodes (the constraint still holds at the nodes)
    if (const Json* st = rd.member(bj, p, "slip_tolerance", false); st && st->is_null()) {
        w.slipTolerance = 0.0;
    } else if (const auto tol = rd.number(bj, p, "slip_tolerance", w.slipTolerance)) {
        if (!(*tol > 0))
            rd.error(child(p, "slip_tolerance"),
                     "must be > 0 m/s, or null for no rows between the nodes (got " +
                         numberText(*tol, 10) + ")");
        else if (rd.within(child(p, "slip_tolerance"), *tol, {1e-9, 10, " m/s"}))
            w.slipTolerance = *tol;
    }
}
} // namespace

std::optional<std::vector<Eigen::Vector2d>>
readPlanarPoints(Reader& rd, const Json& arr, const std::string& ptr, const std::string& frame) {
    std::vector<Eigen::Vector2d> out;
    bool ok = true;
    for (size_t k = 0; k < arr.size(); ++k) {
        const Json& e = arr[k];
        const std::string ep = child(ptr, k);
        if (!e.is_array() || e.size() != 2) {
            rd.error(ep, "must be [x, y], m in " + frame);
            ok = false;
            continue;
        }
        const auto x = rd.number(e[0], child(ep, size_t(0))),
                   y = rd.number(e[1], child(ep, size_t(1)));
        ok = ok && x && y && rd.within(child(ep, size_t(0)), *x, ranges::kCoordinate) &&
             rd.within(child(ep, size_t(1)), *y, ranges::kCoordinate);
        if (x && y) out.emplace_back(*x, *y);
    }
    if (!ok) return std::nullopt;
    return out;
}

std::optional<BaseDescription> readBase(Reader& rd, const Json& doc,
                                        const std::vector<Joint>& joints) {
    const Json* bj = rd.member(doc, "", "base", false);
    const std::string p = "/base";
    if (!bj || !rd.isObject(*bj, p)) return std::nullopt;
    BaseDescription base;
    rd.choice(*bj, p, "kind", base.kind,
              {{"rail", BaseKind::Rail},
               {"fixed", BaseKind::Fixed},
               {"differential_drive", BaseKind::DifferentialDrive}});
    if (base.kind == BaseKind::DifferentialDrive) {
        rd.checkKeys(*bj, p,
                     {"kind", "joints", "wheel_radius", "track_width", "axle_offset",
                      "wheel_inertia", "wheel_motor", "casters", "slip_tolerance"});
        base.joints = readDriveJoints(rd, *bj, p, joints);
        if (base.joints.size() == 3)
            base.drive.x = base.joints[0], base.drive.y = base.joints[1],
            base.drive.phi = base.joints[2];
        readDrive(rd, *bj, p, base.drive);
        return base;
    }
    rd.checkKeys(*bj, p, {"kind", "joints"});
    if (base.kind == BaseKind::Fixed) {
        if (bj->contains("joints"))
            rd.error(child(p, "joints"), "a fixed base has no joints (remove the key)");
        return base;
    }
    base.joints = readBaseJoints(rd, *bj, p, joints);
    return base;
}

void checkJointMotors(Reader& rd, const Json& doc, const std::vector<Joint>& joints,
                      const std::optional<BaseDescription>& base) {
    const Json* ja = rd.member(doc, "", "joints", false);
    if (!ja || !ja->is_array() || ja->size() != joints.size()) return;
    for (size_t i = 0; i < joints.size(); ++i) {
        const Json& jj = (*ja)[i];
        const std::string p = child("/joints", i);
        if (!jj.is_object()) continue;
        const bool pose = base && base->kind == BaseKind::DifferentialDrive &&
                          base->contains(static_cast<int>(i));
        if (!pose)
            rd.member(jj, p, "motor", true); // required: its error if absent
        else if (jj.contains("motor"))
            rd.error(child(p, "motor"), "'" + joints[i].name +
                                            "' is a pose joint of the differential drive: the "
                                            "wheels drive it, it has no motor (remove the key)");
    }
}

void checkPrescribedJoints(Reader& rd, const std::vector<Joint>&,
                           const std::vector<RedundancyFunction>& red,
                           const std::optional<BaseDescription>& base) {
    if (!base || base->kind != BaseKind::DifferentialDrive) return;
    for (size_t k = 0; k < red.size(); ++k)
        if (red[k].prescribed >= 0 && base->contains(red[k].prescribed))
            rd.error(child(child("/redundancy", k), "prescribes"),
                     "a differential drive's pose is not a velocity coordinate: a redundancy "
                     "function may prescribe an arm joint, not x_b, y_b or phi_b");
}

} // namespace maxload::scene
