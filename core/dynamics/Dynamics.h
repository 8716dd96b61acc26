#pragma once
// Dynamics of eqs. (10)-(12) and their exact derivatives.
//
// tau = M(q, m_L) qdd + C(q, qd, m_L) (eq. 10) is evaluated by recursive Newton-Euler
// (RigidBodyAlgorithms.h). Prescribed joints (those a redundancy function fixes, e.g. theta2
// through beta) are not state variables: their q, qd, qdd are given at each node, and the state
// is X = (q_f, qd_f) of the free joints (eq. 12). Partitioning eq. (10) into free (f) and
// prescribed (p) rows,
//     qdd_f = f(X, tau_f, m_L) = M_ff^-1 (tau_f - C_f - M_fp qdd_p)                  (eq. 11)
//     tau_p = M_pf qdd_f + M_pp qdd_p + C_p     (the torque the prescribed joint needs)
// Derivatives are exact: differentiating ID(q, qd, [f; qdd_p]) = tau_f gives
//     df/dx = -M_ff^-1 dID_f/dx,  df/dtau_f = M_ff^-1,  df/dm_L = -M_ff^-1 dID_f/dm_L,
// with dID/dx from forward-mode automatic differentiation of the recursion and dID/dm_L the
// load's own share of the torques (tau is affine in m_L).

#include "model/RobotModel.h"

namespace maxload {

/// tau = ID(q, qd, qdd, m_L), gravity included (eq. 10). N·m or N per joint.
VecX inverseDynamics(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                     double loadMass);
/// d tau / d m_L: the torques that a unit point mass at the tool point needs.
VecX loadTorque(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd);
/// M(q, m_L), symmetric positive definite, n x n.
MatX massMatrix(const RobotModel& model, const VecX& q, double loadMass);
/// C(q, qd, m_L): gravity, Coriolis and centrifugal terms.
VecX biasForces(const RobotModel& model, const VecX& q, const VecX& qd, double loadMass);
/// qdd = M^-1 (tau - C), all joints free.
VecX forwardDynamics(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& tau,
                     double loadMass);
/// Kinetic energy 1/2 qd^T M qd, and potential energy of bodies and load (J).
double kineticEnergy(const RobotModel& model, const VecX& q, const VecX& qd, double loadMass);
double potentialEnergy(const RobotModel& model, const VecX& q, double loadMass);

/// q, qd, qdd of the prescribed joints at one instant (in model.prescribedJoints() order).
struct PrescribedSample {
    VecX q, qd, qdd;
};

/// The state-space dynamics of eq. (12) over the free joints, and its linearization.
///
/// The state is X = (q_f, v_f): the free joints' positions and their velocity coordinates. For a
/// rail or a fixed base v = qd (the paper's X = (q_f, qd_f)). For a differential drive
/// (dynamics/ConstrainedDynamics.h) v = nu, the admissible velocities (the wheels' speeds, then
/// the rates of the joints with motors), so that q_f' = (S(q) nu)_f has one entry more than
/// v_f and the no-slip constraint holds for every state; its accelerations are the reduced
/// form's and its controls the actuators' torques (the wheels', then the free joints').
class StateSpaceDynamics {
public:
    explicit StateSpaceDynamics(const RobotModel& model);

    int freeCount() const { return nf_; }     ///< n_q: the free joints (positions in X)
    int velocityCount() const { return nv_; } ///< n_v: the velocity coordinates in X = controls
    int stateSize() const { return nf_ + nv_; }
    int prescribedCount() const { return np_; }
    bool wheeled() const { return wheeled_; }
    /// The actuator (model.actuators() index) of each control u_k, k < n_v: the free joints'
    /// motors, or a differential drive's wheels and then its free joints'.
    const std::vector<int>& controlActuators() const { return controlActuators_; }
    const RobotModel& model() const { return model_; }

