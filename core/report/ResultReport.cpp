#include "report/ResultReport.h"

#include "checks/ActiveSet.h"
#include "checks/Utilization.h"

#include "kinematics/Kinematics.h"
#include "report/Export.h"
#include "support/Format.h"
#include "support/SceneError.h"
#include "transcription/Transcription.h"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace maxload {

std::string scenarioSetup(const Scenario& sc) {
    return formatted("m = %d intervals, T = %g s, transcription: %s, torque reserve %g %%, LP "
                     "form: %s",
                     sc.task.points, sc.task.duration, transcriptionName(sc.solver.transcription),
                     100 * sc.task.torqueReserve,
                     sc.solver.lp == LpForm::Sparse ? "sparse" : "condensed (eq. 45)");
}

namespace {
using Tone = ReportTone;

// What each part of the summary means, for a reader who has not read the paper (the app shows
// these as tooltips).
constexpr const char* kHelpInitial =
    "The initial trajectory: the tool on the straight line from start to goal, timed by the "
    "task's time law, the redundancy functions (beta) fixing the base. Its fixed-path capacity is "
    "the heaviest load whose torques stay inside every motor's window (eqs. 34-37, less the "
    "torque reserve) along that path, and the joint that limits it. The ILP starts from it.";
constexpr const char* kHelpResult =
    "How the Iterative Linear Programming ended. Converged: m_L and the trajectory stopped "
    "changing (solver.stop_load_change) and the dynamics' defect was polished to "
    "solver.polish_defect. Otherwise the best dynamically consistent trajectory found is "
    "returned, and the reason given.";
constexpr const char* kHelpConverged =
    "The ILP met its stop test: m_L and the trajectory stopped changing, the dynamics hold at "
    "the nodes.";
constexpr const char* kHelpExecutable =
    "A controller can carry out the plan: simulated through the continuous dynamics under "
    "computed-torque PD feedback, each motor clipped to its full window, the tool stays within "
    "the tolerance of the planned path (closed loop, below).";
constexpr const char* kHelpConstraintsMet =
    "Every constraint family (torque windows, joint limits, end state, clearance) holds at the "
    "nodes, where the LP imposes it.";
constexpr const char* kHelpClear =
    "No collision body comes closer than d_min (geometry.clearance) to another, at the nodes "
    "or on the finer grid between them.";
constexpr const char* kHelpSingular =
    "|det(J_a)| of the augmented Jacobian stays above solver.singularity_threshold at every "
    "node: near a singularity small tool motions need large joint rates.";
constexpr const char* kHelpChecks =
    "Defect: the largest residual of the transcription's equations of motion between nodes, in "
    "state units (rad, m, rad/s, m/s): how far the trajectory is from obeying the dynamics. "
    "Torque reversals: node-to-node changes of a torque of more than 5 % of its K1 that change "
    "sign, the chatter a motor cannot follow. End error: the final state's largest distance from "
    "the goal state. Open-loop RK4: the planned torques integrated without feedback; "
    "information only, since open-loop drift is expected; the closed loop is the verdict.";
constexpr const char* kHelpConstraints =
    "Each constraint family's largest violation (0 when it holds). At the nodes: where the LP "
    "imposes it, so it must be about 0. Between them: on a grid 20 times finer, the trajectory "
    "interpolated, information on what happens between the samples. Torque windows: "
    "-(1 - r) K1 <= tau + K2 qd <= (1 - r) K1, in N·m (revolute) or N (prismatic). Joint limits "
    "in rad or m. End state: the final state against the task's tolerances.";
constexpr const char* kHelpTracking =
    "The plan run through the continuous dynamics (RK4) under computed-torque PD feedback with "
    "these gains, each motor's torque clipped to its full window: executable if the tool stays "
    "within the tolerance of the planned path. 'Clipped' is the share of the time a motor was "
    "at its limit.";
constexpr const char* kHelpUtilization =
    "How much of each motor the trajectory uses: the share of its torque-speed window, "
    "|tau + K2 qd| / K1 (1 is the motor's edge), at its peak over the nodes; 'at its limit' "
    "says how long the plan holds it at its window less the torque reserve, 'headroom' how much "
    "of the motor is left at the peak.";
constexpr const char* kHelpClearance =
    "The smallest distance between collision bodies (link capsules, the load, obstacles) along "
    "the trajectory: at the nodes, where the ILP keeps d_min, and on the finer grid between "
    "them.";
constexpr const char* kHelpWarning =
    "Near a singularity of the augmented Jacobian J_a the inverse kinematics needs large joint "
    "rates for small tool motions; change the redundancy (beta) profile or the end points.";
constexpr const char* kHelpFallbacks =
    "LPs that the interior point did not answer with a certified optimum, solved again by Clp "
    "or lp_solve (docs/method.md); the answer is certified either way.";
constexpr const char* kHelpLpCheck =
    "--check-lps: every LP of the run solved again by COIN-OR Clp, and the largest relative "
    "difference of the objectives: an oracle for the LP solvers. An LP where Clp's own answer "
    "fails the certificate, or buys objective by its tolerance's infeasibility (a gap below "
    "-1e-6), is not compared.";
constexpr const char* kHelpInfeasible =
    "The groups of constraints of the infeasible LP that cannot all hold together: loosen one "
    "(a motor's K1, the duration, a joint limit, a tolerance) or move the end points.";

constexpr const char* kHelpStable =
    "The zero-moment point of the floor's reaction (every body's and the load's gravity and "
    "inertial forces) stays inside the support polygon at every node and between them: the "
    "robot does not tip. 'tips over': it leaves the polygon somewhere (see the stability line; "
    "turn the scene's stability rows on to keep it inside).";

const char* const kHelpOptimality =
    "Whether the result is a local optimum of the transcribed problem: its first-order (KKT) "
    "conditions hold to the tolerance, with the multipliers named. Stationarity: how far the "
    "objective's gradient is from the rows' and bounds' (kg per unit of a variable); "
    "complementarity: a multiplier times its constraint's distance from the bound it holds; "
    "primal: the largest violation. Without the refinement the multipliers are those of the LP "
    "about the result; where its step ends on the trust region, the ILP had not finished "
    "climbing.";

const char* const kHelpSensitivity =
    "How the optimal objective (m_L less the smoothing and the end error's weight) changes with "
    "each parameter, to first order, from the multipliers at the certified optimum (the "
    "envelope theorem; nothing is re-solved). 'degenerate': the active constraints' gradients "
    "are dependent, the multipliers are not unique, and this parameter moves along that "
    "dependence: there is no single derivative (re-solve with the change: maxload-cli whatif).";

ReportSection helped(const char* help, ReportSection s) {
    s.help = help;
    return s;
}

/// Actuator k's name (a rail's actuators are its joints), "?" for none.
std::string actuatorName(const Scenario& sc, int k) {
    return k >= 0 && k < sc.model.actuators().count() ? sc.model.actuatorName(k) : "?";
}

ReportSection initialSingularityWarning(const IlpResult& r) {
    const SingularityReport& s = r.initialSingularities;
    return helped(
        kHelpWarning,
        {"warning",
         {{formatted("the initial trajectory passes near a singularity of J_a at %zu node(s); "
                     "smallest |det(J_a)| = %.3g at t = %.4g s",
                     s.nearNodes.size(), s.minAbsDet, r.initial.time(s.minNode)),
           Tone::Warning}}});
}

ReportSection initialCapacity(const IlpResult& r) {
    const FixedPathCapacity& cap = r.initialCapacity;
    return helped(kHelpInitial,
                  {"initial trajectory",
                   {{cap.feasible ? formatted("fixed-path capacity m_L = %.6f kg (%s)",
                                              cap.capacity, cap.message.c_str())
                                  : cap.message}},
                   true});
}

ReportSection outcome(const IlpResult& r) {
    return helped(kHelpResult,
                  {"result",
                   {{formatted("%s (%d LP solves, %.3f s): %s", ilpStatusName(r.status), r.lpSolves,
                               r.solveSeconds, r.message.c_str()),
                     r.status == IlpStatus::Converged ? Tone::Plain : Tone::Bad}},
                   true});
}

/// The verdicts a user acts on, each a badge: the solve converged, a controller can execute
/// the plan, the result keeps clear of obstacles, meets every constraint family where the LP
/// imposes it, and stays away from singularities.
ReportSection verdicts(const Scenario& sc, const IlpResult& r) {
    ReportSection s{"verdict", {}};
    s.badges = true;
    const bool converged = r.status == IlpStatus::Converged;
    s.lines.push_back({ilpStatusName(r.status), converged ? Tone::Good : Tone::Bad,
                       converged ? kHelpConverged : kHelpResult});
    if (r.tracking.ran)
        s.lines.push_back(r.tracking.executable
                              ? ReportLine{"executable", Tone::Good, kHelpExecutable}
                              : ReportLine{"NOT executable", Tone::Bad, kHelpExecutable});
    bool met = true;
    for (const FamilyCheck& c : r.constraints) met = met && c.passed;
    if (!r.constraints.empty())
        s.lines.push_back(met ? ReportLine{"constraints met", Tone::Good, kHelpConstraintsMet}
                              : ReportLine{"constraints violated", Tone::Bad, kHelpConstraintsMet});
    if (!r.clearance.nodes.empty()) {
        const ClearanceReport& c = r.clearance;
        const bool clear = c.collidingNodes == 0 && c.closeNodes == 0 &&
                           !(c.fineMinimum < sc.geometry.clearance - 1e-6);
        s.lines.push_back(clear ? ReportLine{"clear of obstacles", Tone::Good, kHelpClear}
                          : c.collidingNodes > 0 || c.fineMinimum < 0
                              ? ReportLine{"collides", Tone::Bad, kHelpClear}
                              : ReportLine{"closer than d_min", Tone::Bad, kHelpClear});
    }
    if (r.optimality.computed)
        s.lines.push_back(
            r.optimality.certified
                ? ReportLine{"local optimum certified", Tone::Good, kHelpOptimality}
                : ReportLine{"optimum not certified", Tone::Warning, kHelpOptimality});
    if (r.stability.known) {
        s.lines.push_back(r.stability.stable() ? ReportLine{"stable", Tone::Good, kHelpStable}
                                               : ReportLine{"tips over", Tone::Bad, kHelpStable});
    }
    s.lines.push_back(r.singularities.nearNodes.empty()
                          ? ReportLine{"away from singularities", Tone::Good, kHelpSingular}
                          : ReportLine{"near a singularity", Tone::Warning, kHelpSingular});
    return s;
}

/// The headline: m_L and its gain over the initial trajectory's capacity.
ReportSection loadMass(const IlpResult& r) {
    const FixedPathCapacity& cap = r.initialCapacity;
    if (r.status != IlpStatus::Converged && r.optimalSource != ResultSource::Ilp)
        return {"",
                {{formatted("best consistent result: %s, m_L = %.6f kg",
                            resultSourceName(r.optimalSource), r.loadMass)}}};
    std::string text = formatted("m_L = %.6f kg", r.loadMass);
    if (cap.feasible && cap.capacity > 0)
        text += formatted(" (initial trajectory %.6f kg, %+.1f %%)", cap.capacity,
                          100.0 * (r.loadMass / cap.capacity - 1.0));
    return {"", {{text, Tone::Good}}};
}

/// The checks of a solution (docs/model.md) beyond the constraint families: the transcription's
/// defect, the torques' reversals, the end error and the open-loop RK4 (information).
ReportSection checks(const Scenario& sc, const IlpResult& r) {
    const SolutionChecks& ch = r.checks;
    ReportSection s{"checks", {}};
    s.help = kHelpChecks;
    s.lines.push_back(
        {formatted("%s defect %.2e; torque reversals (changes of more than 5 %% of K1 that change "
                   "sign): %d",
                   transcriptionName(ch.transcription), ch.defect, ch.torqueReversals) +
         (ch.torqueReversals > 0 ? " (" + actuatorName(sc, ch.torqueReversalsActuator) + ")" : "") +
         ";"});
    if (sc.model.base().kind == BaseKind::DifferentialDrive) {
        const BaseMotion bm = baseMotion(sc.model, r.optimal);
        s.lines.push_back({formatted("no-slip residual |J_c qd| %.2e m/s at the nodes, %.2e on the "
                                     "%dx grid (t = %.4g s); the base turns by %.1f deg and its "
                                     "reference point moves %.3f m",
                                     ch.noSlip.nodes, ch.noSlip.fine, ch.refine, ch.noSlip.fineTime,
                                     bm.headingChange * 180 / std::numbers::pi, bm.distance)});
    }
    if (r.stability.known) {
        const StabilityReport& st = r.stability;
        std::string line = formatted("stability: the ZMP's smallest margin inside the support "
                                     "polygon %.4g m at the nodes (t = %.4g s, edge %d)",
                                     st.minMargin, st.time, st.edge);
        if (std::isfinite(st.minMarginFine))
            line += formatted(", %.4g m on the %dx grid (t = %.4g s)", st.minMarginFine, ch.refine,
                              st.fineTime);
        s.lines.push_back(
            {line + (sc.stability.enabled ? formatted(" (rows keep %.4g m)", sc.stability.margin)
                                          : std::string(" (no rows)"))});
    }
    if (!ch.simulated) {
        s.lines.push_back({"the finer grid, the RK4 and the closed-loop check: not run (the solve "
                           "was cancelled)"});
        s.lines.push_back({formatted("end error %.2e", r.endError)});
        return s;
    }
    s.lines.push_back(
        {std::isfinite(ch.rk4TipError)
             ? formatted("end error %.2e; open-loop RK4 of the torques drifts %.3g m from the "
                         "goal (information)",
                         r.endError, ch.rk4TipError)
             : formatted("end error %.2e; the open-loop RK4 of the torques diverges "
                         "(information)",
                         r.endError)});
    return s;
}

/// One line per constraint family (constraints/ConstraintFamily.h): how far the result violates
/// it at the nodes, where the LP imposes it, and between them.
ReportSection constraintFamilies(const IlpResult& r) {
    ReportSection s{"constraints (largest violation)", {}};
    s.help = kHelpConstraints;
    for (const FamilyCheck& c : r.constraints) {
        std::string text = c.family + formatted(": %.3g %s", c.atNodes, c.nodesLabel.c_str());
        if (std::isfinite(c.betweenNodes))
            text += formatted(", %.3g between them (%dx grid)", c.betweenNodes, kFineGrid);
        text += ", in " + c.unit;
        const double worst =
            std::isfinite(c.betweenNodes) ? std::max(c.atNodes, c.betweenNodes) : c.atNodes;
        if (!c.where.empty() && worst > c.tolerance) text += "; worst: " + c.where;
        if (!c.passed) text += "; VIOLATED at the nodes";
        s.lines.push_back({text, c.passed ? Tone::Plain : Tone::Bad});
    }
    return s;
}

/// The closed-loop verdict: what a controller makes of the plan (checks/Tracking.h).
ReportSection tracking(const Scenario& sc, const TrackingReport& t) {
    std::string clipped = "no torque clipped";
    if (t.saturatedActuator >= 0 && t.saturatedFraction > 0)
        clipped = formatted("%.1f %% of the time", 100 * t.saturatedFraction) + " clipped (" +
                  actuatorName(sc, t.saturatedActuator) + ")";
    ReportSection s{formatted("closed loop (computed-torque PD, %g rad/s, zeta %g, motors' full "
                              "windows)",
                              t.naturalFrequency, t.damping),
                    {}};
    s.help = kHelpTracking;
    s.lines.push_back(
        t.executable ? ReportLine{"executable", Tone::Good}
                     : ReportLine{formatted("NOT executable (tolerance %g mm)", 1e3 * t.tolerance),
                                  Tone::Bad});
    if (!std::isfinite(t.maxDeviation))
        s.lines.push_back({"the simulation diverged; " + clipped, Tone::Bad});
    else
        s.lines.push_back(
            {formatted("tool %s %.3g mm %s the plan (largest at t = %.4g s), %.3g "
                       "mm from the goal at T; ",
                       t.executable ? "within" : "strays up to", 1e3 * t.maxDeviation,
                       t.executable ? "of" : "from", t.maxDeviationTime, 1e3 * t.finalError) +
             clipped});
    return s;
}

/// Whether the result is a KKT point of the transcribed problem (ilp/Optimality.h), with
/// which multipliers, and what the refinement did.
ReportSection optimality(const IlpResult& r) {
    const OptimalityReport& o = r.optimality;
    ReportSection s{"optimality", {}};
    s.help = kHelpOptimality;
    const KktResidual& k = o.kkt;
    s.lines.push_back(
        {formatted("%s: KKT residual %.3g (stationarity %.3g, complementarity %.3g, primal %.3g; "
                   "tolerance %g) with %s",
                   o.certified ? "local optimum certified" : "not certified", k.residual(),
                   k.stationarity, k.complementarity, k.primal, o.tolerance,
                   o.multipliers.c_str()) +
             (o.trustRegionActive ? "; that LP's step ends on its trust region" : "") +
             (o.certified || k.worstColumn.empty() ? "" : "; largest residual at " + k.worstColumn),
         o.certified ? Tone::Plain : Tone::Warning});
    s.lines.push_back({formatted("stated objective %.9g kg: m_L less %.3g kg of torque smoothing "
                                 "and %.3g kg of end-error weight (eq. 46)",
                                 o.objective, o.smoothing, o.endErrorCost)});
    if (!o.refineStatus.empty())
        s.lines.push_back(
            {formatted("refinement (Ipopt, %d iterations, %.3f s): %s; ", o.refineIterations,
                       o.refineSeconds, o.refineStatus.c_str()) +
                 (o.refined ? formatted("m_L %+.3g kg and objective %+.3g kg over the ILP's "
                                        "polished %.9g kg",
                                        r.loadMass - o.loadBeforeRefine,
                                        o.objective - o.objectiveBeforeRefine, o.loadBeforeRefine)
                            : o.note),
             o.refined ? Tone::Plain : Tone::Warning});
    else if (!o.note.empty())
        s.lines.push_back({o.note});
    return s;
}

/// Each motor's peak share of its window and its verdict (checks/Utilization.h), on one line.
ReportLine utilizationLine(const UtilizationReport& u) {
    std::string text;
    bool beyond = false;
    for (const ActuatorUtilization& a : u.actuators) {
        text += (text.empty() ? "" : "; ") + a.name + formatted(" %.1f %%", 100 * a.peak) +
                (a.limited         ? " (" + a.verdict + ")"
                 : a.beyondMotor() ? " (prescribed: beyond its motor)"
                                   : " (prescribed)");
        beyond = beyond || a.beyondMotor();
    }
    return {text, beyond ? Tone::Warning : Tone::Plain};
}

ReportLine initialUtilization(const Scenario& sc, const IlpResult& r) {
    ReportLine l = utilizationLine(utilization(sc, r.initial));
    l.text = "initial trajectory: " + l.text;
    return l;
}

ReportSection motorUtilization(const Scenario& sc, const IlpResult& r) {
    return helped(kHelpUtilization,
                  {formatted("motor utilization (peak of |tau + K2 qd| / K1 at the nodes; the "
                             "plan's limit %g %%)",
                             100 * (1 - sc.task.torqueReserve)),
                   {utilizationLine(utilization(sc, r.optimal)), initialUtilization(sc, r)}});
}

ReportSection clearance(const Scenario& sc, const char* what, const ClearanceReport& c,
                        const Trajectory& t, bool isResult) {
    const bool violated = c.collidingNodes > 0 || c.closeNodes > 0;
    return helped(
        kHelpClearance,
        {std::string("clearance (") + what + ")",
         {{formatted("smallest %.4g m (%s) at t = %.4g s; %d node(s) colliding, %d closer "
                     "than d_min = %g m",
                     c.minimum, c.minPair.c_str(), t.time(c.minNode), c.collidingNodes,
                     c.closeNodes, sc.geometry.clearance),
           isResult && violated ? Tone::Bad : Tone::Plain},
          {formatted("between the nodes (%dx grid): smallest %.4g m (%s) at t = %.4g s", kFineGrid,
                     c.fineMinimum, c.finePair.c_str(), c.fineTime),
           isResult && c.fineMinimum < sc.geometry.clearance - 1e-9 ? Tone::Bad : Tone::Plain}}});
}

void addSingularityWarnings(std::vector<ReportSection>& out, const Scenario& sc,
                            const IlpResult& r) {
    const SingularityReport& s = r.singularities;
    if (s.nearNodes.empty()) return;
    const SingularityDirection d = singularityDirection(sc.model, r.optimal.q.col(s.minNode));
    out.push_back(helped(
        kHelpWarning,
        {"warning", {{"near a " + d.kind + " singularity of J_a: " + d.text, Tone::Warning}}}));
    out.push_back(helped(
        kHelpWarning, {"warning",
                       {{formatted("%zu node(s) near a singularity of J_a (|det| < %g); smallest "
                                   "|det(J_a)| = %.3g at t = %.4g s",
                                   s.nearNodes.size(), sc.solver.singularityThreshold, s.minAbsDet,
                                   r.optimal.time(s.minNode)),
                         Tone::Warning}}}));
}

ReportSection lpFallbacks(const IlpResult& r) {
    return helped(
        kHelpFallbacks,
        {"LP fallbacks",
         {{formatted("%d of %d LPs answered by a second backend (%d interior-point answers "
                     "failed their certificate; each LP's backends: maxload-cli --verbose, or "
                     "the JSON's iteration_log)",
                     r.lpFallbacks, r.lpSolves, r.lpCertificateFailures)}}});
}

ReportSection lpCheck(const LpCheckSummary& c) {
    std::string text = formatted("%d LPs, ", c.checked);
    if (c.worstLp > 0)
        text += formatted("largest objective difference %.3g (relative to max(1, |Clp|)) at LP %d "
                          "(%s)",
                          c.worstDifference, c.worstLp, ilpPhaseName(c.worstPhase));
    text += formatted("; %d with different status", c.statusMismatches);
    if (c.oracleUncertified > 0)
        text += formatted("; %d not compared, where Clp's own answer fails its certificate or "
                          "its gap is below -1e-6",
                          c.oracleUncertified);
    return helped(kHelpLpCheck, {"LP check (each LP solved again by Clp)", {{text}}});
}

ReportSection infeasibleGroups(const IlpResult& r) {
    ReportSection s{"constraints that cannot all hold", {}};
    s.list = true;
    s.help = kHelpInfeasible;
    for (const auto& g : r.infeasibleGroups) s.lines.push_back({g, Tone::Bad});
    return s;
}

std::vector<ReportSection> summarySections(const Scenario& sc, const IlpResult& r) {
    std::vector<ReportSection> out;
    if (!r.initialSingularities.nearNodes.empty()) out.push_back(initialSingularityWarning(r));
    out.push_back(initialCapacity(r));
    out.push_back(outcome(r));
    out.push_back(loadMass(r));
    out.push_back(verdicts(sc, r));
    out.push_back(checks(sc, r));
    if (!r.constraints.empty()) out.push_back(constraintFamilies(r));
    if (r.optimality.computed) out.push_back(optimality(r));
    if (r.optimal.tau.cols() > 0) out.push_back(motorUtilization(sc, r));
    if (r.tracking.ran) out.push_back(tracking(sc, r.tracking));
    if (!r.clearance.nodes.empty()) {
        out.push_back(clearance(sc, "result", r.clearance, r.optimal, true));
        out.push_back(clearance(sc, "initial trajectory", r.initialClearance, r.initial, false));
    }
    addSingularityWarnings(out, sc, r);
    if (r.lpFallbacks > 0) out.push_back(lpFallbacks(r));
    if (const LpCheckSummary c = lpCheckSummary(r); c.checked > 0) out.push_back(lpCheck(c));
    if (!r.infeasibleGroups.empty()) out.push_back(infeasibleGroups(r));
    return out;
}
} // namespace

