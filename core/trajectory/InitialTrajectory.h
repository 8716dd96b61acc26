#pragma once
// The initial trajectory and its fixed-path load capacity (docs/model.md), and the singularity
// report of a trajectory.

#include "model/Scenario.h"
#include "support/SceneError.h"
#include "transcription/Trajectory.h"

#include <optional>
#include <string>
#include <vector>

namespace maxload {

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

/// The initial trajectory of docs/model.md: the tool point on the straight line start -> goal
/// with the rest-to-rest law, the redundancy function on the same law, joints by IK at every
/// node (continued from the seed's branch) with rates and accelerations from eqs. (8)-(9).
/// Throws ScenarioError naming the field for unreachable or singular points and joint limits.
Trajectory initialTrajectory(const Scenario& sc, double loadMass = 0.0);

/// Joints along the task by integrating the resolved rates of eq. (8) from q0: the tool on the
/// straight line and the redundancy functions on the time law, J_c qd = 0 on every row of J_a
/// (RK4, `substeps` per interval, the task error fed back so that the integration's error does
/// not accumulate). The motion a base with nonholonomic rows must take, where a node-wise IK
/// cannot respect the constraint. qd and qdd at the nodes are eqs. (8) and (9).
struct NodeMotion {
    MatX q, qd, qdd; ///< n x (m+1)
};
NodeMotion resolvedRateMotion(const Scenario& sc, const VecX& q0, int substeps = 20);

/// The initial trajectory (at m_L = 0) or why the task cannot be set up, as a value: computed
/// once per scene edit and shared by the views that show either.
struct InitialOutcome {
    std::optional<Trajectory> trajectory;
    std::vector<SceneIssue> issues; ///< why there is none (each naming its field)
    /// The start's IK pose when it was found, also when a later check refuses the task (the
    /// Base editor shows where the robot stands against its polygon)
    std::optional<VecX> startPose;
};
InitialOutcome tryInitialTrajectory(const Scenario& sc);

/// The actuators' torques (RobotModel::actuators(); a rail's: every joint's) along q, qd, qdd
/// at load m, at the transcription's control nodes.
MatX trajectoryTorques(const Scenario& sc, const Trajectory& t, double loadMass);

/// The largest m_L a fixed trajectory can carry: tau is affine in m_L, so each torque bound at
/// each node gives a ratio bound; the capacity is the tightest.
struct FixedPathCapacity {
    bool feasible = false;
    double capacity = 0.0; ///< kg (0 if infeasible)
    int actuator = -1;     ///< the actuator that limits it (or that is violated at m_L = 0)
    int node = -1;
    bool upperBound = true;       ///< the limiting side of the window: tau_max or tau_min
    bool loadCap = false;         ///< the task's max_load bounds it, not a motor
    double violationAtZero = 0.0; ///< when infeasible: the worst window violation at m_L = 0
    std::string message;
};
FixedPathCapacity fixedPathCapacity(const Scenario& sc, const Trajectory& t);

} // namespace maxload
