// The ILP on the paper scene: convergence, the checks of a solution (docs/model.md) on the
// result, the fixed-path capacity, infeasibility named clearly, the iteration cap, and
// cancellation within one LP.

#include "CoreTest.h"
#include "TestSupport.h"

#include "dynamics/Dynamics.h"
#include "ilp/IlpSolver.h"
#include "transcription/Transcription.h"

#include <thread>

using namespace maxload;
using namespace maxload::test;

namespace {
Scenario sc = paperScenario();
/// The paper scene solved once, by the first test that asks.
const IlpResult& paper() {
    static const IlpResult r = IlpSolver(sc).solve();
    return r;
}
} // namespace

MAXLOAD_TEST(paperSceneConverges) {
    COMPARE(paper().status, IlpStatus::Converged);
    COMPARE(paper().optimalSource, ResultSource::Ilp);
    // docs/model.md: a capacity of a few kg on the initial trajectory, raised by roughly half
    // again.
    VERIFY2(paper().initialCapacity.capacity > 2.0 && paper().initialCapacity.capacity < 2.5,
            str(paper().initialCapacity.capacity));
    VERIFY2(paper().loadMass > 1.4 * paper().initialCapacity.capacity, str(paper().loadMass));
    VERIFY(paper().loadMass > 3.40 && paper().loadMass < 3.55);
    VERIFY(paper().lpSolves <= 40);
    VERIFY(!paper().history.empty());
    VERIFY(std::fabs(paper().history.back() - paper().loadMass) < 1e-12);
    COMPARE(static_cast<int>(paper().iterations.size()), paper().lpSolves);
    for (const auto& it : paper().iterations) {
        VERIFY(it.lpRows > 0 && it.lpCols > 0);
        VERIFY(it.phase == IlpPhase::Ascent || it.phase == IlpPhase::Polish);
    }
    INFOF("capacity %.6f kg (%s) -> m_L %.6f kg in %d LP solves, %.2f s",
          paper().initialCapacity.capacity, paper().initialCapacity.message.c_str(),
          paper().loadMass, paper().lpSolves, paper().solveSeconds);
}

MAXLOAD_TEST(resultSatisfiesTheDiscreteProblem) {
    const auto& c = paper().checks;
    VERIFY2(c.defect <= 1e-10, argf("Euler defect %1", c.defect));
    VERIFY2(c.maxTorqueViolationNodes <= 1e-9, argf("window %1", c.maxTorqueViolationNodes));
    VERIFY(paper().endError <= 1e-9);
    VERIFY(c.endToolError <= 1e-9);
    const Trajectory& t = paper().optimal;
    // joint limits at every node
    for (int j = 0; j <= t.points; ++j)
        for (int i = 0; i < sc.model.dof(); ++i) {
            VERIFY(t.q(i, j) >= sc.model.joint(i).lower - 1e-9);
            VERIFY(t.q(i, j) <= sc.model.joint(i).upper + 1e-9);
        }
    // the controls are the torques the motion needs (inverse dynamics, eq. 10)
    for (int j = 0; j < t.points; ++j) {
        const VecX tau =
            inverseDynamics(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), t.loadMass);
        VERIFY(relErr(tau, t.tau.col(j), 1.0) < 1e-9);
    }
    // the optimum uses the motors to their limits somewhere (the paper's observation)
    VERIFY(c.maxTorqueViolationFine >= 0.0);
    VERIFY(std::isfinite(c.rk4TipError));
}

