// The ILP on the paper scene: convergence, the checks of MODEL.md on the result, the fixed-path
// capacity, infeasibility named clearly, the iteration cap, and cancellation within one LP.

#include "TestSupport.h"

#include "dynamics/Dynamics.h"
#include "ilp/IlpSolver.h"

#include <QElapsedTimer>
#include <QtTest>
#include <thread>

using namespace maxload;
using namespace maxload::test;

class TstIlp : public QObject {
    Q_OBJECT
    Scenario sc = paperScenario();
    IlpResult paper; // solved once in initTestCase

private slots:
    void initTestCase();
    void paperSceneConverges();
    void resultSatisfiesTheDiscreteProblem();
    void fixedPathCapacity();
    void eulerResimulationReproducesStates();
    void elbowSwitchIsInfeasible();
    void strongerElbowMotorIsFeasible();
    void iterationCapReturnsBestConsistent();
    void loadCapStops();
    void cancelDuringPolish();
    void cancelFromProgress();
    void cancelWithinOneLpSolve();
    void simplexAndInteriorPointAgree_data();
    void simplexAndInteriorPointAgree();
};

void TstIlp::initTestCase() {
    IlpSolver solver(sc);
    paper = solver.solve();
}

void TstIlp::paperSceneConverges() {
    QCOMPARE(paper.status, IlpStatus::Converged);
    QCOMPARE(paper.optimalSource, std::string("ilp"));
    // MODEL.md: a capacity of a few kg on the initial trajectory, raised by roughly half again.
    QVERIFY2(paper.initialCapacity.capacity > 2.0 && paper.initialCapacity.capacity < 2.5,
             qPrintable(QString::number(paper.initialCapacity.capacity)));
    QVERIFY2(paper.loadMass > 1.4 * paper.initialCapacity.capacity,
             qPrintable(QString::number(paper.loadMass)));
    QVERIFY(paper.loadMass > 3.40 && paper.loadMass < 3.55);
    QVERIFY(paper.lpSolves <= 40);
    QVERIFY(!paper.history.empty());
    QVERIFY(std::fabs(paper.history.back() - paper.loadMass) < 1e-12);
    QCOMPARE(static_cast<int>(paper.iterations.size()), paper.lpSolves);
    for (const auto& it : paper.iterations) {
        QVERIFY(it.lpRows > 0 && it.lpCols > 0);
        QVERIFY(it.phase == "ascent" || it.phase == "polish");
    }
    qInfo("capacity %.6f kg (%s) -> m_L %.6f kg in %d LP solves, %.2f s",
          paper.initialCapacity.capacity, paper.initialCapacity.message.c_str(), paper.loadMass,
          paper.lpSolves, paper.solveSeconds);
}

void TstIlp::resultSatisfiesTheDiscreteProblem() {
    const auto& c = paper.checks;
    QVERIFY2(c.defect <= 1e-10, qPrintable(QString("Euler defect %1").arg(c.defect)));
    QVERIFY2(c.maxTorqueViolationNodes <= 1e-9,
             qPrintable(QString("window %1").arg(c.maxTorqueViolationNodes)));
    QVERIFY(paper.endError <= 1e-9);
    QVERIFY(c.endToolError <= 1e-9);
    const Trajectory& t = paper.optimal;
    // joint limits at every node
    for (int j = 0; j <= t.points; ++j)
        for (int i = 0; i < sc.model.dof(); ++i) {
            QVERIFY(t.q(i, j) >= sc.model.joint(i).lower - 1e-9);
            QVERIFY(t.q(i, j) <= sc.model.joint(i).upper + 1e-9);
        }
    // the controls are the torques the motion needs (inverse dynamics, eq. 10)
    for (int j = 0; j < t.points; ++j) {
        const VecX tau =
            inverseDynamics(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), t.loadMass);
        QVERIFY(relErr(tau, t.tau.col(j), 1.0) < 1e-9);
    }
    // the optimum uses the motors to their limits somewhere (the paper's observation)
    QVERIFY(c.maxTorqueViolationFine >= 0.0);
    QVERIFY(std::isfinite(c.rk4TipError));
}

