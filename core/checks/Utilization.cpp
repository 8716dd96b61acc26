#include "checks/Utilization.h"

#include "dynamics/ConstrainedDynamics.h"
#include "support/Format.h"

#include <algorithm>
#include <cmath>

namespace maxload {

namespace {
std::string percentText(double share) {
    return formatted("%.1f %%", 100 * share);
}

std::string verdictOf(const ActuatorUtilization& u) {
    if (!u.limited)
        return u.peak > 1 ? "prescribed: needs " + percentText(u.peak) +
                                " of its motor (not held to a window: task.limit_prescribed_torque)"
                          : "prescribed: within its motor";
    if (u.secondsAtLimit > 0) return "at its limit " + formatted("%.3g s", u.secondsAtLimit);
    return "headroom " + percentText(1 - u.peak);
}
} // namespace

UtilizationReport utilization(const Scenario& sc, const Trajectory& t) {
    UtilizationReport r;
    r.reserve = sc.task.torqueReserve;
    const RobotModel& m = sc.model;
    const std::vector<int> limited = limitedActuators(sc);
    for (int k = 0; k < m.actuators().count(); ++k) {
        ActuatorUtilization u;
        u.actuator = k;
        u.name = m.actuatorName(k);
        u.limited = std::find(limited.begin(), limited.end(), k) != limited.end();
        r.actuators.push_back(u);
    }
    for (int j = 0; j < t.tau.cols(); ++j) {
        const VecX speed = actuatorSpeeds(m, t.q.col(j), t.qd.col(j));
        for (auto& u : r.actuators) {
            const TorqueSpeedLimits& motor = m.actuatorMotor(u.actuator);
            const double share = std::fabs(t.tau(u.actuator, j) + motor.K2 * speed(u.actuator)) /
                                 motor.K1; // (eqs. 34-37: |tau + K2 v| <= K1)
            u.share.push_back(share);
            if (share > u.peak) u.peak = share, u.peakTime = t.time(j);
            // (1e-6 of K1: the LP's rounding at an active row)
            if (share >= 1 - r.reserve - 1e-6) u.secondsAtLimit += t.nodeSeconds(j);
            if (share >= 0.99) u.secondsAbove99 += t.nodeSeconds(j);
        }
    }
    for (auto& u : r.actuators) u.verdict = verdictOf(u);
    return r;
}

} // namespace maxload