ResultReport makeResultReport(const Scenario& sc, const IlpResult& r) {
    ResultReport report;
    report.scene = sc.name;
    report.setup = scenarioSetup(sc);
    report.sections = summarySections(sc, r);
    report.json = resultSummaryJson(sc, r);
    return report;
}

namespace {
/// One sensitivity in the user's units: "+1 N·m of theta1 stall torque K1: +0.09 kg".
std::string sensitivityText(const Sensitivity& s) {
    if (s.degenerate)
        return s.label + " (" + s.parameter + "): degenerate, the multipliers do not determine it";
    return formatted("%s = %.6g %s (%s): %+.4g kg per %s, %+.4g kg for +1 %%", s.label.c_str(),
                     s.value, s.unit.c_str(), s.parameter.c_str(), s.derivative, s.unit.c_str(),
                     s.perPercent());
}

ReportSection sensitivitySection(const SensitivityReport& s) {
    ReportSection out{"sensitivities (d objective / d parameter at the certified optimum, "
                      "envelope theorem; kg of stated objective)",
                      {}};
    out.list = true;
    out.help = kHelpSensitivity;
    if (!s.computed) {
        out.lines.push_back({"not computed: " + s.why, Tone::Warning});
        return out;
    }
    for (const Sensitivity& x : s.items)
        out.lines.push_back({sensitivityText(x), x.degenerate ? Tone::Warning : Tone::Plain});
    out.lines.push_back(
        {formatted("%d active rows, %d columns at a bound, %d dependent "
                   "direction(s) among their gradients (%.3f s)",
                   s.activeRows, s.activeBounds, s.dependentDirections, s.seconds)});
    return out;
}
} // namespace

