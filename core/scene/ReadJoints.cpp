// The "joints" and "tool" sections: the joint tree, each joint's limits, motor and body,
// and the tool point. (docs/scene-format.md)

#include "scene/SceneSections.h"

#include <Eigen/Eigenvalues>

namespace maxload::scene {

/// An inertia tensor must be symmetric and positive semi-definite (to its rounding).
void checkInertia(Reader& rd, const Mat3& I, const std::string& ptr) {
    const double scale = std::max(1.0, I.cwiseAbs().maxCoeff());
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
        rd.error(ptr, "inertia tensor must be symmetric");
    } else {
        const double minEig = Eigen::SelfAdjointEigenSolver<Mat3>(I).eigenvalues().minCoeff();
        if (minEig < -1e-12 * scale)
            rd.error(ptr, "inertia tensor must be positive semi-definite (smallest "
                          "eigenvalue " +
                              numberText(minEig, 10) + ")");
    }
}

void readLimits(Reader& rd, const Json& lim, const std::string& lp, Joint& J) {
    if (!rd.isObject(lim, lp)) return;
    rd.checkKeys(lim, lp, {"lower", "upper"});
    const double inf = std::numeric_limits<double>::infinity();
    J.lower = limitValue(rd, lim, lp, "lower", -inf);
    J.upper = limitValue(rd, lim, lp, "upper", inf);
    if (J.lower >= J.upper)
        rd.error(lp, "lower limit " + numberText(J.lower, 10) + " must be below upper limit " +
                         numberText(J.upper, 10));
}

void readMotor(Reader& rd, const Json& mo, const std::string& mp, TorqueSpeedLimits& motor) {
    if (!rd.isObject(mo, mp)) return;
    rd.checkKeys(mo, mp, {"K1", "K2"});
    if (auto k1 = rd.number(mo, mp, "K1")) {
        motor.K1 = *k1;
        if (*k1 <= 0)
            rd.error(child(mp, "K1"),
                     "stall torque K1 must be > 0 (got " + numberText(*k1, 10) + ")");
        else
            rd.within(child(mp, "K1"), *k1, ranges::kStallTorque);
    }
    if (auto k2 = rd.number(mo, mp, "K2")) {
        motor.K2 = *k2;
        if (*k2 < 0)
            rd.error(child(mp, "K2"),
                     "torque-speed slope K2 must be >= 0 (got " + numberText(*k2, 10) + ")");
        else
            rd.within(child(mp, "K2"), *k2, ranges::kSlope);
    }
}

/// The link body: mass, centre of mass and inertia, in the joint frame (or in a link frame
/// placed in it).
void readBody(Reader& rd, const Json& bo, const std::string& bp, Joint& J) {
    if (!rd.isObject(bo, bp)) return;
    rd.checkKeys(bo, bp, {"name", "mass", "com", "inertia", "frame"});
    J.body.name = rd.string(bo, bp, "name", J.name).value_or(J.name);
    if (auto m = rd.number(bo, bp, "mass")) {
        J.body.mass = *m;
        if (*m <= 0)
            rd.error(child(bp, "mass"), "mass must be > 0 kg (got " + numberText(*m, 10) + ")");
        else
            rd.within(child(bp, "mass"), *m, ranges::kMass);
    }
    Vec3 com = rd.vec3(bo, bp, "com", Vec3::Zero()).value_or(Vec3::Zero());
    Mat3 I = rd.mat3(bo, bp, "inertia", Mat3::Zero(), ranges::kInertia).value_or(Mat3::Zero());
    checkInertia(rd, I, child(bp, "inertia"));
    // Body data may be given in a link frame placed in the joint frame.
    if (const Json* fr = rd.member(bo, bp, "frame", false)) {
        const std::string fp = child(bp, "frame");
        if (rd.isObject(*fr, fp)) {
            rd.checkKeys(*fr, fp, {"origin", "rotation"});
            const Vec3 fo = rd.vec3(*fr, fp, "origin", Vec3::Zero()).value_or(Vec3::Zero());
            const Mat3 fR = rd.rotation(*fr, fp, "rotation").value_or(Mat3::Identity());
            com = fo + fR * com;
            I = fR * I * fR.transpose();
        }
    }
    J.body.com = com;
    J.body.inertia = 0.5 * (I + I.transpose());
}

