#pragma once
// The checks of docs/model.md ("Checks of a solution"), run on every result:
//  - dynamic consistency: the transcription's defect of the returned nodes (eq. 13 for euler);
//  - the torque windows (less the task's reserve) at every control node, and the torques'
//    reversals (chatter);
//  - continuous-time feasibility: q(t) interpolated by quintic Hermite through the nodes, torques
//    by inverse dynamics on a grid `refine` times finer, largest window violation. The Hermite
//    data at each node are q(j) and the central differences of the node positions,
//    qd = (q(j+1) - q(j-1)) / 2h and qdd = (q(j+1) - 2 q(j) + q(j-1)) / h^2 (the end nodes keep
//    their rest velocity and a one-sided acceleration). Explicit Euler's own qd(j) is the
//    forward difference of q and its qdd(j) the forward difference of qd: fed to a Hermite
//    interpolant as they are, the O(h^2) mismatch q(j+1) - q(j) - h qd(j) - h^2/2 qdd(j) is
//    absorbed by a wiggle whose acceleration is ~30 times the true one (a 180 N·m "violation"
//    on the paper scene that is an artefact of the interpolant, not of the trajectory). The
//    trapezoidal rule's node values are the motion's own to O(h^2) and are used as they are;
//  - an open-loop RK4 re-simulation of the torques as the transcription interpolates them
//    (information: the arm is open-loop unstable, so the tip drifts). The closed-loop check
//    that says whether a controller can execute the plan is checks/Tracking.h.

#include "model/Scenario.h"
#include "transcription/Trajectory.h"

namespace maxload {

struct SolutionChecks {
    Transcription transcription = Transcription::Euler;
    double defect = 0.0; ///< the transcription's defect over all joints (rad, m, /s)
    /// violation of the plan's windows (the motor's less the reserve) at the control nodes
    double maxTorqueViolationNodes = 0.0; ///< N·m or N
    double torqueReserve = 0.0;           ///< r of those windows
    /// torque reversals (torqueReversals) of each actuator held to a window, and the largest
    std::vector<int> torqueReversalsPerActuator; ///< per actuator of the model (0: not limited)
    int torqueReversals = 0;
    int torqueReversalsActuator = -1;
    double maxTorqueViolationFine = 0.0; ///< on the fine grid
    int fineActuator = -1;               ///< where the fine-grid violation is largest
    double fineTime = 0.0;
    int refine = 20;
    double endRate = 0.0;      ///< max |qd(m)|, rad/s or m/s (rest at the goal)
    double endToolError = 0.0; ///< |tool(q(m)) - goal|, m
    double rk4TipError = 0.0;  ///< |tool(q_rk4(T)) - goal|, m
    Vec3 rk4Tip = Vec3::Zero();
    int rk4Substeps = 20;
    /// a differential drive's no-slip residual |J_c qd| (m/s), at the nodes and on the
    /// transcription's interpolant `refine` times finer (zeros for a rail or a fixed base)
    NonholonomicResidual noSlip;
    /// false: the fine grid and the RK4 were not run (a cancelled solve skips them, so a cancel
    /// ends within one LP at any m); their fields are then NaN
    bool simulated = true;
};

/// Reversals of a torque series: nodes k where the change tau(k+1) - tau(k) has the opposite
/// sign of tau(k) - tau(k-1) and both changes exceed `threshold` (5 % of K1 in the checks).
int torqueReversals(const Eigen::Ref<const VecX>& series, double threshold);

/// The checks of a result. `simulate` false skips the two O(m x refine) simulations (the fine
/// grid and the RK4), leaving the node checks.
SolutionChecks checkSolution(const Scenario& sc, const Trajectory& t, NodeRates rates,
                             int refine = 20, int rk4Substeps = 20, bool simulate = true);

} // namespace maxload
