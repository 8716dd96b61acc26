#include "report/Export.h"

#include "checks/ActiveSet.h"
#include "checks/Utilization.h"
#include "support/Format.h"

#include "geometry/Clearance.h"

#include "dynamics/ConstrainedDynamics.h"
#include "dynamics/GroundReaction.h"
#include "kinematics/Kinematics.h"
#include "transcription/Transcription.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace maxload {

namespace {
std::string g17(double v) {
    return numberText(v, 17);
}

/// A CSV cell: the number to 17 digits, empty where it is not finite (an unlimited torque
/// window, a clearance with no pair measured): no inf or nan reaches the file.
std::string cell(double v) {
    return std::isfinite(v) ? g17(v) : std::string();
}

/// A number as JSON, null where it is not finite (JSON has no inf or nan).
nlohmann::ordered_json finite(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

/// An LP's certificate (LpCertificate), null where the solver gave no duals.
nlohmann::ordered_json certificateJson(const LpCertificate& c) {
    if (!c.computed) return nullptr;
    return {{"primal_residual", finite(c.primalResidual)},
            {"dual_residual", finite(c.dualResidual)},
            {"gap", finite(c.gap)},
            {"passed", c.passed}};
}

/// The backends one LP went through (LpPolicy.h), each with its status and certificate.
nlohmann::ordered_json attemptsJson(const std::vector<LpAttempt>& attempts) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& t : attempts)
        a.push_back({{"method", lpMethodName(t.method)},
                     {"slacks", t.slacks},
                     {"status", lpStatusName(t.status)},
                     {"seconds", t.seconds},
                     {"certificate", certificateJson(t.certificate)},
                     {"message", t.message}});
    return a;
}
} // namespace

namespace {
/// One actuator's torque and its motor's full window at a row (the torque empty where a row has
/// no control: euler's last node; the window empty where the actuator is not held to one).
void writeActuatorTorque(std::ostream& out, const Scenario& sc, const Trajectory& t, int j, int k,
                         double speed, bool limited) {
    const TorqueWindow w = motorWindow(sc, k, speed);
    const bool ctrl = j < t.tau.cols(); // euler: row m has no control
    out << ',' << (ctrl ? cell(t.tau(k, j)) : "") << ',' << (limited ? cell(w.lower) : "") << ','
        << (limited ? cell(w.upper) : "");
}
} // namespace

void writeTrajectoryCsv(std::ostream& out, const Scenario& sc, const Trajectory& t) {
    const RobotModel& model = sc.model;
    const int n = model.dof(), wheels = model.actuators().wheels;
    std::vector<bool> limited(static_cast<size_t>(model.actuators().count()), false);
    for (int k : limitedActuators(sc)) limited[static_cast<size_t>(k)] = true;
    out << "t";
    for (int i = 0; i < n; ++i) {
        const std::string& name = model.joint(i).name;
        out << ",q_" << name << ",qd_" << name << ",qdd_" << name;
        if (model.actuatorOfJoint(i) >= 0)
            out << ",tau_" << name << ",tau_min_" << name << ",tau_max_" << name;
    }
    for (int k = 0; k < wheels; ++k) {
        const std::string name = model.actuatorName(k);
        out << ",omega_" << name << ",tau_" << name << ",tau_min_" << name << ",tau_max_" << name;
    }
    // with a support polygon (a wheeled base, or a scene's stability section): the ZMP
    const bool zmp = !basePolygon(sc).empty();
    if (zmp) out << ",zmp_x,zmp_y";
    out << ",x_e,y_e,z_e,det_Ja,min_clearance\n";
    // scenes without a "geometry" section leave min_clearance empty (and build no Bullet world)
    std::optional<RobotGeometry> geometry;
    if (!sc.geometry.empty()) geometry.emplace(sc), geometry->setLoadMass(t.loadMass);
    for (int j = 0; j <= t.points; ++j) {
        out << cell(t.time(j));
        const bool ctrl = j < t.tau.cols(); // euler: row m has no control
        const VecX speed = actuatorSpeeds(model, t.q.col(j), t.qd.col(j));
        for (int i = 0; i < n; ++i) {
            out << ',' << cell(t.q(i, j)) << ',' << cell(t.qd(i, j)) << ','
                << (ctrl ? cell(t.qdd(i, j)) : "");
            const int k = model.actuatorOfJoint(i);
            if (k >= 0) writeActuatorTorque(out, sc, t, j, k, speed(k), limited[size_t(k)]);
        }
        for (int k = 0; k < wheels; ++k) {
            out << ',' << cell(speed(k));
            writeActuatorTorque(out, sc, t, j, k, speed(k), limited[size_t(k)]);
        }
        if (zmp) { // empty where the floor would have to pull (F_z <= 0)
            const StabilityMargin m =
                stabilityMargin(sc, t.q.col(j), t.qd.col(j), t.qdd.col(j), t.loadMass);
            out << ',' << (m.lifts ? "" : cell(m.zmp.x())) << ','
                << (m.lifts ? "" : cell(m.zmp.y()));
        }
        const Vec3 x = toolPosition(model, t.q.col(j));
        out << ',' << cell(x.x()) << ',' << cell(x.y()) << ',' << cell(x.z()) << ','
            << cell(augmentedJacobianDeterminant(model, t.q.col(j))) << ',';
        if (geometry && !geometry->empty()) out << cell(geometry->closestAt(t.q.col(j)).distance);
        out << '\n';
    }
}