void TstIlp::fixedPathCapacity() {
    const Trajectory t = initialTrajectory(sc);
    const FixedPathCapacity cap = maxload::fixedPathCapacity(sc, t);
    QVERIFY(cap.feasible);
    QCOMPARE(sc.model.joint(cap.joint).name, std::string("theta1"));
    // every node, j = 0..m: tau is affine in m_L, so the capacity sits exactly on a bound
    auto torquesAt = [&](int j, double m) {
        return inverseDynamics(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), m);
    };
    auto worst = [&](double m) {
        double w = -kInf;
        for (int j = 0; j <= t.points; ++j) {
            const VecX tau = torquesAt(j, m);
            for (int i : limitedJoints(sc)) {
                const auto& mo = sc.model.joint(i).motor;
                w = std::max(
                    w, std::max(tau(i) - mo.upper(t.qd(i, j)), mo.lower(t.qd(i, j)) - tau(i)));
            }
        }
        return w;
    };
    QVERIFY(std::fabs(worst(cap.capacity)) < 1e-9); // exactly at a bound
    QVERIFY(worst(cap.capacity * 0.999) < 0);
    QVERIFY(worst(cap.capacity * 1.001) > 0);
    const VecX tau = torquesAt(cap.node, cap.capacity);
    QVERIFY(std::fabs(tau(cap.joint) -
                      sc.model.joint(cap.joint).motor.upper(t.qd(cap.joint, cap.node))) < 1e-9);
}

void TstIlp::eulerResimulationReproducesStates() {
    // Re-simulate the optimal torques through the discrete dynamics (eq. 13) from X(0): the
    // states must come back (the result is dynamically consistent, not just LP-feasible).
    const Trajectory& t = paper.optimal;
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
    QVERIFY2(worst < 1e-8, qPrintable(QString("re-simulated state error %1").arg(worst)));
}

void TstIlp::elbowSwitchIsInfeasible() {
    // MODEL.md: with the prescribed joint's torque limited too, gravity alone needs about
    // 11.8 N·m at the elbow against 6.67: infeasible even at zero load, said clearly.
    Scenario c = sc;
    c.task.limitPrescribedTorque = true;
    IlpSolver solver(c);
    const IlpResult r = solver.solve();
    QCOMPARE(r.status, IlpStatus::Infeasible);
    QVERIFY2(r.message.find("theta2") != std::string::npos, r.message.c_str());
    QVERIFY2(r.message.find("m_L = 0") != std::string::npos, r.message.c_str());
    // the ILP still tries from m_L = 0; its LP is infeasible and names the elbow's window
    QCOMPARE(r.infeasibleGroups.size(), size_t(1));
    QVERIFY2(r.infeasibleGroups[0].find("prescribed joint theta2") != std::string::npos,
             r.infeasibleGroups[0].c_str());
    QVERIFY(r.lpSolves <= 2);
}

void TstIlp::strongerElbowMotorIsFeasible() {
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
    QCOMPARE(r.status, IlpStatus::Converged);
    QVERIFY(r.loadMass > r.initialCapacity.capacity);
    QVERIFY2(r.checks.maxTorqueViolationNodes <= 1e-9,
             qPrintable(QString::number(r.checks.maxTorqueViolationNodes)));
}

void TstIlp::iterationCapReturnsBestConsistent() {
    Scenario c = sc;
    c.solver.maxIterations = 3;
    IlpSolver solver(c);
    const IlpResult r = solver.solve();
    QCOMPARE(r.status, IlpStatus::NotConverged);
    QVERIFY(r.message.find("no convergence within 3 LP solves") != std::string::npos);
    // whatever it returns is dynamically consistent or the initial trajectory itself
    if (r.optimalSource == "ilp")
        QVERIFY(r.checks.defect <= 1e-6);
    else
        QCOMPARE(r.loadMass, r.initialCapacity.capacity);
}

void TstIlp::loadCapStops() {
    // m_L held at max_load never falls: the run must still stop and polish (found in review)
    Scenario c = sc;
    c.task.maxLoad = 1.0;
    IlpSolver solver(c);
    const IlpResult r = solver.solve();
    QCOMPARE(r.status, IlpStatus::Converged);
    QVERIFY(std::fabs(r.loadMass - 1.0) < 1e-3);
    QVERIFY(r.checks.defect <= 1e-10);
    QVERIFY(r.lpSolves < 20);
}

