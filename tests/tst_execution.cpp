// What makes a plan executable: the closed-loop simulator against cases with a known
// answer, the transcriptions' linearizations against finite differences, torque reversals on
// made-up series, and the bundled scenes' verdicts.

#include "CoreTest.h"
#include "TestSupport.h"

#include "checks/ActiveSet.h"
#include "checks/SolutionChecks.h"
#include "checks/Tracking.h"
#include "checks/Utilization.h"
#include "ilp/IlpSolver.h"
#include "lp/LinearizedProblem.h"
#include "transcription/Transcription.h"

using namespace maxload;
using namespace maxload::test;

namespace {
/// A Cartesian robot (x carries y carries z, all prismatic, no rotation): M is constant and
/// diagonal (9 + m_L, 5 + m_L, 2 + m_L kg) and gravity a constant force on z, so a constant
/// torque gives a constant acceleration and a quadratic motion in closed form.
Json cartesianDocument() {
    return Json::parse(R"({
      "format_version": 1, "name": "Cartesian robot", "gravity": [0, 0, -9.81],
      "joints": [
        { "name": "x", "type": "prismatic", "parent": null, "origin": [0, 0, 0], "axis": [1, 0, 0],
          "motor": { "K1": 100, "K2": 0.5 },
          "body": { "name": "carriage x", "mass": 4.0, "com": [0, 0, 0],
                    "inertia": [[0, 0, 0], [0, 0, 0], [0, 0, 0]] } },
        { "name": "y", "type": "prismatic", "parent": "x", "origin": [0, 0, 0], "axis": [0, 1, 0],
          "motor": { "K1": 100, "K2": 0.5 },
          "body": { "name": "carriage y", "mass": 3.0, "com": [0, 0, 0],
                    "inertia": [[0, 0, 0], [0, 0, 0], [0, 0, 0]] } },
        { "name": "z", "type": "prismatic", "parent": "y", "origin": [0, 0, 0], "axis": [0, 0, 1],
          "motor": { "K1": 100, "K2": 0.5 },
          "body": { "name": "carriage z", "mass": 2.0, "com": [0, 0, 0],
                    "inertia": [[0, 0, 0], [0, 0, 0], [0, 0, 0]] } }
      ],
      "tool": { "joint": "z", "point": [0, 0, 0] },
      "redundancy": [],
      "task": { "start": [0.1, 0.2, 0.3], "goal": [1.3, 0.0, 0.7], "duration": 1.0, "points": 20,
                "branch": { "seed": { "x": 0.1, "y": 0.2, "z": 0.3 } } }
    })");
}

/// The plan q(t) = q0 + v0 t + a t^2 / 2 at the nodes of `sc`, its torques by inverse dynamics
/// (constant in time), at load 1 kg.
Trajectory quadraticPlan(const Scenario& sc, const Vec3& v0, const Vec3& a) {
    Trajectory t;
    t.duration = sc.task.duration;
    t.points = sc.task.points;
    t.loadMass = 1.0;
    t.transcription = sc.solver.transcription;
    const int m = t.points;
    t.q.resize(3, m + 1), t.qd.resize(3, m + 1), t.qdd.resize(3, m + 1);
    t.tau.resize(3, controlCount(t.transcription, m));
    for (int j = 0; j <= m; ++j) {
        const double time = t.time(j);
        t.q.col(j) = sc.task.start + v0 * time + 0.5 * a * time * time;
        t.qd.col(j) = v0 + a * time;
        t.qdd.col(j) = a;
        if (j < t.tau.cols())
            t.tau.col(j) = inverseDynamics(sc.model, t.q.col(j), t.qd.col(j), a, t.loadMass);
    }
    return t;
}
} // namespace