long long controllerSampleCount(const Trajectory& t, double rate) {
    if (!(rate > 0)) return t.points + 1;
    const double cycles = t.duration * rate;
    if (!std::isfinite(cycles) || cycles > 1e15) return std::numeric_limits<long long>::max();
    const long long whole = static_cast<long long>(std::floor(cycles * (1 + 1e-12)));
    const bool endOnCycle =
        std::fabs(static_cast<double>(whole) / rate - t.duration) <= 1e-12 * t.duration;
    return whole + 1 + (endOnCycle ? 0 : 1);
}

ControllerSamples controllerSamples(const Scenario& sc, const Trajectory& t, double rate) {
    const RobotModel& model = sc.model;
    const long long rows = controllerSampleCount(t, rate);
    if (rows > kMaxControllerSamples)
        throw std::runtime_error("a sampling of " + numberText(t.duration, 6) + " s at " +
                                 numberText(rate, 6) + " Hz has more than " +
                                 std::to_string(kMaxControllerSamples) + " rows");
    const int n = model.dof(), na = model.actuators().count(), nw = model.actuators().wheels;
    const int R = static_cast<int>(rows);
    ControllerSamples s{std::vector<double>(static_cast<size_t>(R)),
                        MatX(n, R),
                        MatX(n, R),
                        MatX(n, R),
                        MatX(na, R),
                        MatX(nw, R)};
    for (int k = 0; k < R; ++k) {
        TrajectorySample x;
        double time;
        if (rate > 0) { // on the interpolant; the last row at T, on a cycle or not
            time = k == R - 1 ? t.duration : k / rate;
            x = sampleTrajectory(t, time);
        } else { // the nodes as they are (euler's end node: the last torque and qdd held)
            time = t.time(k);
            const int c = std::min(k, static_cast<int>(t.tau.cols()) - 1);
            x.q = t.q.col(k), x.qd = t.qd.col(k), x.tau = t.tau.col(c);
            x.qdd = t.qdd.col(k < t.tau.cols() ? k : c);
        }
        s.t[static_cast<size_t>(k)] = time;
        s.q.col(k) = x.q, s.qd.col(k) = x.qd, s.qdd.col(k) = x.qdd, s.tau.col(k) = x.tau;
        if (nw > 0) s.wheelSpeed.col(k) = actuatorSpeeds(model, x.q, x.qd).head(nw);
    }
    return s;
}

void writeControllerCsv(std::ostream& out, const Scenario& sc, const ControllerSamples& s) {
    const RobotModel& model = sc.model;
    const int n = model.dof(), nw = model.actuators().wheels;
    out << "t";
    for (int i = 0; i < n; ++i) {
        const std::string& name = model.joint(i).name;
        out << ",q_" << name << ",qd_" << name << ",qdd_" << name;
        if (model.actuatorOfJoint(i) >= 0) out << ",tau_" << name;
    }
    for (int k = 0; k < nw; ++k)
        out << ",omega_" << model.actuatorName(k) << ",tau_" << model.actuatorName(k);
    out << '\n';
    for (size_t r = 0; r < s.t.size(); ++r) {
        const int c = static_cast<int>(r);
        out << cell(s.t[r]);
        for (int i = 0; i < n; ++i) {
            out << ',' << cell(s.q(i, c)) << ',' << cell(s.qd(i, c)) << ',' << cell(s.qdd(i, c));
            if (const int k = model.actuatorOfJoint(i); k >= 0) out << ',' << cell(s.tau(k, c));
        }
        for (int k = 0; k < nw; ++k)
            out << ',' << cell(s.wheelSpeed(k, c)) << ',' << cell(s.tau(k, c));
        out << '\n';
    }
}

