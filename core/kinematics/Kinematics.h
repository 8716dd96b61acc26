#pragma once
// Forward kinematics of the tool point, the Jacobian J (eq. 2), the augmented Jacobian
// J_a = (J; J_z; J_c) (eq. 5; a rail has no nonholonomic rows J_c), det(J_a) (eq. 7),
// resolved rates (eqs. 8-9) and a Newton inverse kinematics whose branch is chosen by a seed.

#include "model/RobotModel.h"

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace maxload {

Vec3 toolPosition(const RobotModel& model, const VecX& q);
/// World pose of every joint frame (after the joint motion), in joint order.
std::vector<Eigen::Isometry3d> jointFrames(const RobotModel& model, const VecX& q);
/// J = d(tool point)/dq, 3 x n, geometric (axis x lever arm; axis for prismatic joints).
MatX toolJacobian(const RobotModel& model, const VecX& q);
/// d(point)/dq for a point fixed on the body of joint `body`, given in world coordinates at q:
/// 3 x n, geometric (axis x lever arm for the revolute joints of the body's chain, axis for its
/// prismatic joints, zero for the joints that do not move the body).
MatX pointJacobian(const RobotModel& model, const VecX& q, int body, const Vec3& point);
/// The same from the joint frames of jointFrames(model, q), when they are at hand.
MatX pointJacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& frames, int body,
                   const Vec3& point);
/// Jdot * qd: the tool acceleration with qdd = 0 and no gravity.
Vec3 toolJacobianDotTimesRate(const RobotModel& model, const VecX& q, const VecX& qd);
/// X_z = g(q), one entry per redundancy function (eq. 6).
VecX redundancyValues(const RobotModel& model, const VecX& q);
/// J_c: the nonholonomic constraint rows of eq. (3), J_c qd = 0, c x n (c = 1 for a
/// differential-drive base: (-sin phi, cos phi, -d) on x_b, y_b, phi_b; none for a rail).
MatX nonholonomicJacobian(const RobotModel& model, const VecX& q);
/// Jdot_c qd, so that J_c qdd + Jdot_c qd = 0 keeps the constraint: -(x' cos phi + y' sin phi)
/// phi' for a differential drive.
VecX nonholonomicJacobianDotTimesRate(const RobotModel& model, const VecX& q, const VecX& qd);
/// J_a = (J; J_z; J_c), (3 + r + c) x n (eq. 5).
MatX augmentedJacobian(const RobotModel& model, const VecX& q);
double augmentedJacobianDeterminant(const RobotModel& model, const VecX& q);

/// qd = J_a^-1 (Xdot; Xz_dot; 0) (eq. 8).
VecX resolvedRates(const RobotModel& model, const VecX& q, const Vec3& xDot, const VecX& xzDot);
/// qdd = J_a^-1 ((Xddot; Xz_ddot; 0) - Jdot_a qd) (eq. 9).
VecX resolvedAccelerations(const RobotModel& model, const VecX& q, const VecX& qd,
                           const Vec3& xDdot, const VecX& xzDdot);

/// What a (near-)singular J_a loses: the joint motion in its null direction (the right singular
/// vector of the smallest singular value), e.g. "theta0 and x_b" for the paper's base
/// singularity cos(theta0) = 0 (columns 1 and 4 parallel) or "theta0" alone for the arm
/// singularity sin(theta1) + sin(theta1 + theta2) = 0 (column 1 vanishes).
struct SingularityDirection {
    double smallestSingularValue = 0.0;
    double conditionNumber = 0.0;
    std::vector<int> joints; ///< joints with |v_i| >= 0.05 in the null direction, largest first
    /// the paper's two families: "arm" when the arm alone (the base's joints held) loses the
    /// tool's motion too (its tool Jacobian's smallest singular value within ten times J_a's:
    /// the reach sin(theta1) + sin(theta1 + theta2) = 0) or the null motion leaves the base
    /// still; else "base" (the base's motion dependent on the arm's: cos(theta0) = 0 on the
    /// track, the tool on the axle's line on wheels)
    std::string kind;
    std::string text; ///< "the null motion moves theta0 and x_b"
};
SingularityDirection singularityDirection(const RobotModel& model, const VecX& q);

struct IkResult {
    bool converged = false;
    VecX q;
    double residual = 0.0; ///< max |task error| at the returned q
    int iterations = 0;
    std::string message;
};

/// Solve tool(q) = target, g(q) = xz by Newton's method on J_a from `seed`. The seed selects
/// the branch: the solution returned is the one Newton's method reaches from it. A
/// differential drive's heading phi_b stays at the seed's (its no-slip row constrains
/// velocities, not a pose: with the heading given the task rows of J_a and that row are square).
IkResult inverseKinematics(const RobotModel& model, const Vec3& target, const VecX& xz,
                           const VecX& seed, int maxIterations = 100, double tolerance = 1e-13);

} // namespace maxload