MAXLOAD_TEST(fixedPathCapacity) {
    const Trajectory t = initialTrajectory(sc);
    const FixedPathCapacity cap = maxload::fixedPathCapacity(sc, t);
    VERIFY(cap.feasible);
    COMPARE(sc.model.joint(cap.actuator).name, std::string("theta1"));
    // every node, j = 0..m: tau is affine in m_L, so the capacity sits exactly on a bound
    auto torquesAt = [&](int j, double m) {
        return inverseDynamics(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), m);
    };
    auto worst = [&](double m) {
        double w = -kInf;
        for (int j = 0; j <= t.points; ++j) {
            const VecX tau = torquesAt(j, m);
            for (int i : limitedActuators(sc)) {
                const auto& mo = sc.model.joint(i).motor;
                w = std::max(
                    w, std::max(tau(i) - mo.upper(t.qd(i, j)), mo.lower(t.qd(i, j)) - tau(i)));
            }
        }
        return w;
    };
    VERIFY(std::fabs(worst(cap.capacity)) < 1e-9); // exactly at a bound
    VERIFY(worst(cap.capacity * 0.999) < 0);
    VERIFY(worst(cap.capacity * 1.001) > 0);
    const VecX tau = torquesAt(cap.node, cap.capacity);
    VERIFY(std::fabs(tau(cap.actuator) -
                     sc.model.joint(cap.actuator).motor.upper(t.qd(cap.actuator, cap.node))) <
           1e-9);
}

MAXLOAD_TEST(eulerResimulationReproducesStates) {
    // Re-simulate the optimal torques through the discrete dynamics (eq. 13) from X(0): the
    // states must come back (the result is dynamically consistent, not just LP-feasible).
    const Trajectory& t = paper().optimal;
    const StateSpaceDynamics dyn(sc.model);
    const PrescribedMotion pm = prescribedMotion(sc);
    const int nf = dyn.freeCount();
    VecX x(2 * nf);
    x << dyn.freePart(t.q.col(0)), dyn.freePart(t.qd.col(0));
    double worst = 0.0;
    for (int j = 0; j < t.points; ++j) {
        const PrescribedSample p{pm.q.col(j), pm.qd.col(j), pm.qdd.col(j)};
        VecX F(2 * nf);
        F << x.tail(nf), dyn.acceleration(x, dyn.freePart(t.tau.col(j)), t.loadMass, p);
        x += t.h() * F;
        VecX ref(2 * nf);
        ref << dyn.freePart(t.q.col(j + 1)), dyn.freePart(t.qd.col(j + 1));
        worst = std::max(worst, (x - ref).cwiseAbs().maxCoeff());
    }
    // explicit Euler amplifies the 1e-12 node defects along the way, but stays tiny
    VERIFY2(worst < 1e-8, argf("re-simulated state error %1", worst));
}

// The prescribed joints in the transcription's own discrete form of their time law: under
// every law and transcription they satisfy the same rule as the free joints, to rounding
// (the quintic law's velocities once missed the trapezoidal rule by 4.6e-5 rad/s), start and
// end at rest at their end values, and stay within O(h^2) of the continuous law.
namespace {
struct PrescribedRuleRow {
    Transcription transcription;
    TimeLaw law;
};
} // namespace

MAXLOAD_DATA_TEST(prescribedJointsSatisfyTheRule, PrescribedRuleRow,
                  {{"euler, cubic", {Transcription::Euler, TimeLaw::Cubic}},
                   {"euler, quintic", {Transcription::Euler, TimeLaw::Quintic}},
                   {"trapezoidal, cubic", {Transcription::Trapezoidal, TimeLaw::Cubic}},
                   {"trapezoidal, quintic", {Transcription::Trapezoidal, TimeLaw::Quintic}}}) {
    Scenario s = paperScenario();
    s.solver.transcription = row.transcription;
    s.task.timeLaw = row.law;
    const PrescribedMotion pm = prescribedMotion(s);
    const int m = s.task.points;
    const double h = s.task.duration / m;
    const bool euler = row.transcription == Transcription::Euler;
    double rule = 0.0, fromLaw = 0.0;
    for (int j = 0; j < m; ++j) {
        const VecX dq = pm.q.col(j + 1) - pm.q.col(j), dqd = pm.qd.col(j + 1) - pm.qd.col(j);
        const VecX slopeQ =
            euler ? VecX(pm.qd.col(j)) : VecX(0.5 * (pm.qd.col(j) + pm.qd.col(j + 1)));
        const VecX slopeQd =
            euler ? VecX(pm.qdd.col(j)) : VecX(0.5 * (pm.qdd.col(j) + pm.qdd.col(j + 1)));
        rule = std::max({rule, (dq - h * slopeQ).cwiseAbs().maxCoeff(),
                         (dqd - h * slopeQd).cwiseAbs().maxCoeff()});
        const PrescribedSample law = prescribedLaw(s, j * h);
        fromLaw = std::max(fromLaw, (pm.q.col(j) - law.q).cwiseAbs().maxCoeff());
    }
    VERIFY2(rule < 1e-14, argf("the rule missed by %1", rule));
    const PrescribedSample goal = prescribedLaw(s, s.task.duration);
    COMPARE(pm.q(0, m), goal.q(0));
    VERIFY(std::fabs(pm.qd(0, 0)) < 1e-15 && std::fabs(pm.qd(0, m)) < 1e-14);
    // euler is first order in h, the trapezoidal rule second: h = 0.048 s here
    VERIFY2(fromLaw < (euler ? 0.02 : 1e-4), argf("%1 rad from the law", fromLaw));
}

