#pragma once
// CSV and JSON export of an ILP result. Units: kg, m, rad, s, N, N·m.
//
// CSV: one row per node j = 0..m; header `t`, then for each joint NAME in scene order
// q_NAME,qd_NAME,qdd_NAME,tau_NAME,tau_min_NAME,tau_max_NAME, then x_e,y_e,z_e,det_Ja,
// min_clearance. With euler row m has no control (its qdd and tau fields are empty); with
// trapezoidal it has both (torques at every node, linear in between). tau of a prescribed
// joint is the torque it needs; tau_min/tau_max are the motor's full window at that speed (the
// plan keeps task.torque_reserve of K1 inside it); a joint whose torque is not limited has the
// window's cells empty. No cell is inf or nan: a value that is not finite is an empty cell.

#include "ilp/IlpSolver.h"

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace maxload {

void writeTrajectoryCsv(std::ostream& out, const Scenario& sc, const Trajectory& t);

/// A trajectory for a controller (docs/cli.md, "Trajectories for controllers"): its states and
/// torques at a controller's cycle, on the transcription's own interpolant (sampleTrajectory:
/// trapezoidal q quadratic and qd, qdd, tau linear or quadratic between the nodes as the
/// transcription integrates them; euler held rates and torques), at t = k / rate, k = 0, 1, ...,
/// and at T itself when T is not a whole number of cycles. rate 0: the nodes themselves.
struct ControllerSamples {
    std::vector<double> t; ///< s
    MatX q, qd, qdd;       ///< n x rows, every joint
    MatX tau;              ///< actuators x rows (RobotModel::actuators())
    MatX wheelSpeed;       ///< wheels x rows: a differential drive's wheel rates, rad/s
};
/// Rows of a sampling at `rate` Hz over [0, T] (rate 0: m + 1).
long long controllerSampleCount(const Trajectory& t, double rate);
/// --sample-rate's row limit: 1 kHz for 16 minutes (the samples are held in memory, and the
/// file's text: about 80 MB per million rows and joint)
constexpr long long kMaxControllerSamples = 1'000'000;
ControllerSamples controllerSamples(const Scenario& sc, const Trajectory& t, double rate);
/// CSV: t, then per joint q_NAME,qd_NAME,qdd_NAME and tau_NAME where it has a motor, then per
/// wheel omega_NAME,tau_NAME. (Euler's end node has no torque of its own: the last one held.)
void writeControllerCsv(std::ostream& out, const Scenario& sc, const ControllerSamples& s);
/// YAML shaped as ROS's trajectory_msgs/JointTrajectory (ROS 2: builtin_interfaces/Duration
/// {sec, nanosec}): joint_names (every joint, scene order) and points with positions,
/// velocities, accelerations, effort (the joints' torques; empty for a differential drive,
/// whose pose joints have no motor: its wheels' torques are the CSV's) and time_from_start.
void writeJointTrajectoryYaml(std::ostream& out, const Scenario& sc, const ControllerSamples& s);

nlohmann::ordered_json resultSummaryJson(const Scenario& sc, const IlpResult& r);
/// The summary of a solve that ended in an error before it had a result (status "failed"):
/// a batch script reading the JSON learns what happened instead of finding no file.
/// The oracle's verdict (SolverSettings::checkLps): each LP's objective against Clp's, the
/// difference relative to max(1, |Clp's objective|), and the LPs whose statuses differ.
struct LpCheckSummary {
    int checked = 0;          ///< LPs re-solved
    int statusMismatches = 0; ///< one optimal, the other not (both infeasible agree)
    /// Clp's answer fails its own certificate or its gap is below -1e-6 (a tolerance's worth
    /// infeasible: with duals of 1e5-1e6, 1e-11 of violation is 1e-6 of objective): the
    /// oracle has no verdict on these, which are not compared.
    int oracleUncertified = 0;
    double worstDifference = 0.0;
    int worstLp = -1; ///< its index (1-based), -1: none
    IlpPhase worstPhase = IlpPhase::Ascent;
};
LpCheckSummary lpCheckSummary(const IlpResult& r);
/// Whether Clp's answer to an LP the oracle checked is no verdict on it
/// (LpCheckSummary::oracleUncertified): it failed its certificate, or its gap is negative beyond
/// the gap tolerance, its objective bought by row violations within its primal tolerance.
bool oracleWithoutVerdict(const IterationReport& it);

nlohmann::ordered_json failureSummaryJson(const Scenario& sc, const std::string& message);

/// A JSON document as the text the files hold: indented by 2, a final newline, and any invalid
/// UTF-8 in its strings (a scene name typed with a broken byte) replaced by U+FFFD instead of
/// failing the write.
std::string jsonFileText(const nlohmann::ordered_json& j);

} // namespace maxload
