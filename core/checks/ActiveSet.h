#pragma once
// Which constraints a trajectory holds with equality, node by node: the torque windows (the
// plan's, upper or lower side, per actuator held to one), the joint limits (eq. 29, lower or
// upper, per free joint), the clearance (the closest pair at a node at d_min, and the
// intervals where it is at d_min at the ILP's points between the nodes) and the end state at
// T (eqs. 32-33: each state at X_f + e or X_f - e; with e = 0 the end positions and velocities
// are pinned, one constraint each). A constraint
// is active where it is within kActiveTolerance of its bound (the LP's rounding at an active
// row). What the optimum presses against; the multipliers say which of them cost load.

#include "geometry/Clearance.h"
#include "model/Scenario.h"
#include "transcription/Trajectory.h"

#include <string>
#include <vector>

namespace maxload {

/// Within this share of K1 (windows), rad or m (joint limits) or m (clearance) of the bound.
constexpr double kActiveTolerance = 1e-6;

struct ActiveConstraint {
    enum class Kind { Window, JointLimit, Clearance, EndState };
    Kind kind = Kind::Window;
    std::string name; ///< "theta1 torque window (upper)", "clearance link theta2 - obstacle crate"
    /// What it holds: the actuator or joint ("theta1"), the pair ("link theta2 - obstacle
    /// crate"), "" for the clearance between the nodes and for a pinned end state; and which
    /// bound (windows, limits, an end tolerance's side).
    std::string subject;
    bool upper = false;
    /// where it is active, ascending (between the nodes: the interval's first)
    std::vector<int> nodes;
    double seconds = 0.0; ///< the time those nodes stand for (Utilization.h's weights)
};

struct ActiveSet {
    std::vector<ActiveConstraint> constraints; ///< those active at one node at least
};

/// `clearance`: the trajectory's clearance report (ClearanceReport::nodes; empty: no geometry);
/// `initial`: the run's initial trajectory, whose last node at rest is X_f (IlpResult::initial).
ActiveSet activeSet(const Scenario& sc, const Trajectory& t, const ClearanceReport& clearance,
                    const Trajectory& initial);

/// "6-31, 40-50": ascending node indices as runs.
std::string nodeRuns(const std::vector<int>& nodes);

} // namespace maxload