MAXLOAD_TEST(elbowSwitchIsInfeasible) {
    // docs/model.md: with the prescribed joint's torque limited too, gravity alone needs about
    // 11.8 N·m at the elbow against 6.67: infeasible even at zero load, said clearly.
    Scenario c = sc;
    c.task.limitPrescribedTorque = true;
    IlpSolver solver(c);
    const IlpResult r = solver.solve();
    COMPARE(r.status, IlpStatus::Infeasible);
    VERIFY2(r.message.find("theta2") != std::string::npos, r.message.c_str());
    VERIFY2(r.message.find("m_L = 0") != std::string::npos, r.message.c_str());
    // the ILP still tries from m_L = 0; its LP is infeasible and names the elbow's window
    COMPARE(r.infeasibleGroups.size(), size_t(1));
    VERIFY2(r.infeasibleGroups[0].find("prescribed joint theta2") != std::string::npos,
            r.infeasibleGroups[0].c_str());
    VERIFY(r.lpSolves <= 2);
}

MAXLOAD_TEST(strongerElbowMotorIsFeasible) {
    // With the switch on and an elbow motor that can hold the arm, the ILP carries a load and
    // the elbow's needed torque stays within its window at every node.
    Scenario c = sc;
    c.task.limitPrescribedTorque = true;
    c.model = RobotModel(
        [&] {
            auto js = sc.model.joints();
            js[2].motor.K1 = 12.5;
            return js;
        }(),
        sc.model.toolParent(), sc.model.toolPoint(), sc.model.gravity(), sc.model.redundancy());
    IlpSolver solver(c);
    const IlpResult r = solver.solve();
    COMPARE(r.status, IlpStatus::Converged);
    VERIFY(r.loadMass > r.initialCapacity.capacity);
    VERIFY2(r.checks.maxTorqueViolationNodes <= 1e-9, str(r.checks.maxTorqueViolationNodes));
}

MAXLOAD_TEST(iterationCapReturnsBestConsistent) {
    Scenario c = sc;
    c.solver.maxIterations = 3;
    IlpSolver solver(c);
    const IlpResult r = solver.solve();
    COMPARE(r.status, IlpStatus::NotConverged);
    VERIFY(r.message.find("no convergence within 3 LP solves") != std::string::npos);
    // whatever it returns is dynamically consistent or the initial trajectory itself
    if (r.optimalSource == ResultSource::Ilp)
        VERIFY(r.checks.defect <= 1e-6);
    else
        COMPARE(r.loadMass, r.initialCapacity.capacity);
}

MAXLOAD_TEST(loadCapStops) {
    // m_L held at max_load never falls: the run must still stop and polish (found in review)
    Scenario c = sc;
    c.task.maxLoad = 1.0;
    IlpSolver solver(c);
    const IlpResult r = solver.solve();
    COMPARE(r.status, IlpStatus::Converged);
    VERIFY(std::fabs(r.loadMass - 1.0) < 1e-3);
    VERIFY(r.checks.defect <= 1e-10);
    VERIFY(r.lpSolves < 20);
}