void TstIlp::cancelDuringPolish() {
    std::atomic<bool> cancel{false};
    IlpSolver solver(sc);
    const IlpResult r = solver.solve(
        [&](const IterationReport& it) {
            if (it.phase == "polish") cancel = true;
        },
        &cancel);
    QCOMPARE(r.status, IlpStatus::Cancelled);
}

void TstIlp::cancelFromProgress() {
    std::atomic<bool> cancel{false};
    IlpSolver solver(sc);
    const IlpResult r = solver.solve(
        [&](const IterationReport& it) {
            if (it.index == 2) cancel = true;
        },
        &cancel);
    QCOMPARE(r.status, IlpStatus::Cancelled);
    QCOMPARE(r.lpSolves, 2); // no LP started after the flag was set
    QVERIFY(r.optimalSource == "ilp" || r.loadMass == r.initialCapacity.capacity);
}

void TstIlp::cancelWithinOneLpSolve() {
    // Cancel from another thread at an arbitrary moment: the run must return within one LP
    // solve (the flag is polled before each LP and by lp_solve's abort callback inside it).
    std::atomic<bool> cancel{false};
    std::atomic<int> done{0};
    std::atomic<double> longestLp{0.0};
    IlpResult r;
    QElapsedTimer sinceCancel;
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
    const double latency = sinceCancel.nsecsElapsed() * 1e-9;
    qInfo("returned %.3f s after cancel; longest LP so far %.3f s", latency, longestLp.load());
    QCOMPARE(r.status, IlpStatus::Cancelled);
    QVERIFY(latency <= longestLp.load() + 0.5); // one LP, plus the checks of the returned result
}

void TstIlp::simplexAndInteriorPointAgree_data() {
    QTest::addColumn<int>("points");
    // (At m = 20 the two reach different local optima, 3.5404 and 3.5552 kg: the coarse grid
    // has several, and which one the ascent ends in depends on the LP's choice of vertex.)
    QTest::newRow("m = 50") << 50;
    QTest::newRow("m = 100") << 100;
}

void TstIlp::simplexAndInteriorPointAgree() {
    // The whole ILP with the simplex alone and with the interior point (the default): both
    // converge to a consistent trajectory and the same load. Their LP solutions differ where the
    // LP optimum is not unique (the simplex returns a vertex, the interior point the middle of
    // the optimal face), so the iterates take different paths to the same local optimum.
    QFETCH(int, points);
    Scenario a = sc, b = sc;
    a.task.points = b.task.points = points;
    a.solver.lpMethod = LpAlgorithm::Simplex;
    b.solver.lpMethod = LpAlgorithm::InteriorPoint;
    IlpSolver sa(a), sb(b);
    const IlpResult ra = sa.solve(), rb = sb.solve();
    QCOMPARE(ra.status, IlpStatus::Converged);
    QCOMPARE(rb.status, IlpStatus::Converged);
    QVERIFY(rb.checks.defect <= 1e-10);
    QVERIFY(rb.checks.maxTorqueViolationNodes <= 1e-9);
    const double rel = std::fabs(ra.loadMass - rb.loadMass) / ra.loadMass;
    QVERIFY2(rel < 1e-3, qPrintable(QString("simplex %1 kg, interior point %2 kg")
                                        .arg(ra.loadMass, 0, 'g', 9)
                                        .arg(rb.loadMass, 0, 'g', 9)));
    int fallbacks = 0;
    for (const auto& it : rb.iterations) fallbacks += it.lpAttempts.size() > 1;
    qInfo("m_L simplex %.6f kg (%d LPs, %.3f s), interior point %.6f kg (%d LPs, %d fallbacks, "
          "%.3f s)",
          ra.loadMass, ra.lpSolves, ra.solveSeconds, rb.loadMass, rb.lpSolves, fallbacks,
          rb.solveSeconds);
}

QTEST_GUILESS_MAIN(TstIlp)
#include "tst_ilp.moc"