/// One joint of /joints; its parent's name goes to `parent` (resolved once all are read).
Joint readJoint(Reader& rd, const Json& jj, const std::string& p, const std::vector<Joint>& before,
                std::string& parent) {
    Joint J;
    if (!rd.isObject(jj, p)) return J;
    rd.checkKeys(
        jj, p, {"name", "type", "parent", "origin", "rotation", "axis", "limits", "motor", "body"});
    J.name = rd.string(jj, p, "name").value_or("");
    if (J.name.empty() && jj.contains("name")) rd.error(child(p, "name"), "must not be empty");
    for (size_t k = 0; k < before.size() && !J.name.empty(); ++k)
        if (before[k].name == J.name) { // once, naming the first holder
            rd.error(child(p, "name"), "joint name '" + J.name + "' is used twice (also by " +
                                           child("/joints", k) + ")");
            break;
        }
    if (auto t = rd.string(jj, p, "type")) {
        if (*t == "revolute")
            J.type = JointType::Revolute;
        else if (*t == "prismatic")
            J.type = JointType::Prismatic;
        else
            rd.error(child(p, "type"), "must be \"revolute\" or \"prismatic\", not \"" + *t + "\"");
    }
    if (const Json* pv = rd.member(jj, p, "parent", false); pv && !pv->is_null()) {
        if (pv->is_string())
            parent = pv->get<std::string>();
        else
            rd.error(child(p, "parent"), "must be a joint name or null (the world)");
    }
    J.origin = rd.vec3(jj, p, "origin", Vec3::Zero()).value_or(Vec3::Zero());
    J.rotation = rd.rotation(jj, p, "rotation").value_or(Mat3::Identity());
    if (auto a = rd.vec3(jj, p, "axis", std::nullopt, ranges::kAxis)) {
        if (a->norm() < 1e-12)
            rd.error(child(p, "axis"), "must not be the zero vector");
        else
            J.axis = a->normalized();
    }
    if (const Json* lim = rd.member(jj, p, "limits", false))
        readLimits(rd, *lim, child(p, "limits"), J);
    // required of every joint but a wheeled base's pose joints (checkJointMotors, once the base
    // is known)
    if (const Json* mo = rd.member(jj, p, "motor", false))
        readMotor(rd, *mo, child(p, "motor"), J.motor);
    if (const Json* bo = rd.member(jj, p, "body", true)) readBody(rd, *bo, child(p, "body"), J);
    return J;
}

/// Each joint's parent by name (empty: the world): no unknown name, no joint its own parent, no
/// cycle.
void resolveParents(Reader& rd, std::vector<Joint>& joints,
                    const std::vector<std::string>& parentNames) {
    const int n = static_cast<int>(joints.size());
    for (int i = 0; i < n; ++i) {
        const std::string& pn = parentNames[static_cast<size_t>(i)];
        if (pn.empty()) continue;
        const int pi = jointIndex(joints, pn);
        const std::string p = child(child("/joints", static_cast<size_t>(i)), "parent");
        if (pi < 0)
            rd.error(p, "no joint named '" + pn + "'");
        else if (pi == i)
            rd.error(p, "a joint cannot be its own parent");
        else
            joints[static_cast<size_t>(i)].parent = pi;
    }
    // Cycle check: every chain of parents must reach the world within n steps.
    for (int i = 0; i < n; ++i) {
        int k = i, steps = 0;
        while (k >= 0 && steps <= n) k = joints[static_cast<size_t>(k)].parent, ++steps;
        if (k >= 0) {
            rd.error(child(child("/joints", static_cast<size_t>(i)), "parent"),
                     "the parents form a cycle");
            break;
        }
    }
}

std::vector<Joint> readJoints(Reader& rd, const Json& doc) {
    std::vector<Joint> joints;
    std::vector<std::string> parentNames;
    const Json* jarr = rd.member(doc, "", "joints", true);
    if (jarr && !jarr->is_array())
        rd.error("/joints", std::string("must be an array, not ") + typeName(*jarr));
    if (jarr && jarr->is_array()) {
        if (jarr->empty()) rd.error("/joints", "must list at least one joint");
        // Too many joints: that one error (every joint-count and joint-name check after it would
        // only repeat it).
        if (jarr->size() > static_cast<size_t>(kMaxJoints)) {
            rd.error("/joints", "has " + std::to_string(jarr->size()) + " joints; at most " +
                                    std::to_string(kMaxJoints) + " are supported");
            throw ScenarioError(rd.errors);
        }
        for (size_t i = 0; i < jarr->size(); ++i) {
            std::string parent;
            joints.push_back(readJoint(rd, (*jarr)[i], child("/joints", i), joints, parent));
            parentNames.push_back(parent);
        }
    }
    resolveParents(rd, joints, parentNames);
    return joints;
}

ToolSpec readTool(Reader& rd, const Json& doc, const std::vector<Joint>& joints) {
    ToolSpec tool;
    if (const Json* to = rd.member(doc, "", "tool", true); to && rd.isObject(*to, "/tool")) {
        rd.checkKeys(*to, "/tool", {"joint", "point"});
        if (auto jn = rd.string(*to, "/tool", "joint")) {
            tool.parent = jointIndex(joints, *jn);
            if (tool.parent < 0) rd.error("/tool/joint", "no joint named '" + *jn + "'");
        }
        tool.point = rd.vec3(*to, "/tool", "point").value_or(Vec3::Zero());
    }
    return tool;
}

} // namespace maxload::scene
