// The lp_solve wrapper (status codes, bounds, ranges, free columns, cancel) and the two LP forms
// of an ILP iteration: the paper's condensed eq. (45) and the sparse form must give the same
// LP solution on the same linearization.

#include "TestSupport.h"

#include "ilp/IlpSolver.h"

#include <QtTest>
#include <random>

using namespace maxload;
using namespace maxload::test;

class TstLp : public QObject {
    Q_OBJECT
private slots:
    void smallLpOptimal();
    void freeColumnsAndRanges();
    void infeasibleAndUnbounded();
    void cancelFlagAbortsSimplex();
    void condensedEqualsSparse_data();
    void condensedEqualsSparse();
};

void TstLp::smallLpOptimal() {
    // max 3x + 2y  s.t.  x + y <= 4, x + 3y <= 6, 0 <= x <= 3, y >= 0  ->  x = 3, y = 1, z = 11
    LinearProgram lp;
    const int x = lp.addColumn(0, 3, 3), y = lp.addColumn(0, kInf, 2);
    lp.rows.push_back({{x, y}, {1, 1}, -kInf, 4});
    lp.rows.push_back({{x, y}, {1, 3}, -kInf, 6});
    const LpSolution s = solveLinearProgram(lp);
    QVERIFY(s.ok());
    QCOMPARE(s.x[0], 3.0);
    QVERIFY(std::fabs(s.x[1] - 1.0) < 1e-12);
    QVERIFY(std::fabs(s.objective - 11.0) < 1e-12);
}

void TstLp::freeColumnsAndRanges() {
    // min x  with x free, and a two-sided row -5 <= x - y <= -2, y in [0, 1]: x = -5
    LinearProgram lp;
    lp.maximize = false;
    const int x = lp.addColumn(-kInf, kInf, 1), y = lp.addColumn(0, 1, 0);
    lp.rows.push_back({{x, y}, {1, -1}, -5, -2});
    LpSolution s = solveLinearProgram(lp);
    QVERIFY(s.ok());
    QVERIFY(std::fabs(s.x[0] + 5.0) <
            1e-12); // only reachable because x is free (lp_solve's default is x >= 0)
    // equality row and maximize: x - y = -2 -> max x = -1 with y = 1
    lp.maximize = true;
    lp.rows[0].lower = lp.rows[0].upper = -2;
    s = solveLinearProgram(lp);
    QVERIFY(s.ok());
    QVERIFY(std::fabs(s.x[0] + 1.0) < 1e-12);
}

void TstLp::infeasibleAndUnbounded() {
    LinearProgram lp;
    const int x = lp.addColumn(0, 1, 1);
    lp.rows.push_back({{x}, {1}, 2, kInf});
    QCOMPARE(solveLinearProgram(lp).status, LpStatus::Infeasible);
    LinearProgram ub;
    const int a = ub.addColumn(0, kInf, 1), b = ub.addColumn(0, kInf, 1);
    ub.rows.push_back({{a, b}, {1, -1}, -kInf, 1});
    const LpSolution s = solveLinearProgram(ub);
    QCOMPARE(s.status, LpStatus::Unbounded);
    QVERIFY(s.message.find("UNBOUNDED") != std::string::npos);
}

void TstLp::cancelFlagAbortsSimplex() {
    // A dense random LP big enough for many simplex iterations; a set flag aborts it.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LinearProgram lp;
    const int n = 400;
    for (int c = 0; c < n; ++c) lp.addColumn(0, kInf, u(rng));
    for (int r = 0; r < n; ++r) {
        LinearProgram::Row row;
        for (int c = 0; c < n; ++c) row.index.push_back(c), row.value.push_back(u(rng));
        row.upper = 1.0 + u(rng);
        lp.rows.push_back(row);
    }
    std::atomic<bool> cancel{true};
    const LpSolution s = solveLinearProgram(lp, {}, &cancel);
    QCOMPARE(s.status, LpStatus::Cancelled);
    cancel = false;
    QVERIFY(solveLinearProgram(lp, {}, &cancel).ok());
}

void TstLp::condensedEqualsSparse_data() {
    QTest::addColumn<double>("radius");
    QTest::addColumn<bool>("elastic");
    QTest::addColumn<bool>("regularized");
    QTest::addColumn<bool>("tolerance");
    QTest::newRow("r = 0.2") << 0.2 << false << false << false;
    QTest::newRow("r = 0.2, elastic") << 0.2 << true << false << false;
    QTest::newRow("r = 0.5") << 0.5 << false << false << false;
    QTest::newRow("r = 0.5, end tolerances") << 0.5 << false << false << true;
}

void TstLp::condensedEqualsSparse() {
    QFETCH(double, radius);
    QFETCH(bool, elastic);
    QFETCH(bool, regularized);
    QFETCH(bool, tolerance);
    Scenario sc = paperScenario();
    if (!regularized) sc.solver.torqueRateWeight = 0.0;
    if (tolerance) sc.task.endTolerancePosition = 1e-3, sc.task.endToleranceVelocity = 1e-3;
    IlpSolver solver(sc);
    const LinearizedProblem p = solver.firstLinearization(radius, elastic);
    LpOptions tight;
    tight.tight = true;
    const LinearizedSolution a = solveSparseForm(p, tight), b = solveCondensedForm(p, tight);
    QVERIFY2(a.lp.ok(), a.lp.message.c_str());
    QVERIFY2(b.lp.ok(), b.lp.message.c_str());
    const double dm = std::fabs(a.m - b.m) / a.m;
    QVERIFY2(dm < 1e-6,
             qPrintable(
                 QString("m_L sparse %1, condensed %2").arg(a.m, 0, 'g', 12).arg(b.m, 0, 'g', 12)));
    QVERIFY(std::fabs(a.lp.objective - b.lp.objective) <= 1e-6 * std::fabs(a.lp.objective));
    QVERIFY(a.m > p.mLower); // the LP moved: not a trivially equal answer
    // the condensed form's states, rolled out through eqs. (20)-(26), satisfy the sparse form's
    // bounds: the same feasible set
    for (int j = 1; j <= p.m; ++j)
        for (int r = 0; r < p.nx; ++r) {
            QVERIFY(b.X(r, j) >= p.xLower(r, j) - 1e-7);
            QVERIFY(b.X(r, j) <= p.xUpper(r, j) + 1e-7);
        }
    // sizes: the sparse form has far fewer non-zeros
    QVERIFY(a.nonZeros < b.nonZeros);
    qInfo("m_L = %.9f kg (sparse %d x %d, %zu nz) vs %.9f kg (condensed %d x %d, %zu nz)", a.m,
          a.rows, a.cols, a.nonZeros, b.m, b.rows, b.cols, b.nonZeros);
}

QTEST_GUILESS_MAIN(TstLp)
#include "tst_lp.moc"