MAXLOAD_TEST(cancelDuringPolish) {
    std::atomic<bool> cancel{false};
    IlpSolver solver(sc);
    const IlpResult r = solver.solve(
        [&](const IterationReport& it) {
            if (it.phase == IlpPhase::Polish) cancel = true;
        },
        &cancel);
    COMPARE(r.status, IlpStatus::Cancelled);
}

MAXLOAD_TEST(cancelFromProgress) {
    std::atomic<bool> cancel{false};
    IlpSolver solver(sc);
    const IlpResult r = solver.solve(
        [&](const IterationReport& it) {
            if (it.index == 2) cancel = true;
        },
        &cancel);
    COMPARE(r.status, IlpStatus::Cancelled);
    COMPARE(r.lpSolves, 2); // no LP started after the flag was set
    VERIFY(r.optimalSource == ResultSource::Ilp || r.loadMass == r.initialCapacity.capacity);
}

MAXLOAD_TEST(cancelWithinOneLpSolve) {
    // Cancel from another thread at an arbitrary moment: the run must return within one LP
    // solve (the flag is polled before each LP and by lp_solve's abort callback inside it).
    std::atomic<bool> cancel{false};
    std::atomic<int> done{0};
    std::atomic<double> longestLp{0.0};
    IlpResult r;
    Stopwatch sinceCancel;
    std::thread worker([&] {
        IlpSolver solver(sc);
        r = solver.solve(
            [&](const IterationReport& it) {
                longestLp = std::max(longestLp.load(), it.lpSeconds + it.buildSeconds);
                ++done;
            },
            &cancel);
    });
    while (done.load() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(7)); // land somewhere inside the next LP
    cancel = true;
    sinceCancel.start();
    worker.join();
    const double latency = sinceCancel.seconds();
    INFOF("returned %.3f s after cancel; longest LP so far %.3f s", latency, longestLp.load());
    COMPARE(r.status, IlpStatus::Cancelled);
    VERIFY(latency <= longestLp.load() + 0.5); // one LP, plus the checks of the returned result
}

namespace {
struct SimplexAndInteriorPointAgreeRow {
    int points;
};
} // namespace

// (At m = 20 the two reach different local optima, 3.5404 and 3.5552 kg: the coarse grid
// has several, and which one the ascent ends in depends on the LP's choice of vertex.)
MAXLOAD_DATA_TEST(simplexAndInteriorPointAgree, SimplexAndInteriorPointAgreeRow,
                  {{"m = 50", {50}}, {"m = 100", {100}}}) {
    // The whole ILP with the simplex alone and with the interior point (the default): both
    // converge to a consistent trajectory and the same load. Their LP solutions differ where the
    // LP optimum is not unique (the simplex returns a vertex, the interior point the middle of
    // the optimal face), so the iterates take different paths to the same local optimum.
    Scenario a = sc, b = sc;
    a.task.points = b.task.points = row.points;
    a.solver.lpMethod = LpAlgorithm::Simplex;
    b.solver.lpMethod = LpAlgorithm::InteriorPoint;
    IlpSolver sa(a), sb(b);
    const IlpResult ra = sa.solve(), rb = sb.solve();
    COMPARE(ra.status, IlpStatus::Converged);
    COMPARE(rb.status, IlpStatus::Converged);
    VERIFY(rb.checks.defect <= 1e-10);
    VERIFY(rb.checks.maxTorqueViolationNodes <= 1e-9);
    const double rel = std::fabs(ra.loadMass - rb.loadMass) / ra.loadMass;
    VERIFY2(rel < 1e-3, str("simplex ", ra.loadMass, " kg, interior point ", rb.loadMass, " kg"));
    int fallbacks = 0;
    for (const auto& it : rb.iterations) fallbacks += it.lpAttempts.size() > 1;
    INFOF("m_L simplex %.6f kg (%d LPs, %.3f s), interior point %.6f kg (%d LPs, %d fallbacks, "
          "%.3f s)",
          ra.loadMass, ra.lpSolves, ra.solveSeconds, rb.loadMass, rb.lpSolves, fallbacks,
          rb.solveSeconds);
}

