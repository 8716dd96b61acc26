#include "dynamics/GroundReaction.h"

#include "dynamics/RigidBodyAlgorithms.h"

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

} // namespace maxload
