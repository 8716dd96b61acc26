#include "dynamics/GroundReaction.h"

#include "dynamics/RigidBodyAlgorithms.h"
#include "kinematics/Kinematics.h"

namespace maxload {

GroundWrench groundReaction(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                            double loadMass) {
    rb::RootWrench<double> root;
    rb::inverseDynamics<double>(model, q, qd, qdd, loadMass, true, 1.0, &root);
    return {root.force, root.moment};
}

std::optional<Eigen::Vector2d> zeroMomentPoint(const GroundWrench& w, double floorHeight) {
    const Vec3& F = w.force;
    const Vec3& N = w.moment;
    if (!(F.z() > 0)) return std::nullopt;
    return Eigen::Vector2d((floorHeight * F.x() - N.y()) / F.z(),
                           (N.x() + floorHeight * F.y()) / F.z());
}

std::vector<Eigen::Vector2d> basePolygon(const Scenario& sc) {
    if (sc.stability.known()) return sc.stability.polygon;
    const BaseDescription& b = sc.model.base();
    if (b.kind != BaseKind::DifferentialDrive) return {};
    return b.drive.contactHull();
}

FloorPose baseFloorPose(const Scenario& sc, const VecX& q) {
    const BaseDescription& b = sc.model.base();
    if (b.joints.empty()) return {}; // a fixed base: the world's
    const Eigen::Isometry3d F = jointFrames(sc.model, q)[static_cast<size_t>(b.joints.back())];
    const Vec3 x = F.linear().col(0);
    return {F.translation().head<2>(), std::atan2(x.y(), x.x())};
}

std::vector<Eigen::Vector2d> supportPolygonAt(const Scenario& sc, const VecX& q) {
    std::vector<Eigen::Vector2d> poly = basePolygon(sc);
    const FloorPose pose = baseFloorPose(sc, q);
    for (auto& v : poly) v = pose.toWorld(v);
    return poly;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> polygonEdge(const std::vector<Eigen::Vector2d>& poly,
                                                        size_t e) {
    const Eigen::Vector2d a = poly[e], d = poly[(e + 1) % poly.size()] - a;
    return {Eigen::Vector2d(-d.y(), d.x()).normalized(), a};
}

StabilityMargin marginAtRest(const Scenario& sc, const VecX& q) {
    const VecX zero = VecX::Zero(q.size());
    return stabilityMargin(sc, q, zero, zero, 0.0);
}

bool keepsMargin(const Scenario& sc, const StabilityMargin& s) {
    return s.margin >= sc.stability.margin - 1e-12;
}

StabilityMargin stabilityMargin(const Scenario& sc, const VecX& q, const VecX& qd, const VecX& qdd,
                                double loadMass) {
    StabilityMargin s;
    const auto poly = supportPolygonAt(sc, q);
    const GroundWrench w = groundReaction(sc.model, q, qd, qdd, loadMass);
    const auto p = zeroMomentPoint(w, sc.stability.floorHeight);
    if (!p) {
        s.lifts = true, s.margin = -kInf;
        return s;
    }
    s.zmp = *p;
    for (size_t e = 0; e < poly.size(); ++e) {
        const auto [n, a] = polygonEdge(poly, e);
        const double d = n.dot(*p - a);
        if (d < s.margin) s.margin = d, s.edge = static_cast<int>(e);
    }
    return s;
}

} // namespace maxload