// A plan that the transcription represents exactly (trapezoidal: constant acceleration, whose
// velocity is linear and position quadratic; euler: constant velocity) with torques well inside
// the windows tracks to the integrator's accuracy: the feedback has nothing to correct, and
// open loop RK4 would even be exact; closed, its stages off the solution leave O((H w)^4).
namespace {
struct RealizablePlanTracksExactlyRow {
    std::string transcription;
    Vec3 v0;
    Vec3 a;
};
} // namespace

MAXLOAD_DATA_TEST(realizablePlanTracksExactly, RealizablePlanTracksExactlyRow,
                  {{"trapezoidal, constant acceleration",
                    {"trapezoidal", Vec3(0.2, 0.3, -0.1), Vec3(2.0, -1.0, 1.0)}},
                   {"euler, constant velocity", {"euler", Vec3(1.2, -0.2, 0.4), Vec3(0, 0, 0)}}}) {
    Json doc = cartesianDocument();
    doc["solver"]["transcription"] = row.transcription;
    const Scenario sc = scenarioFromJson(doc).scenario;
    const Trajectory plan = quadraticPlan(sc, row.v0, row.a);
    const Vec3 end = plan.q.col(plan.points);
    Scenario task = sc;
    task.task.goal = end;
    const TrackingReport r = checkTracking(task, plan);
    VERIFY(r.ran);
    // RK4's own error on the closed loop, O((H omega_n)^4): below row.a nanometre at h/20, and 16
    // times smaller at h/40 (fourth order)
    VERIFY2(r.maxDeviation < 1e-9, argf("deviation %1 m", r.maxDeviation));
    VERIFY2(r.finalError < 1e-9, argf("final error %1 m", r.finalError));
    TrackingSettings finer = task.tracking;
    finer.substeps = 40;
    const TrackingReport r2 = checkTracking(task, plan, finer);
    INFOF("deviation %.3g m at h/20, %.3g m at h/40", r.maxDeviation, r2.maxDeviation);
    VERIFY2(r2.maxDeviation <= r.maxDeviation / 10 + 1e-13, // (or rounding: row.a = 0)
            argf("h/20: %1 m, h/40: %2 m", r.maxDeviation, r2.maxDeviation));
    COMPARE(r.saturatedFraction, 0.0);
    VERIFY(r.executable);
    COMPARE(static_cast<int>(r.time.size()), plan.points * r.substeps + 1);
    COMPARE(r.time.back(), plan.duration);
}

// The same plan with the x motor too weak for it (K1 = 10 N where 20 N are needed): the check
// says clipped nearly all the time on x alone, and not executable.
MAXLOAD_TEST(tooLittleTorqueIsClipped) {
    Json doc = cartesianDocument();
    doc["joints"][0]["motor"]["K1"] = 10.0;
    Scenario sc = scenarioFromJson(doc).scenario;
    const Trajectory plan = quadraticPlan(sc, Vec3(0.2, 0.3, -0.1), Vec3(2.0, -1.0, 1.0));
    COMPARE(plan.tau(0, 0), 20.0); // (9 + 1) kg x 2 m/s^2
    sc.task.goal = plan.q.col(plan.points);
    const TrackingReport r = checkTracking(sc, plan);
    COMPARE(r.saturatedActuator, 0);
    VERIFY2(r.saturatedFraction > 0.95, str(r.saturatedFraction));
    COMPARE(r.saturatedFractionPerActuator[1], 0.0);
    COMPARE(r.saturatedFractionPerActuator[2], 0.0);
    // at most 10 N - K2 qd against 20 N: about half the acceleration, so about a quarter of the
    // 2 m/s^2 t^2/2 travel (1 m at T = 1 s) is missing at the end
    VERIFY2(r.finalError > 0.4, str(r.finalError));
    VERIFY(!r.executable);
    INFOF("x clipped %.1f %% of the time; the tool %.3f m from the goal", 100 * r.saturatedFraction,
          r.finalError);
    const auto& clippedX = r.clipped[0];
    VERIFY(std::count(clippedX.begin(), clippedX.end(), true) > 0.95 * clippedX.size());
}

