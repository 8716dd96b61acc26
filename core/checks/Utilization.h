#pragma once
// How much of each motor a trajectory uses: at every control node, the share of the motor's
// torque-speed window in use, |tau + K2 v| / K1 (eqs. 34-37: the window is |tau + K2 v| <= K1,
// v the actuator's speed), its peak, the time at the plan's limit (the window less the
// torque reserve) and above 99 % of the motor, and a verdict per actuator. The load an
// industrial load tool states as "utilization per axis"; which motor binds the load is the
// optimum's multipliers' to say.

#include "model/Scenario.h"
#include "transcription/Trajectory.h"

#include <string>
#include <vector>

namespace maxload {

struct ActuatorUtilization {
    int actuator = -1;   ///< RobotModel::actuators() index
    std::string name;    ///< its name (a wheel's, or its joint's)
    bool limited = true; ///< held to its window by the plan (limitedActuators)
    bool beyondMotor() const { return peak > 1; } ///< needs more than its motor has
    std::vector<double> share;   ///< |tau + K2 v| / K1 at each control node, 1 = the motor's edge
    double peak = 0.0;           ///< max of share
    double peakTime = 0.0;       ///< s, the first node at the peak
    double secondsAtLimit = 0.0; ///< s, at the plan's limit, 1 - reserve (within 1e-6 of K1)
    double secondsAbove99 = 0.0; ///< s, at 99 % of the motor or more
    /// "at its limit 0.62 s", "headroom 28.0 %" (1 - peak), "prescribed: needs 395.5 % of its
    /// motor (...)" (a prescribed joint's torque is the one its motion needs)
    std::string verdict;
};

struct UtilizationReport {
    double reserve = 0.0; ///< the plan's torque reserve, a share of K1
    std::vector<ActuatorUtilization> actuators;
};

/// The nodes' time: each control node stands for its share of [0, T], trapezoidal h (h/2 at
/// the ends), euler h (its torque held over the interval after it).
UtilizationReport utilization(const Scenario& sc, const Trajectory& t);

} // namespace maxload