namespace {
/// A YAML flow sequence of numbers (17 digits). A value that is not finite is refused: no
/// .nan or .inf reaches a controller's file.
std::string yamlList(const MatX& m, int col, const std::vector<int>& rows) {
    std::string out = "[";
    for (size_t k = 0; k < rows.size(); ++k) {
        const double v = m(rows[k], col);
        if (!std::isfinite(v))
            throw std::runtime_error("the trajectory has a value that is not finite at row " +
                                     std::to_string(col) + ": no JointTrajectory written");
        out += (k ? ", " : "") + g17(v);
    }
    return out + "]";
}
/// Text for a YAML comment: one line, control characters as spaces.
std::string commentText(std::string s) {
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
    return s;
}
/// A name as a YAML double-quoted scalar.
std::string yamlString(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\')
            out += '\\', out += static_cast<char>(c);
        else if (c < 0x20 || c == 0x7f)
            out += formatted("\\x%02x", c);
        else
            out += static_cast<char>(c);
    }
    return out + "\"";
}
} // namespace

void writeJointTrajectoryYaml(std::ostream& out, const Scenario& sc, const ControllerSamples& s) {
    const RobotModel& model = sc.model;
    const int n = model.dof();
    std::vector<int> all(static_cast<size_t>(n)), actuatorOf(static_cast<size_t>(n));
    bool everyJointDriven = model.actuators().wheels == 0;
    for (int i = 0; i < n; ++i) {
        all[static_cast<size_t>(i)] = i;
        actuatorOf[static_cast<size_t>(i)] = model.actuatorOfJoint(i);
        everyJointDriven = everyJointDriven && model.actuatorOfJoint(i) >= 0;
    }
    out << "# trajectory_msgs/JointTrajectory, written by MaxLoad: " << commentText(sc.name) << "\n"
        << "# m_L carried; positions rad or m, velocities /s, accelerations /s^2, effort N m or N\n"
        << "header:\n  stamp: {sec: 0, nanosec: 0}\n  frame_id: \"\"\n"
        << "joint_names: [";
    for (int i = 0; i < n; ++i) out << (i ? ", " : "") << yamlString(model.joint(i).name);
    out << "]\npoints:\n";
    for (size_t r = 0; r < s.t.size(); ++r) {
        const int c = static_cast<int>(r);
        const long long ns = std::llround(s.t[r] * 1e9);
        out << "  - positions: " << yamlList(s.q, c, all) << "\n"
            << "    velocities: " << yamlList(s.qd, c, all) << "\n"
            << "    accelerations: " << yamlList(s.qdd, c, all) << "\n"
            << "    effort: " << (everyJointDriven ? yamlList(s.tau, c, actuatorOf) : "[]") << "\n"
            << "    time_from_start: {sec: " << ns / 1'000'000'000
            << ", nanosec: " << ns % 1'000'000'000 << "}\n";
    }
}

bool oracleWithoutVerdict(const IterationReport& it) {
    static const double gapTolerance = LpOptions().certificateGapTolerance;
    const LpCertificate& c = it.oracleCertificate;
    return it.oracleStatus &&
           (*it.oracleStatus == LpStatus::Uncertified || (c.computed && c.gap < -gapTolerance));
}

LpCheckSummary lpCheckSummary(const IlpResult& r) {
    LpCheckSummary c;
    for (const auto& it : r.iterations) {
        if (!it.oracleStatus) continue;
        ++c.checked;
        if (oracleWithoutVerdict(it)) {
            ++c.oracleUncertified;
            continue;
        }
        const bool a = it.lpStatus == LpStatus::Optimal, b = *it.oracleStatus == LpStatus::Optimal;
        if (a != b) {
            ++c.statusMismatches;
            continue;
        }
        if (!a) continue;
        const double d = std::fabs(it.lpObjective - it.oracleObjective) /
                         std::max(1.0, std::fabs(it.oracleObjective));
        if (d > c.worstDifference || c.worstLp < 0)
            c.worstDifference = d, c.worstLp = it.index, c.worstPhase = it.phase;
    }
    return c;
}

