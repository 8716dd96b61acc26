#pragma once
// A discretized trajectory (nodes j = 0..m, h = T/m) as a value that can cross threads, and
// the construction of the initial trajectory and its fixed-path load capacity (MODEL.md).

#include "model/Scenario.h"

#include <string>
#include <vector>

namespace maxload {

struct Trajectory {
    double duration = 0.0; ///< T, s
    int points = 0;        ///< m
    double loadMass = 0.0; ///< m_L carried, kg
    MatX q, qd, qdd;       ///< n x (m+1), all joints; qdd column m is the ZOH end acceleration
    MatX tau;              ///< n x m: controls tau(j) held on [t_j, t_j+1]; prescribed joints:
                           ///< the torque they need
    double h() const { return duration / points; }
    double time(int j) const { return duration * j / points; }
};

/// The prescribed joints' motion at the nodes: the time law in the Euler-consistent discrete
/// form. Velocities are the law's velocities at the nodes, scaled so that the explicit Euler
/// positions q(j+1) = q(j) + h qd(j) end exactly at the end value; qdd(j) = (qd(j+1)-qd(j))/h.
/// So the prescribed joints satisfy the same Euler step (eq. 13) as the free ones, start and
/// end at rest, and reach their end values exactly.
struct PrescribedMotion {
    MatX q, qd, qdd; ///< n_p x (m+1)
};
PrescribedMotion prescribedMotion(const Scenario& sc);

/// |det(J_a)| below this at a start, goal or path node is a singular pose: an error. (Nodes
/// below SolverSettings::singularityThreshold are only flagged as near-singular.)
constexpr double kSingularDet = 1e-6;

/// det(J_a) below the threshold, or a change of its sign, along a trajectory.
struct SingularityReport {
    VecX detJa;                 ///< det(J_a) at every node
    std::vector<int> nearNodes; ///< nodes with |det(J_a)| < threshold
    double minAbsDet = 0.0;
    int minNode = 0;
};
SingularityReport singularityReport(const Scenario& sc, const Trajectory& t);

/// The initial trajectory of MODEL.md: the tool point on the straight line start -> goal with
/// the rest-to-rest law, the redundancy function on the same law, joints by IK at every node
/// (continued from the seed's branch) with rates and accelerations from eqs. (8)-(9).
/// Throws ScenarioError naming the field for unreachable or singular points and joint limits.
Trajectory initialTrajectory(const Scenario& sc, double loadMass = 0.0);

/// Torques of every joint along q, qd, qdd at load m (nodes 0..m-1).
MatX trajectoryTorques(const Scenario& sc, const Trajectory& t, double loadMass);

/// The largest m_L a fixed trajectory can carry: tau is affine in m_L, so each torque bound at
/// each node gives a ratio bound; the capacity is the tightest.
struct FixedPathCapacity {
    bool feasible = false;
    double capacity = 0.0; ///< kg (0 if infeasible)
    int joint = -1;        ///< joint that limits it (or that is violated at m_L = 0)
    int node = -1;
    bool upperBound = true;       ///< the limiting side of the window: tau_max or tau_min
    bool loadCap = false;         ///< the task's max_load bounds it, not a motor
    double violationAtZero = 0.0; ///< when infeasible: the worst window violation at m_L = 0
    std::string message;
};
/// The joints held to a torque window: the free joints, and the prescribed ones if the task
/// says so.
std::vector<int> limitedJoints(const Scenario& sc);
FixedPathCapacity fixedPathCapacity(const Scenario& sc, const Trajectory& t);

} // namespace maxload