nlohmann::ordered_json sensitivityJson(const Json& doc, const SensitivityReport& s) {
    using J = nlohmann::ordered_json;
    if (!s.computed) return J{{"computed", false}, {"why", s.why}, {"parameters", J::array()}};
    J items = J::array();
    for (const Sensitivity& x : s.items) {
        std::string pointer;
        try {
            pointer = pointerOfPath(doc, x.parameter);
        } catch (const std::exception&) {
        }
        items.push_back({{"parameter", x.parameter},
                         {"pointer", pointer},
                         {"label", x.label},
                         {"value", x.value},
                         {"unit", x.unit},
                         {"kind", x.kind},
                         {"derivative", x.degenerate ? J(nullptr) : J(x.derivative)},
                         {"per_percent", x.degenerate ? J(nullptr) : J(x.perPercent())},
                         {"degenerate", x.degenerate}});
    }
    return J{{"computed", true},
             {"active_rows", s.activeRows},
             {"active_bounds", s.activeBounds},
             {"dependent_directions", s.dependentDirections},
             {"parameters", items}};
}

ResultReport makeExplanationReport(const Scenario& sc, const IlpResult& r,
                                   const SensitivityReport* sens) {
    ResultReport report;
    report.scene = sc.name;
    report.setup = scenarioSetup(sc);
    ReportSection use{formatted("motor utilization (|tau + K2 qd| / K1 at the nodes; the plan's "
                                "limit %g %%)",
                                100 * (1 - sc.task.torqueReserve)),
                      {}};
    use.list = true, use.help = kHelpUtilization;
    for (const ActuatorUtilization& a : utilization(sc, r.optimal).actuators)
        use.lines.push_back(
            {formatted("%s: peak %.1f %% at t = %.4g s, at the plan's limit %.4g s, at 99 %% or "
                       "more %.4g s: ",
                       a.name.c_str(), 100 * a.peak, a.peakTime, a.secondsAtLimit,
                       a.secondsAbove99) +
                 a.verdict,
             a.beyondMotor() ? Tone::Warning : Tone::Plain});
    ReportSection active{formatted("active constraints (within %g of their bounds; nodes 0..%d)",
                                   kActiveTolerance, r.optimal.points),
                         {}};
    active.list = true;
    for (const ActiveConstraint& c : activeSet(sc, r.optimal, r.clearance, r.initial).constraints)
        active.lines.push_back(
            {c.name + ": nodes " + nodeRuns(c.nodes) + formatted(" (%.4g s)", c.seconds)});
    if (active.lines.empty()) active.lines.push_back({"none: no constraint holds with equality"});
    report.sections = {use, active};
    if (sens) {
        report.sections.insert(report.sections.begin(), sensitivitySection(*sens));
    }
    return report;
}

