#pragma once
// The dynamics of a base whose wheels cannot slip sideways (J_c qd = 0, eq. 3), in two
// independent forms (docs/method.md, "A wheeled base"):
//
//  - reduced to the admissible velocities: qd = S(q) nu, with nu = (omega_L, omega_R, the rates
//    of the joints with motors of their own) and S spanning the null space of J_c. The actuators'
//    torques u act on nu directly (u . nu is their power), and the wheels' spin inertia I_w is
//    a constant diagonal in these coordinates:
//        M_r nu' = u - S^T (M Sdot nu + C),   M_r = S^T M S + I_w (on the wheels' entries)
//  - with multipliers: the wheels' spin energy written in q, 1/2 I_w |B^T qd|^2, gives
//        (M + I_w B B^T) qdd + C + I_w (Bdot B^T + B Bdot^T) qd - I_w dT/dphi = B u + J_c^T lambda
//        J_c qdd + Jdot_c qd = 0
//    where B(q) is the actuation map (the actuators' speeds are B^T qd) and lambda the lateral
//    force the ground exerts on the wheels (N).
//
// For a rail or a fixed base, c = 0, S = B = I and nu = qd: both forms are eq. (10)'s forward
// dynamics. M and C come from the Newton-Euler recursion (Dynamics.h) at m_L.

#include "model/RobotModel.h"

#include <vector>

namespace maxload {

/// B(q), n x n_u: the generalized forces of the actuators' torques, Q = B u; their speeds are
/// B^T qd (a wheel's: (v -/+ b/2 phi') / r).
MatX actuationMap(const RobotModel& model, const VecX& q);
/// S(q), n x (n - c): the admissible velocities qd = S nu (J_c S = 0, B^T S = I).
MatX admissibleBasis(const RobotModel& model, const VecX& q);
/// dS/dphi, n x n_u (zero for a rail or a fixed base): S depends on the heading alone.
MatX admissibleBasisByHeading(const RobotModel& model, const VecX& q);
/// Sdot nu: d/dt S(q(t)) nu at qd = S nu.
VecX admissibleBasisRate(const RobotModel& model, const VecX& q, const VecX& nu);
/// nu of an admissible qd: the actuators' speeds B^T qd.
VecX quasiVelocities(const RobotModel& model, const VecX& q, const VecX& qd);

/// The actuators along a motion (q, qd, qdd) of all joints, in RobotModel::actuators() order:
/// their speeds nu = B^T qd, accelerations nu' = B^T qdd + Bdot^T qd, and the torques that
/// move the robot so, u = S^T ID(q, qd, qdd) + I_w nu'_wheels, with their load share
/// S^T dID/dm_L (u is affine in m_L). For a rail or a fixed base these are qd, qdd, eq. (10)'s
/// torques and loadTorque, unchanged. For an admissible motion (qd = S nu, qdd = S nu' +
/// Sdot nu) the torques equal reducedInverseDynamics; elsewhere (between the nodes of an
/// interpolant) they are the actuators' share of the joint torques the motion needs.
VecX actuatorSpeeds(const RobotModel& model, const VecX& q, const VecX& qd);
VecX actuatorAccelerations(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd);
VecX actuatorTorques(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                     double loadMass);
VecX actuatorLoadTorques(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd);

/// nu' of the reduced form, from the actuators' torques u (N·m, N).
VecX reducedForwardDynamics(const RobotModel& model, const VecX& q, const VecX& nu, const VecX& u,
                            double loadMass);
/// The actuators' torques u that give nu' (the reduced form solved for u).
VecX reducedInverseDynamics(const RobotModel& model, const VecX& q, const VecX& nu,
                            const VecX& nuDot, double loadMass);

/// qdd and the multipliers lambda (N) of the form with multipliers.
struct ConstrainedAcceleration {
    VecX qdd;
    VecX lambda; ///< c: the ground's lateral force on the wheels along J_c's row
};
ConstrainedAcceleration constrainedForwardDynamics(const RobotModel& model, const VecX& q,
                                                   const VecX& qd, const VecX& u, double loadMass);

/// Kinetic energy with the wheels' spin, 1/2 qd^T M qd + 1/2 I_w |omega|^2, J.
double constrainedKineticEnergy(const RobotModel& model, const VecX& q, const VecX& qd,
                                double loadMass);

/// The reduced inverse dynamics by the Newton-Euler recursion, and its exact derivatives:
/// u = RID(q, nu, nu') = S^T ID(q, S nu, S nu' + Sdot nu) + I_w nu'_wheels (the actuators'
/// torques), with d u / dq (n columns) and d u / dnu (n_u columns) by forward-mode automatic
/// differentiation through S(q) and the recursion, and d u / dm_L (u is affine in m_L).
struct ReducedInverseDynamics {
    VecX u;
    MatX dudq, dudnu;
    VecX dudm;
};
ReducedInverseDynamics reducedInverseDynamicsWithDerivatives(const RobotModel& model, const VecX& q,
                                                             const VecX& nu, const VecX& nuDot,
                                                             double loadMass);
/// M_r = S^T M S + I_w on the wheels: the reduced form's mass matrix, n_u x n_u.
MatX reducedMassMatrix(const RobotModel& model, const VecX& q, double loadMass);

} // namespace maxload