// The inner threads (the per-node linearization, the result's simulations) change nothing: the
// default scene and the wheeled one on 1 and 3 threads give bit-identical results.
MAXLOAD_TEST(resultsIndependentOfThreads) {
    for (const char* scene : {"puma_tracked.json", "puma_diffdrive.json"}) {
        Scenario one = loadScenarioFile(scenePath(scene)).scenario, three = one;
        one.solver.threads = 1, three.solver.threads = 3;
        const IlpResult a = IlpSolver(one).solve(), b = IlpSolver(three).solve();
        COMPARE(a.lpSolves, b.lpSolves);
        VERIFY2(a.loadMass == b.loadMass, str(scene, ": ", a.loadMass, " vs ", b.loadMass));
        VERIFY(a.optimal.q == b.optimal.q && a.optimal.tau == b.optimal.tau);
        VERIFY(a.tracking.maxDeviation == b.tracking.maxDeviation);
        VERIFY(a.checks.defect == b.checks.defect &&
               a.checks.maxTorqueViolationFine == b.checks.maxTorqueViolationFine);
    }
}

// Every bundled scene but the tip-over one at its own m: each LP answered by its first backend
// (no fallback to Clp or lp_solve) and certified. The tip-over scene's stability rows still send
// 41 of its 93 LPs to Clp (37 certificates fail; docs/benchmarks.md): open work, not excused
// here by a looser figure.
namespace {
struct NoFallbackRow {
    std::string scene;
};
} // namespace
MAXLOAD_DATA_TEST(bundledScenesNeedNoFallback, NoFallbackRow,
                  {{"puma_tracked", {"puma_tracked.json"}},
                   {"puma_tracked_paper", {"puma_tracked_paper.json"}},
                   {"puma_wrist_planar_base", {"puma_wrist_planar_base.json"}},
                   {"puma_tracked_obstacle", {"puma_tracked_obstacle.json"}},
                   {"puma_diffdrive", {"puma_diffdrive.json"}}}) {
    const Scenario s = loadScenarioFile(scenePath(row.scene)).scenario;
    const IlpResult r = IlpSolver(s).solve();
    COMPARE(r.status, IlpStatus::Converged);
    VERIFY2(r.lpFallbacks == 0, str(row.scene, ": ", r.lpFallbacks, " fallbacks"));
    COMPARE(r.lpCertificateFailures, 0);
}

// The crate scene on finer grids: every interior-point answer certified. Its clearance LPs
// used to fail the certificate 1 and 4 times at m = 100 and 200 (the torques' reduced costs
// stalled at ~1e-8 once a zero pivot had raised the regularization of every pivot 100x:
// lp/StaticLdlt factorizeQuasiDefinite, docs/benchmarks.md), and sent 1 and 3 LPs to a second
// backend; at most one now (m = 200: a polish LP whose elastic form does not converge in the
// interior point, answered by it without the slacks).
namespace {
struct CrateRow {
    int points;
};
} // namespace
MAXLOAD_DATA_TEST(crateCertifiedOnFinerGrids, CrateRow, {{"m = 100", {100}}, {"m = 200", {200}}}) {
    Scenario s = loadScenarioFile(scenePath("puma_tracked_obstacle.json")).scenario;
    s.task.points = row.points;
    const IlpResult r = IlpSolver(s).solve();
    COMPARE(r.status, IlpStatus::Converged);
    COMPARE(r.lpCertificateFailures, 0);
    VERIFY2(r.lpFallbacks <= 1, str(r.lpFallbacks, " fallbacks"));
}

MAXLOAD_TEST_MAIN("TstIlp")