ReportSection iterationExplanation(const Scenario& sc, const IterationReport& it,
                                   const IterationReport* previous) {
    const bool trapezoidal = sc.solver.transcription == Transcription::Trapezoidal;
    // (after a rejected LP the ILP linearizes again about the trajectory it had accepted)
    const std::string about =
        !previous ? std::string("the initial trajectory")
        : previous->accepted
            ? formatted("the trajectory LP %d found (m_L = %.6g kg)", previous->index,
                        previous->acceptedLoad)
            : formatted("the trajectory accepted before LP %d, which was rejected (m_L = %.6g kg)",
                        previous->index, previous->acceptedLoad);
    const std::string windows =
        sc.task.torqueReserve > 0
            ? formatted("torque windows less the %g %% reserve", 100 * sc.task.torqueReserve)
            : std::string("motors' torque windows");
    ReportSection s{formatted("LP %d (%s)", it.index, ilpPhaseName(it.phase)), {}};
    s.lines.push_back({"linearized the state-space dynamics x' = F(x, tau, m_L) (eqs. 11-12; "
                       "linearized, eqs. 14-19) about " +
                       about + ", each step by " +
                       (trapezoidal ? "the trapezoid rule" : "Euler's rule (eq. 13)")});
    if (it.phase == IlpPhase::Ascent)
        s.lines.push_back(
            {formatted("the LP maximizes m_L less the end error's weight%s (eq. 46) under the "
                       "linearized steps (eq. 14), the %s (eqs. 34-37), the joint limits (eq. "
                       "29), the end state (eqs. 32-33) and a trust region of radius %.3g",
                       sc.solver.torqueRateWeight > 0 ? " and the torque smoothing" : "",
                       windows.c_str(), it.radius)});
    else
        s.lines.push_back(
            {formatted("polish: m_L held at %.6g kg, the LP takes the smallest torque change "
                       "(sum |dtau| / K1: a minimum-norm Newton step) that meets the same rows, "
                       "to drive the transcription's defect below 1e-10",
                       it.loadMass)});
    s.lines.push_back(
        {formatted("%d rows x %d columns, solved by %s in %.3g s (%lld iterations)", it.lpRows,
                   it.lpCols, it.lpMethod.c_str(), it.lpSeconds, it.lpIterations)});
    const bool rejected = !it.accepted;
    s.lines.push_back(
        {formatted("its candidate carries %.6g kg; simulated, its true defect is %.3g: %s",
                   it.loadMass, it.defect,
                   rejected ? "rejected (a linearization too far from the dynamics), the trust "
                              "radius shrinks"
                            : "accepted, the next LP linearizes about it"),
         rejected ? ReportTone::Warning : ReportTone::Plain});
    s.lines.push_back({formatted("the trajectory now carries %.6g kg; |dm_L| = %.3g kg (eq. 49), "
                                 "max |dX| = %.3g (eq. 48), end error %.3g (eq. 47)",
                                 it.acceptedLoad, it.loadChange, it.stateChange, it.endError)});
    if (previous && previous->radius != it.radius)
        s.lines.push_back({formatted("the trust radius went from %.3g to %.3g after LP %d",
                                     previous->radius, it.radius, previous->index)});
    return s;
}