    /// Full q from free values and prescribed values.
    VecX assemble(const VecX& free, const VecX& prescribed) const;
    VecX freePart(const VecX& full) const;
    VecX prescribedPart(const VecX& full) const;
    /// The state X = (q_f, v_f) of a motion's q and qd (all joints; a differential drive's qd
    /// admissible).
    VecX stateOf(const VecX& q, const VecX& qd) const;
    /// The controls u among the actuators' torques (RobotModel::actuators() order).
    VecX controlPart(const VecX& actuatorTorques) const;
    /// Every joint's rate qd at state x (S nu for a differential drive).
    VecX jointRates(const VecX& x, const PrescribedSample& p) const;
    /// q_f' at state x: v_f, or the free rows of S nu.
    VecX positionRate(const VecX& x, const PrescribedSample& p) const;

    /// Every joint's acceleration at state x with the free velocity coordinates' rates vDot
    /// (S nu' + Sdot nu for a differential drive).
    VecX jointAccelerations(const VecX& x, const VecX& vDotFree, const PrescribedSample& p) const;
    /// d qdd / d v_f' at x (n x n_v): every joint's acceleration by the velocity coordinates'
    /// rates (unit columns on the free joints, or a differential drive's columns of S).
    MatX accelerationMap(const VecX& x, const PrescribedSample& p) const;
    /// dq_f'/dv_f at x: the identity, or a differential drive's free rows and columns of S.
    MatX positionRateMap(const VecX& x, const PrescribedSample& p) const;
    /// The mass matrix of the free velocity coordinates at x: M_ff, or M_r,ff (n_v x n_v).
    MatX controlMassMatrix(const VecX& x, double loadMass, const PrescribedSample& p) const;

    /// f(X, tau_f, m_L) of eq. (11): accelerations of the free joints (v_f').
    VecX acceleration(const VecX& x, const VecX& tauFree, double loadMass,
                      const PrescribedSample& p) const;
    /// The same with M(q, m_L) of the full q already computed (massMatrix; a differential
    /// drive's reduced form does not use it).
    VecX acceleration(const VecX& x, const VecX& tauFree, double loadMass,
                      const PrescribedSample& p, const MatX& M) const;
    /// M_ff: the free joints' block of a full mass matrix.
    MatX freeBlock(const MatX& M) const;

    struct Linearization {
        VecX f;         ///< v_f', n_v
        MatX dfdx;      ///< n_v x (n_q + n_v)
        MatX dfdtau;    ///< n_v x n_v
        VecX dfdm;      ///< n_v
        VecX tauP;      ///< torques of the prescribed joints, n_p
        MatX dtauPdx;   ///< n_p x (n_q + n_v)
        MatX dtauPdtau; ///< n_p x n_v
        VecX dtauPdm;   ///< n_p
        /// a differential drive's q_f' = (S nu)_f and its derivative by X (else empty: q_f' =
        /// v_f)
        VecX qdot;
        MatX dqdotdx; ///< n_q x (n_q + n_v)
    };
    Linearization linearize(const VecX& x, const VecX& tauFree, double loadMass,
                            const PrescribedSample& p) const;

    /// Torques of all joints for given free accelerations (the prescribed ones follow p); a
    /// differential drive: the actuators' torques (the wheels', then the joints').
    VecX jointTorques(const VecX& x, const VecX& qddFree, double loadMass,
                      const PrescribedSample& p) const;

private:
    /// The full velocity coordinates nu of state x (a differential drive).
    VecX fullRates(const VecX& x, const PrescribedSample& p) const;
    Linearization linearizeWheeled(const VecX& x, const VecX& tauFree, double loadMass,
                                   const PrescribedSample& p) const;

    const RobotModel& model_;
    int nf_, np_, nv_;
    bool wheeled_;
    std::vector<int> free_, presc_;
    std::vector<int> vFree_, vPresc_; ///< a differential drive: indices into nu
    std::vector<int> controlActuators_;
};

} // namespace maxload
