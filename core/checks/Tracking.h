#pragma once
// The closed-loop execution check: can a standard controller make the robot follow the plan
// with the motors it has?
//
// The continuous dynamics (eq. 10, the load m_L on the tool) are integrated by RK4 with
// `substeps` steps per interval under
//     tau_f = clip( tau_plan(t) + M_ff(q) (Kp (q_ref(t) - q) + Kd (qd_ref(t) - qd)) )
// on the free joints: the planned torques as the transcription interpolates them (held over an
// interval for euler, linear for trapezoidal) as feedforward, plus computed-torque PD feedback
// on the transcription's own interpolant of the planned states, Kp = omega_n^2,
// Kd = 2 zeta omega_n, so that without clipping the error obeys e'' + Kd e' + Kp e = 0.
// Every actuated torque is clipped to its motor's FULL window -K1 - K2 qd <= tau <= K1 - K2 qd
// (the plan's reserve is the feedback's room). Prescribed joints follow their continuous law
// (their own controller). The verdict: executable when the tool stays within `tolerance` of
// the planned tool path all the way.
//
// A differential drive (dynamics/ConstrainedDynamics.h) is simulated in its reduced form, the
// state (q_f, nu_f) with q_f' = (S nu)_f, so the no-slip constraint holds at every instant;
// the wheel torques are clipped to their motors' windows on the wheel speeds, and the feedback
// acts on the velocity coordinates through M_r, the pose error mapped to them by least squares
// on q_f' = S_f nu_f.

#include "model/Scenario.h"
#include "transcription/Trajectory.h"

#include <vector>

namespace maxload {

struct TrackingReport {
    bool ran = false;
    double naturalFrequency = 0.0, damping = 0.0, tolerance = 0.0; ///< rad/s, 1, m
    int substeps = 0;
    /// max over time of |tool(q(t)) - tool(q_ref(t))|, m (infinity: the simulation diverged)
    double maxDeviation = 0.0;
    double maxDeviationTime = 0.0; ///< s
    double finalError = 0.0;       ///< |tool(q(T)) - goal|, m
    /// share of the motion time each actuator's torque is clipped, 0..1, per actuator of the
    /// model (RobotModel::actuators(); 0 for those without a window)
    std::vector<double> saturatedFractionPerActuator;
    double saturatedFraction = 0.0; ///< the largest
    int saturatedActuator = -1;
    bool executable = false;
    /// The simulated motion at every RK4 step (for plots): time, planned and executed tool
    /// points, and for each actuator whether its torque was clipped in that step.
    std::vector<double> time;
    std::vector<Vec3> plannedTool, executedTool;
    std::vector<std::vector<bool>> clipped; ///< [actuator][step]
};

/// Simulates the plan under the controller of the header and judges it.
TrackingReport checkTracking(const Scenario& sc, const Trajectory& plan,
                             const TrackingSettings& settings);
inline TrackingReport checkTracking(const Scenario& sc, const Trajectory& plan) {
    return checkTracking(sc, plan, sc.tracking);
}

} // namespace maxload
