#pragma once
// The torque-speed windows (eqs. 34-37, less task.torque_reserve): the controls' exact rows on
// u + K2 v (the free joints' torques and rates, and a differential drive's wheel torques and
// wheel speeds), and with task.limit_prescribed_torque the prescribed joints' needed torque,
// linearized. Also the window checks that checks/SolutionChecks.h reports.

#include "constraints/ConstraintFamily.h"

namespace maxload {

/// The largest violation of the plan's windows (the motor's less the reserve) and where.
struct WindowViolation {
    double amount = 0.0; ///< N·m or N (0: within every window)
    int actuator = -1;   ///< RobotModel::actuators() index (-1: none violated)
    double time = 0.0;   ///< s
};
/// At the control nodes of t, every actuator held to a window (limitedActuators).
WindowViolation windowViolationAtNodes(const Scenario& sc, const Trajectory& t);
/// On a grid `refine` times finer than the nodes: the inverse dynamics of `smooth`'s Hermite
/// interpolant (checks/SolutionChecks.h) at t.loadMass, in the actuators' terms
/// (dynamics/ConstrainedDynamics.h, actuatorTorques).
WindowViolation windowViolationOnGrid(const Scenario& sc, const Trajectory& smooth, int refine);

class TorqueWindows final : public ConstraintFamily {
public:
    TorqueWindows(const Scenario& sc, const TranscribedDynamics& tr);
    void addTo(const LinearizationPoint& at, LinearizedProblem& p) const override;
    FamilyCheck check(const Trajectory& t, const FamilyCheckOptions& o) const override;

private:
    struct Groups {
        std::vector<int> free, prescribed;
    };
    Groups addGroups(LinearizedProblem& p) const;
    void addFreeRows(int j, const Groups& g, LinearizedProblem& p) const;
    void addPrescribedRows(int j, const LinearizationPoint& at, const Groups& g,
                           LinearizedProblem& p) const;

    const Scenario& sc_;
    const TranscribedDynamics& tr_;
};

} // namespace maxload