nlohmann::ordered_json failureSummaryJson(const Scenario& sc, const std::string& message) {
    nlohmann::ordered_json j;
    j["scene"] = sc.name;
    j["status"] = ilpStatusName(IlpStatus::Failed);
    j["message"] = message;
    j["converged"] = false;
    j["m_load"] = nullptr;
    return j;
}

namespace {
using J = nlohmann::ordered_json;

/// An actuator's name (a rail's actuators are its joints; a wheel's "wheel_left" or
/// "wheel_right"), or null.
J actuatorName(const Scenario& sc, int k) {
    return k >= 0 ? J(sc.model.actuatorName(k)) : J(nullptr);
}

/// The closed-loop check (checks/Tracking.h), or null where it did not run.
J trackingJson(const Scenario& sc, const IlpResult& r) {
    if (!r.tracking.ran) return nullptr;
    auto name = [&](int k) { return actuatorName(sc, k); };
    const TrackingReport& tr = r.tracking;
    J perJoint = J::object();
    for (int k : limitedActuators(sc))
        perJoint[sc.model.actuatorName(k)] =
            tr.saturatedFractionPerActuator[static_cast<size_t>(k)];
    return J{{"executable", tr.executable},
             {"max_deviation", finite(tr.maxDeviation)},
             {"max_deviation_time", tr.maxDeviationTime},
             {"final_error", finite(tr.finalError)},
             {"saturated_fraction", tr.saturatedFraction},
             {"saturated_joint", name(tr.saturatedActuator)},
             {"saturated_fraction_per_joint", perJoint},
             {"tolerance", tr.tolerance},
             {"natural_frequency", tr.naturalFrequency},
             {"damping", tr.damping},
             {"rk4_substeps", tr.substeps}};
}

/// The clearance figures of a trajectory under keys ending in `suffix` (scenes with a
/// "geometry" section; null otherwise).
void addClearance(J& j, const ClearanceReport& c, const Trajectory& t, const std::string& suffix) {
    const bool has = !c.nodes.empty();
    j["min_clearance" + suffix] = has ? finite(c.minimum) : J(nullptr);
    j["min_clearance_pair" + suffix] = has ? J(c.minPair) : J(nullptr);
    j["min_clearance_time" + suffix] = has && c.minNode >= 0 ? J(t.time(c.minNode)) : J(nullptr);
    j["colliding_nodes" + suffix] = has ? J(c.collidingNodes) : J(nullptr);
    j["nodes_closer_than_clearance" + suffix] = has ? J(c.closeNodes) : J(nullptr);
    j["min_clearance_fine" + suffix] = has ? finite(c.fineMinimum) : J(nullptr);
    j["min_clearance_fine_pair" + suffix] = has ? J(c.finePair) : J(nullptr);
    j["min_clearance_fine_time" + suffix] = has ? J(c.fineTime) : J(nullptr);
}

/// One LP solve of the run, as iteration_log lists it.
J iterationJson(const IterationReport& it) {
    return {{"lp", it.index},
            {"phase", ilpPhaseName(it.phase)},
            {"m_load", it.loadMass},
            {"accepted", it.accepted},
            {"radius", it.radius},
            {"end_error", it.endError},
            {"state_change", it.stateChange},
            {"defect", finite(it.defect)},
            {"lp_rows", it.lpRows},
            {"lp_cols", it.lpCols},
            {"lp_seconds", it.lpSeconds},
            {"build_seconds", it.buildSeconds},
            {"lp_status", lpStatusName(it.lpStatus)},
            {"lp_method", it.lpMethod},
            {"lp_iterations", it.lpIterations},
            {"lp_objective", finite(it.lpObjective)},
            {"lp_attempts", attemptsJson(it.lpAttempts)},
            {"lp_certificate_failures", certificateFailures(it.lpAttempts)},
            {"lp_certificate", certificateJson(it.lpCertificate)}};
}

/// Per actuator: its peak share of the window, when, the seconds at the plan's limit and above
/// 99 %, and the verdict (checks/Utilization.h).
/// "optimality": null where not judged (docs/cli.md).
J optimalityJson(const OptimalityReport& o) {
    if (!o.computed) return nullptr;
    return {{"kkt_residual", finite(o.kkt.residual())},
            {"stationarity", finite(o.kkt.stationarity)},
            {"complementarity", finite(o.kkt.complementarity)},
            {"primal_infeasibility", finite(o.kkt.primal)},
            {"tolerance", o.tolerance},
            {"certified", o.certified},
            {"multipliers", o.multipliers},
            {"trust_region_active", o.trustRegionActive},
            {"refined", o.refined},
            {"objective", finite(o.objective)},
            {"smoothing", finite(o.smoothing)},
            {"refine_status", o.refineStatus},
            {"refine_iterations", o.refineIterations},
            {"refine_seconds", o.refineSeconds},
            {"load_before_refine", finite(o.loadBeforeRefine)},
            {"note", o.note}};
}

J utilizationJson(const UtilizationReport& u) {
    J out = J::array();
    for (const ActuatorUtilization& a : u.actuators)
        out.push_back({{"actuator", a.name},
                       {"limited", a.limited},
                       {"peak", finite(a.peak)},
                       {"peak_time", a.peakTime},
                       {"seconds_at_limit", a.secondsAtLimit},
                       {"seconds_above_99", a.secondsAbove99},
                       {"verdict", a.verdict}});
    return out;
}

/// Per constraint active at a node at least: its name, kind, nodes and seconds.
J activeSetJson(const ActiveSet& a) {
    J out = J::array();
    for (const ActiveConstraint& c : a.constraints)
        out.push_back({{"constraint", c.name},
                       {"kind", c.kind == ActiveConstraint::Kind::Window       ? "window"
                                : c.kind == ActiveConstraint::Kind::JointLimit ? "joint_limit"
                                : c.kind == ActiveConstraint::Kind::Clearance  ? "clearance"
                                                                               : "end_state"},
                       {"nodes", c.nodes},
                       {"seconds", c.seconds}});
    return out;
}
} // namespace