// The transcription's linearized rule E X(j+1) - G X(j) - H tau(j) - Hn tau(j+1) - B m_L - D
// equals the true residual at the linearization point, and its change along a random direction
// is the central finite difference of the true residual (the paper scene, about its initial
// trajectory at half its capacity).
namespace {
struct LinearizationMatchesFiniteDifferencesRow {
    std::string transcription;
};
std::vector<Named<LinearizationMatchesFiniteDifferencesRow>>
linearizationMatchesFiniteDifferencesRows() {
    std::vector<Named<LinearizationMatchesFiniteDifferencesRow>> rows;
    rows.push_back({"euler", {"euler"}});
    rows.push_back({"trapezoidal", {"trapezoidal"}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(linearizationMatchesFiniteDifferences, LinearizationMatchesFiniteDifferencesRow,
                  (linearizationMatchesFiniteDifferencesRows())) {
    Json doc = defaultDocument();
    doc["solver"]["transcription"] = row.transcription;
    doc["task"]["points"] = 12;
    const Scenario sc = scenarioFromJson(doc).scenario;
    const StateSpaceDynamics dyn(sc.model);
    const TranscribedDynamics tr(sc, dyn);
    const int nf = dyn.freeCount(), nx = 2 * nf, m = tr.intervals(), nc = tr.controls();
    COMPARE(nc, row.transcription == "euler" ? m : m + 1);
    const Trajectory t0 = initialTrajectory(sc, 1.0);
    MatX X(nx, m + 1), u(nf, nc);
    for (int j = 0; j <= m; ++j) {
        X.col(j) << dyn.freePart(t0.q.col(j)), dyn.freePart(t0.qd.col(j));
        if (j < nc) u.col(j) = dyn.freePart(t0.tau.col(j));
    }
    const double mL = 1.0;
    LinearizedProblem p;
    p.m = m, p.nx = nx, p.nu = nf, p.controlNodes = nc;
    tr.linearize(X, u, mL, p);
    COMPARE(p.E.empty(), row.transcription == "euler");
    // the true residual of interval j
    auto residual = [&](const MatX& Xs, const MatX& us, double ms, int j) -> VecX {
        const VecX F0 = tr.derivative(j, Xs.col(j),
                                      us.col(TranscribedDynamics::controlAt(tr.kind(), j, m)), ms);
        if (tr.kind() == Transcription::Euler) return Xs.col(j + 1) - Xs.col(j) - tr.h() * F0;
        const VecX F1 = tr.derivative(j + 1, Xs.col(j + 1), us.col(j + 1), ms);
        return Xs.col(j + 1) - Xs.col(j) - 0.5 * tr.h() * (F0 + F1);
    };
    auto linear = [&](const MatX& Xs, const MatX& us, double ms, int j) -> VecX {
        const auto js = static_cast<size_t>(j);
        VecX r = (p.E.empty() ? MatX::Identity(nx, nx) : p.E[js]) * Xs.col(j + 1) -
                 p.G[js] * Xs.col(j) - p.H[js] * us.col(j) - p.B[js] * ms - p.D[js];
        if (!p.Hn.empty()) r -= p.Hn[js] * us.col(j + 1);
        return r;
    };
    RandomStates rnd(7);
    MatX dX(nx, m + 1), du(nf, nc);
    for (int j = 0; j <= m; ++j) dX.col(j) = 0.1 * rnd.q(nx);
    for (int j = 0; j < nc; ++j) du.col(j) = rnd.q(nf);
    const double dm = 0.7, eps = 1e-6;
    double atPoint = 0.0, slope = 0.0, scale = 0.0;
    for (int j = 0; j < m; ++j) {
        atPoint = std::max(atPoint, (linear(X, u, mL, j) - residual(X, u, mL, j)).norm());
        const VecX fd = (residual(X + eps * dX, u + eps * du, mL + eps * dm, j) -
                         residual(X - eps * dX, u - eps * du, mL - eps * dm, j)) /
                        (2 * eps);
        const VecX lin = linear(X + dX, u + du, mL + dm, j) - linear(X, u, mL, j);
        slope = std::max(slope, (fd - lin).cwiseAbs().maxCoeff());
        scale = std::max(scale, lin.cwiseAbs().maxCoeff());
    }
    VERIFY2(atPoint < 1e-12, argf("at the point: %1", atPoint));
    VERIFY2(slope < 1e-7 * std::max(1.0, scale),
            argf("directional derivative off by %1 (scale %2)", slope, scale));
    // and the row.transcription's own defect is the largest of those residuals
    double largest = 0.0;
    for (int j = 0; j < m; ++j)
        largest = std::max(largest, residual(X, u, mL, j).cwiseAbs().maxCoeff());
    COMPARE(tr.defect(X, u, mL), largest);
}

// A reversal: the change tau(k+1) - tau(k) has the other sign than tau(k) - tau(k-1), and both
// exceed the threshold.
namespace {
struct ReversalsCountedRow {
    std::vector<double> series;
    int expected;
};
} // namespace

MAXLOAD_DATA_TEST(
    reversalsCounted, ReversalsCountedRow,
    {{"monotone", {std::vector<double>{0, 1, 2, 3, 5, 8}, 0}},
     {"one peak", {std::vector<double>{0, 2, 4, 2, 0}, 1}},
     {"a rounded peak: changes of 1 at the top", {std::vector<double>{0, 2, 3, 2, 0}, 0}},
     {"bang-bang chatter", {std::vector<double>{10, -10, 10, -10, 10, -10}, 4}},
     {"small wiggle below the threshold", {std::vector<double>{0, 0.5, 0, 0.5, 0, 0.5}, 0}},
     {"one change too small", {std::vector<double>{0, 5, 4.5, 9}, 0}},
     {"flat stretch between", {std::vector<double>{0, 5, 5, 0}, 0}},
     {"short", {std::vector<double>{1, -1}, 0}}}) {
    const VecX v =
        Eigen::Map<const VecX>(row.series.data(), static_cast<Eigen::Index>(row.series.size()));
    COMPARE(torqueReversals(v, 1.0), row.expected);
}

// The two bundled scenes of the paper's task: the defaults give an executable, smooth plan;
// the paper's method gives today's 3.4651 kg, which chatters and cannot be executed.
MAXLOAD_TEST(bundledScenesVerdicts) {
    const Scenario def = defaultScenario();
    COMPARE(def.solver.transcription, Transcription::Trapezoidal);
    COMPARE(def.task.torqueReserve, 0.05);
    const IlpResult a = IlpSolver(def).solve();
    COMPARE(a.status, IlpStatus::Converged);
    VERIFY(a.checks.defect <= 1e-9);
    VERIFY(a.checks.maxTorqueViolationNodes <= 1e-9);
    VERIFY2(a.checks.torqueReversals <= 4, str(a.checks.torqueReversals));
    VERIFY(a.tracking.executable);
    VERIFY(a.tracking.maxDeviation <= 5e-3);
    VERIFY(a.tracking.finalError <= 2e-3);
    COMPARE(a.optimal.tau.cols(), a.optimal.points + 1);

    const Scenario paper = paperScenario();
    COMPARE(paper.solver.transcription, Transcription::Euler);
    const IlpResult b = IlpSolver(paper).solve();
    COMPARE(b.status, IlpStatus::Converged);
    VERIFY2(std::fabs(b.loadMass / 3.4651 - 1) < 1e-3, str(b.loadMass));
    VERIFY(!b.tracking.executable);
    VERIFY(b.tracking.maxDeviation > 5e-2);
    VERIFY(b.checks.torqueReversals > 10); // the chatter the defaults remove
    VERIFY(a.loadMass < b.loadMass);       // headroom costs load
    INFOF("defaults: %.6f kg, deviation %.3g mm, %d reversals; paper's method: %.6f kg, "
          "deviation %.3g mm, %d reversals",
          a.loadMass, 1e3 * a.tracking.maxDeviation, a.checks.torqueReversals, b.loadMass,
          1e3 * b.tracking.maxDeviation, b.checks.torqueReversals);
}

// The reserve enters every torque window of the LP: at every node of the result each actuated
// torque keeps r K1 from both motor lines (up to the LP's tolerance), and the initial
// trajectory's capacity uses the same windows.
MAXLOAD_TEST(reserveKeepsHeadroomAtEveryNode) {
    Json doc = defaultDocument();
    doc["task"]["torque_reserve"] = 0.2;
    const Scenario sc = scenarioFromJson(doc).scenario;
    const IlpResult r = IlpSolver(sc).solve();
    COMPARE(r.status, IlpStatus::Converged);
    double closest = kInf;
    for (int i : limitedActuators(sc)) {
        const auto& mo = sc.model.joint(i).motor;
        for (int j = 0; j < r.optimal.tau.cols(); ++j) {
            const double qd = r.optimal.qd(i, j), tau = r.optimal.tau(i, j);
            closest = std::min(closest, std::min(mo.upper(qd) - tau, tau - mo.lower(qd)) / mo.K1);
        }
    }
    VERIFY2(closest >= 0.2 - 1e-9, str(closest));
    VERIFY2(closest <= 0.2 + 1e-6, str(closest)); // and it binds
    // the initial capacity at r = 0.2 is below the one at r = 0.05
    const Scenario defaults = defaultScenario();
    const IlpResult d = IlpSolver(defaults).solve();
    VERIFY(r.initialCapacity.capacity < d.initialCapacity.capacity);
    VERIFY(r.loadMass < d.loadMass);
}

// Utilization by hand on a built trajectory (checks/Utilization.h): the default scene's robot at
// rest (qd = 0, so the share is |tau| / K1), x_b's force at the plan's limit on nodes 0..9 and
// at 99.5 % of its motor on node 10: the seconds are the nodes' trapezoidal weights (h/2 at the
// first), its verdict says so; theta1 at 40 %: headroom 60 %; theta2, prescribed, at twice its
// motor: said to be beyond it. Euler's control nodes each stand for h.
MAXLOAD_TEST(utilizationByHand) {
    const Scenario sc = defaultScenario();
    Trajectory t;
    t.duration = 2.0, t.points = 20, t.transcription = Transcription::Trapezoidal;
    const int n = sc.model.dof();
    t.q = MatX::Zero(n, 21), t.qd = MatX::Zero(n, 21), t.qdd = MatX::Zero(n, 21);
    t.tau = MatX::Zero(sc.model.actuators().count(), 21);
    const int xb = sc.model.actuatorOfJoint(sc.model.jointIndex("x_b"));
    const int th1 = sc.model.actuatorOfJoint(sc.model.jointIndex("theta1"));
    const int th2 = sc.model.actuatorOfJoint(sc.model.jointIndex("theta2"));
    const double r = sc.task.torqueReserve;
    for (int j = 0; j < 10; ++j) t.tau(xb, j) = -(1 - r) * sc.model.actuatorMotor(xb).K1;
    t.tau(xb, 10) = 0.995 * sc.model.actuatorMotor(xb).K1;
    t.tau.row(th1).setConstant(0.4 * sc.model.actuatorMotor(th1).K1);
    t.tau(th2, 5) = 2 * sc.model.actuatorMotor(th2).K1;
    const UtilizationReport u = utilization(sc, t);
    const ActuatorUtilization &a = u.actuators[size_t(xb)], &b = u.actuators[size_t(th1)],
                              &c = u.actuators[size_t(th2)];
    const double h = 0.1;
    // nodes 0..10 at the limit or past it: h/2 for the first, h for each of the ten after it
    VERIFY2(std::fabs(a.secondsAtLimit - (0.5 * h + 10 * h)) < 1e-12,
            argf("%1 s", a.secondsAtLimit));
    VERIFY2(std::fabs(a.secondsAbove99 - h) < 1e-12, argf("%1 s", a.secondsAbove99));
    VERIFY(std::fabs(a.peak - 0.995) < 1e-12 && std::fabs(a.peakTime - 1.0) < 1e-12);
    COMPARE(a.verdict, std::string("at its limit 1.05 s"));
    COMPARE(b.verdict, std::string("headroom 60.0 %"));
    VERIFY(!c.limited && c.beyondMotor());
    VERIFY2(contains(c.verdict, "prescribed: needs 200.0 % of its motor"), c.verdict);
    // euler: m control nodes, each h: the same eleven nodes
    t.transcription = Transcription::Euler;
    t.tau = t.tau.leftCols(20).eval();
    VERIFY(std::fabs(utilization(sc, t).actuators[size_t(xb)].secondsAtLimit - 11 * h) < 1e-12);
}

// The end state in the active set (checks/ActiveSet.h, eqs. 32-33) on built trajectories of the
// default scene's robot: with e = 0 the end positions and velocities are pinned, one
// constraint each at the last node; with e = 0.01 rad (m) and 0.02 /s, theta1's end position
// at X_f + e and x_b's end speed at -e are active on their side, theta2's (prescribed: not a
// state) and a position at X_f + e/2 are not.
MAXLOAD_TEST(activeEndStateByHand) {
    Scenario sc = defaultScenario();
    const int n = sc.model.dof(), m = 20;
    Trajectory initial;
    initial.duration = 2.0, initial.points = m, initial.transcription = Transcription::Trapezoidal;
    initial.q = MatX::Constant(n, m + 1, 0.3), initial.qd = MatX::Zero(n, m + 1);
    initial.qdd = MatX::Zero(n, m + 1);
    initial.tau = MatX::Zero(sc.model.actuators().count(), m + 1);
    Trajectory t = initial;
    auto endOnly = [](const ActiveSet& a) {
        std::vector<ActiveConstraint> out;
        for (const ActiveConstraint& c : a.constraints)
            if (c.kind == ActiveConstraint::Kind::EndState) out.push_back(c);
        return out;
    };
    std::vector<ActiveConstraint> end = endOnly(activeSet(sc, t, ClearanceReport{}, initial));
    COMPARE(end.size(), size_t(2));
    COMPARE(end[0].name, std::string("end positions (e = 0)"));
    COMPARE(end[1].name, std::string("end velocities (e = 0)"));
    COMPARE(end[0].nodes, std::vector<int>{m});
    VERIFY(std::fabs(end[0].seconds - 0.5 * t.h()) < 1e-12); // the last node's trapezoid weight
    sc.task.endTolerancePosition = 0.01, sc.task.endToleranceVelocity = 0.02;
    const int th1 = sc.model.jointIndex("theta1"), xb = sc.model.jointIndex("x_b"),
              th0 = sc.model.jointIndex("theta0"), th2 = sc.model.jointIndex("theta2");
    VERIFY(sc.model.isPrescribed(th2));
    t.q(th1, m) += 0.01;
    t.q(th2, m) += 0.05;
    t.q(th0, m) += 0.005;
    t.qd(xb, m) = -0.02 + 1e-7;
    end = endOnly(activeSet(sc, t, ClearanceReport{}, initial));
    COMPARE(end.size(), size_t(2));
    COMPARE(end[0].name, std::string("theta1 end position (upper)"));
    VERIFY(end[0].upper && end[0].subject == "theta1" && end[0].nodes == std::vector<int>{m});
    COMPARE(end[1].name, std::string("x_b end velocity (lower)"));
    VERIFY(!end[1].upper);
    // off its bound by more than the tolerance: not active
    t.qd(xb, m) = -0.02 + 1e-5;
    COMPARE(endOnly(activeSet(sc, t, ClearanceReport{}, initial)).size(), size_t(1));
}

MAXLOAD_TEST_MAIN("TstExecution")