ResultReport makePreviewReport(const Scenario& sc) {
    // a long trajectory is only announced: not built for the preview
    return makePreviewReport(sc, sc.task.points > kPreviewPoints ? InitialOutcome{}
                                                                 : tryInitialTrajectory(sc));
}

ResultReport makePreviewReport(const Scenario& sc, const InitialOutcome& initial) {
    ResultReport report;
    report.scene = sc.name;
    report.setup = scenarioSetup(sc);
    if (sc.task.points > kPreviewPoints) {
        report.sections.push_back(
            {"initial trajectory",
             {{formatted("%d intervals: its capacity is computed when the solve starts",
                         sc.task.points)}},
             true});
        return report;
    }
    if (!initial.trajectory) {
        ReportSection s{"initial trajectory", {}, true};
        for (const auto& issue : initial.issues) s.lines.push_back({issue.text(), Tone::Bad});
        report.sections.push_back(std::move(s));
        return report;
    }
    IlpResult r; // the parts of a result that need no ILP
    r.initial = *initial.trajectory;
    r.initialCapacity = fixedPathCapacity(sc, r.initial);
    r.initialSingularities = singularityReport(sc, r.initial);
    if (!r.initialSingularities.nearNodes.empty())
        report.sections.push_back(initialSingularityWarning(r));
    report.sections.push_back(initialCapacity(r));
    return report;
}

std::string reportText(const ResultReport& report) {
    std::string out;
    for (const ReportSection& s : report.sections) {
        const std::string indent = s.topLevel ? "" : "  ";
        if (s.badges) {
            out += indent + s.title + ":";
            for (size_t k = 0; k < s.lines.size(); ++k)
                out += (k == 0 ? " " : "; ") + s.lines[k].text;
            out += "\n";
            continue;
        }
        if (s.list) {
            out += indent + s.title + ":\n";
            for (const ReportLine& l : s.lines) out += "    - " + l.text + "\n";
            continue;
        }
        for (size_t k = 0; k < s.lines.size(); ++k) {
            if (s.title.empty())
                out += "  ";
            else
                out += k == 0 ? indent + s.title + ": " : std::string(10, ' ');
            out += s.lines[k].text + "\n";
        }
    }
    return out;
}

} // namespace maxload