nlohmann::ordered_json resultSummaryJson(const Scenario& sc, const IlpResult& r) {
    J j;
    // the limiting and worst "joint" of a window is an actuator (a rail's: its joint)
    auto name = [&](int k) { return actuatorName(sc, k); };
    j["scene"] = sc.name;
    j["status"] = ilpStatusName(r.status);
    j["message"] = r.message;
    j["converged"] = r.status == IlpStatus::Converged;
    j["m_load_initial"] = r.initialCapacity.feasible ? J(r.initialCapacity.capacity) : J(nullptr);
    j["limiting_joint_initial"] = name(r.initialCapacity.actuator);
    j["limiting_time_initial"] =
        r.initialCapacity.node >= 0 ? J(r.initial.time(r.initialCapacity.node)) : J(nullptr);
    j["m_load"] = r.loadMass;
    j["result_source"] = resultSourceName(r.optimalSource);
    j["iterations"] = r.lpSolves;
    j["accepted_iterations"] = r.history.size();
    j["lp_fallbacks"] = r.lpFallbacks;
    j["lp_certificate_failures"] = r.lpCertificateFailures;
    if (const LpCheckSummary c = lpCheckSummary(r); c.checked > 0)
        j["lp_check"] = {{"lps", c.checked},
                         {"status_mismatches", c.statusMismatches},
                         {"oracle_uncertified", c.oracleUncertified},
                         {"worst_relative_difference", c.worstDifference},
                         {"worst_lp", c.worstLp},
                         {"worst_phase", ilpPhaseName(c.worstPhase)}};
    j["history"] = r.history;
    j["max_torque_violation_fine"] = finite(r.checks.maxTorqueViolationFine);
    j["max_torque_violation_fine_joint"] = name(r.checks.fineActuator);
    j["max_torque_violation_fine_time"] = r.checks.fineTime;
    j["max_torque_violation_nodes"] = finite(r.checks.maxTorqueViolationNodes);
    j["transcription"] = transcriptionName(sc.solver.transcription);
    j["torque_reserve"] = sc.task.torqueReserve;
    j["torque_rate_weight"] = sc.solver.torqueRateWeight;
    j["refine"] = sc.solver.refine == RefineMethod::Ipopt ? "ipopt" : "none";
    j["optimality"] = optimalityJson(r.optimality);
    j["defect"] = finite(r.checks.defect);
    j["torque_reversals"] = r.checks.torqueReversals;
    j["torque_reversals_joint"] = name(r.checks.torqueReversalsActuator);
    j["end_error"] = finite(r.endError);
    j["base_kind"] = baseKindName(sc.model.base().kind);
    j["nonholonomic_residual"] = sc.model.base().constraintCount() == 0
                                     ? J(nullptr)
                                     : J{{"nodes", finite(r.checks.noSlip.nodes)},
                                         {"fine", finite(r.checks.noSlip.fine)},
                                         {"fine_time", r.checks.noSlip.fineTime},
                                         {"unit", "m/s"}};
    j["stability"] = nullptr;
    if (r.stability.known) {
        const StabilityReport& st = r.stability;
        j["stability"] = {{"rows", sc.stability.enabled},
                          {"margin_required", sc.stability.margin},
                          {"min_margin", finite(st.minMargin)},
                          {"time", st.time},
                          {"edge", st.edge},
                          {"min_margin_fine", finite(st.minMarginFine)},
                          {"fine_time", st.fineTime},
                          {"fine_edge", st.fineEdge},
                          {"stable", st.stable()}};
    }
    j["base_motion"] = nullptr;
    if (sc.model.base().kind == BaseKind::DifferentialDrive) {
        const BaseMotion bm = baseMotion(sc.model, r.optimal);
        j["base_motion"] = {{"heading_change", bm.headingChange}, {"distance", bm.distance}};
    }
    j["rk4_tip_error"] = finite(r.checks.rk4TipError);
    j["checks_simulated"] = r.checks.simulated; // false: cancelled, fine grid/RK4/tracking null
    j["tracking"] = trackingJson(sc, r);
    j["utilization"] = utilizationJson(utilization(sc, r.optimal));
    j["utilization_initial"] = utilizationJson(utilization(sc, r.initial));
    j["active_set"] = activeSetJson(activeSet(sc, r.optimal, r.clearance, r.initial));
    addClearance(j, r.clearance, r.optimal, "");
    addClearance(j, r.initialClearance, r.initial, "_initial");
    j["clearance_required"] = sc.geometry.empty() ? J(nullptr) : J(sc.geometry.clearance);
    j["min_abs_det_Ja_initial"] = finite(r.initialSingularities.minAbsDet);
    j["near_singular_nodes_initial"] = r.initialSingularities.nearNodes;
    j["min_abs_det_Ja"] = finite(r.singularities.minAbsDet);
    j["near_singular_nodes"] = r.singularities.nearNodes;
    j["solve_seconds"] = r.solveSeconds;
    j["points"] = sc.task.points;
    j["duration"] = sc.task.duration;
    j["lp_form"] = sc.solver.lp == LpForm::Sparse ? "sparse" : "condensed";
    j["lp_method"] = sc.solver.lp == LpForm::Condensed            ? "simplex"
                     : sc.solver.lpMethod == LpAlgorithm::Simplex ? "simplex"
                     : sc.solver.lpMethod == LpAlgorithm::Clp     ? "clp"
                                                                  : "interior-point";
    if (!r.infeasibleGroups.empty()) j["infeasible_constraints"] = r.infeasibleGroups;
    J families = J::array();
    for (const FamilyCheck& c : r.constraints)
        families.push_back({{"family", c.family},
                            {"unit", c.unit},
                            {"at_nodes", finite(c.atNodes)},
                            {"between_nodes", finite(c.betweenNodes)},
                            {"at", c.nodesLabel},
                            {"where", c.where},
                            {"tolerance", c.tolerance},
                            {"passed", c.passed}});
    j["constraints"] = families;
    J its = J::array();
    for (const auto& it : r.iterations) its.push_back(iterationJson(it));
    j["iteration_log"] = its;
    j["units"] = {{"mass", "kg"},
                  {"length", "m"},
                  {"angle", "rad"},
                  {"time", "s"},
                  {"torque", "N·m (revolute) or N (prismatic)"}};
    return j;
}

std::string jsonFileText(const nlohmann::ordered_json& j) {
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

} // namespace maxload
