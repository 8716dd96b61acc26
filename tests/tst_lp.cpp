// The lp_solve wrapper (status codes, bounds, ranges, free columns, cancel) and the two LP forms
// of an ILP iteration: the paper's condensed eq. (45) and the sparse form must give the same
// LP solution on the same linearization.

#include "CoreTest.h"
#include "TestSupport.h"

#include "ilp/IlpSolver.h"
#include "lp/StaticLdlt.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <optional>

#include <random>

using namespace maxload;
using namespace maxload::test;

namespace {
/// A dense random n x n LP (max c'x, Ax <= b, x >= 0) big enough for many simplex pivots.
LinearProgram denseRandomLp(int n) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    LinearProgram lp;
    for (int c = 0; c < n; ++c) lp.addColumn(0, kInf, u(rng));
    for (int r = 0; r < n; ++r) {
        LinearProgram::Row row;
        for (int c = 0; c < n; ++c) row.index.push_back(c), row.value.push_back(u(rng));
        row.upper = 1.0 + u(rng);
        lp.rows.push_back(row);
    }
    return lp;
}
/// The LP solved by lp_solve (tight tolerances) and by `method`.
std::pair<LinearizedSolution, LinearizedSolution> simplexAnd(const LinearizedProblem& p,
                                                             LpMethod method) {
    LpOptions simplex, other;
    simplex.tight = true;
    other.method = method;
    return {solveSparseForm(p, simplex), solveSparseForm(p, other)};
}
} // namespace

MAXLOAD_TEST(smallLpOptimal) {
    // max 3x + 2y  s.t.  x + y <= 4, x + 3y <= 6, 0 <= x <= 3, y >= 0  ->  x = 3, y = 1, z = 11
    LinearProgram lp;
    const int x = lp.addColumn(0, 3, 3), y = lp.addColumn(0, kInf, 2);
    lp.rows.push_back({{x, y}, {1, 1}, -kInf, 4});
    lp.rows.push_back({{x, y}, {1, 3}, -kInf, 6});
    const LpSolution s = solveLinearProgram(lp);
    VERIFY(s.ok());
    COMPARE(s.x[0], 3.0);
    VERIFY(std::fabs(s.x[1] - 1.0) < 1e-12);
    VERIFY(std::fabs(s.objective - 11.0) < 1e-12);
}

MAXLOAD_TEST(freeColumnsAndRanges) {
    // min x  with x free, and a two-sided row -5 <= x - y <= -2, y in [0, 1]: x = -5
    LinearProgram lp;
    lp.maximize = false;
    const int x = lp.addColumn(-kInf, kInf, 1), y = lp.addColumn(0, 1, 0);
    lp.rows.push_back({{x, y}, {1, -1}, -5, -2});
    LpSolution s = solveLinearProgram(lp);
    VERIFY(s.ok());
    VERIFY(std::fabs(s.x[0] + 5.0) <
           1e-12); // only reachable because x is free (lp_solve's default is x >= 0)
    // equality row and maximize: x - y = -2 -> max x = -1 with y = 1
    lp.maximize = true;
    lp.rows[0].lower = lp.rows[0].upper = -2;
    s = solveLinearProgram(lp);
    VERIFY(s.ok());
    VERIFY(std::fabs(s.x[0] + 1.0) < 1e-12);
}

MAXLOAD_TEST(infeasibleAndUnbounded) {
    LinearProgram lp;
    const int x = lp.addColumn(0, 1, 1);
    lp.rows.push_back({{x}, {1}, 2, kInf});
    COMPARE(solveLinearProgram(lp).status, LpStatus::Infeasible);
    LinearProgram ub;
    const int a = ub.addColumn(0, kInf, 1), b = ub.addColumn(0, kInf, 1);
    ub.rows.push_back({{a, b}, {1, -1}, -kInf, 1});
    const LpSolution s = solveLinearProgram(ub);
    COMPARE(s.status, LpStatus::Unbounded);
    VERIFY(s.message.find("UNBOUNDED") != std::string::npos);
}

MAXLOAD_TEST(cancelFlagAbortsSimplex) {
    // A dense random LP big enough for many simplex iterations; a set flag aborts it.
    const int n = 400;
    const LinearProgram lp = denseRandomLp(n);
    std::atomic<bool> cancel{true};
    const LpSolution s = solveLinearProgram(lp, {}, &cancel);
    COMPARE(s.status, LpStatus::Cancelled);
    cancel = false;
    VERIFY(solveLinearProgram(lp, {}, &cancel).ok());
}

/// The dense 400 x 400 LP above: with a budget of half the pivots it needs, the simplex ends
/// as "iteration limit" after exactly that many pivots (plus the one that crossed it).
MAXLOAD_TEST(pivotBudgetEndsSimplex) {
    const int n = 400;
    const LinearProgram lp = denseRandomLp(n);
    const LpSolution full = solveLinearProgram(lp);
    VERIFY(full.ok());
    VERIFY2(full.iterations > 20, str(full.iterations));
    LpOptions o;
    o.pivotsPerRowAndColumn = 0.5 * static_cast<double>(full.iterations) / (2 * n);
    o.pivotsPerNonZero = 0; // (this dense LP has 160,000)
    const long long budget = static_cast<long long>(std::ceil(o.pivotsPerRowAndColumn * 2 * n));
    const LpSolution cut = solveLinearProgram(lp, o);
    COMPARE(cut.status, LpStatus::IterationLimit);
    VERIFY2(cut.iterations > budget && cut.iterations <= budget + 2,
            argf("%1 pivots, budget %2", cut.iterations, budget));
    VERIFY(contains(cut.message, "pivot budget"));
    COMPARE(lpStatusName(cut.status), "iteration limit");
    INFOF("%lld pivots to the optimum; with a budget of %lld: %s", full.iterations, budget,
          cut.message.c_str());
}

/// K1 = 1e-9 N·m (now refused by the loader) made every LP of the paper scene fall back to the
/// simplex, which pivoted for the whole 60 s time limit (80,000 pivots in 2 s on 462 rows).
/// With the budget the same LP ends within 20 pivots per row and column, whatever the clock.
MAXLOAD_TEST(badlyScaledLpEndsWithinBudget) {
    Scenario sc = paperScenario();
    std::vector<Joint> joints = sc.model.joints();
    joints[1].motor.K1 = 1e-9;
    sc.model = RobotModel(joints, sc.model.toolParent(), sc.model.toolPoint(), sc.model.gravity(),
                          sc.model.redundancy());
    IlpSolver solver(sc);
    const LinearizedProblem p = solver.firstLinearization(0.2, true);
    LpOptions o;
    o.timeLimitSeconds = 60;
    const LinearizedSolution s = solveSparseForm(p, o);
    VERIFY2(s.lp.status != LpStatus::Timeout, s.lp.message.c_str());
    const long long budget = static_cast<long long>(std::ceil(std::max(
        o.pivotsPerRowAndColumn * (static_cast<double>(s.rows) + static_cast<double>(s.cols)),
        o.pivotsPerNonZero * static_cast<double>(s.nonZeros))));
    VERIFY2(s.lp.iterations <= budget + 2, argf("%1 pivots, budget %2", s.lp.iterations, budget));
    INFOF("K1 = 1e-9: %s after %lld pivots (budget %lld), %.3f s", lpStatusName(s.lp.status),
          s.lp.iterations, budget, s.lp.seconds);
}

namespace {
struct CondensedEqualsSparseRow {
    double radius;
    bool elastic;
    bool regularized;
    bool tolerance;
};
} // namespace

MAXLOAD_DATA_TEST(condensedEqualsSparse, CondensedEqualsSparseRow,
                  {{"r = 0.2", {0.2, false, false, false}},
                   {"r = 0.2, elastic", {0.2, true, false, false}},
                   {"r = 0.5", {0.5, false, false, false}},
                   {"r = 0.5, end tolerances", {0.5, false, false, true}}}) {
    Scenario sc = paperScenario();
    if (!row.regularized) sc.solver.torqueRateWeight = 0.0;
    if (row.tolerance) sc.task.endTolerancePosition = 1e-3, sc.task.endToleranceVelocity = 1e-3;
    IlpSolver solver(sc);
    const LinearizedProblem p = solver.firstLinearization(row.radius, row.elastic);
    LpOptions tight;
    tight.tight = true;
    const LinearizedSolution a = solveSparseForm(p, tight), b = solveCondensedForm(p, tight);
    VERIFY2(a.lp.ok(), a.lp.message.c_str());
    VERIFY2(b.lp.ok(), b.lp.message.c_str());
    const double dm = std::fabs(a.m - b.m) / a.m;
    VERIFY2(dm < 1e-6,

            argf("m_L sparse %1, condensed %2", a.m, b.m));
    VERIFY(std::fabs(a.lp.objective - b.lp.objective) <= 1e-6 * std::fabs(a.lp.objective));
    VERIFY(a.m > p.mLower); // the LP moved: not a trivially equal answer
    // the condensed form's states, rolled out through eqs. (20)-(26), satisfy the sparse form's
    // bounds: the same feasible set
    for (int j = 1; j <= p.m; ++j)
        for (int r = 0; r < p.nx; ++r) {
            VERIFY(b.X(r, j) >= p.xLower(r, j) - 1e-7);
            VERIFY(b.X(r, j) <= p.xUpper(r, j) + 1e-7);
        }
    // sizes: the sparse form has far fewer non-zeros
    VERIFY(a.nonZeros < b.nonZeros);
    INFOF("m_L = %.9f kg (sparse %d x %d, %zu nz) vs %.9f kg (condensed %d x %d, %zu nz)", a.m,
          a.rows, a.cols, a.nonZeros, b.m, b.rows, b.cols, b.nonZeros);
}

// ---- the interior-point method (InteriorPoint.cpp) ----------------------------------------

namespace {
struct InteriorPointSmallLpsRow {
    int which;
    double objective;
};
} // namespace

// Small LPs with known optima, covering what the ILP's LPs contain: bounds on both sides,
// free columns, fixed columns, range and equality rows, maximize and minimize.
MAXLOAD_DATA_TEST(interiorPointSmallLps, InteriorPointSmallLpsRow,
                  {{"two inequalities, max", {0, 11.0}},
                   {"free column, range row, min", {1, -5.0}},
                   {"equality row, max", {2, -1.0}},
                   {"fixed column moves to the rhs", {3, 7.0}},
                   {"degenerate vertex", {4, 2.0}}}) {
    LinearProgram lp;
    switch (row.which) {
    case 0: { // max 3x + 2y, x + y <= 4, x + 3y <= 6, 0 <= x <= 3, y >= 0
        const int x = lp.addColumn(0, 3, 3), y = lp.addColumn(0, kInf, 2);
        lp.rows.push_back({{x, y}, {1, 1}, -kInf, 4});
        lp.rows.push_back({{x, y}, {1, 3}, -kInf, 6});
        break;
    }
    case 1: { // min x, x free, -5 <= x - y <= -2, y in [0, 1]
        lp.maximize = false;
        const int x = lp.addColumn(-kInf, kInf, 1), y = lp.addColumn(0, 1, 0);
        lp.rows.push_back({{x, y}, {1, -1}, -5, -2});
        break;
    }
    case 2: { // max x, x - y = -2, y in [0, 1]
        const int x = lp.addColumn(-kInf, kInf, 1), y = lp.addColumn(0, 1, 0);
        lp.rows.push_back({{x, y}, {1, -1}, -2, -2});
        break;
    }
    case 3: { // max x + 2f, f fixed at 3, x + f <= 4  ->  x = 1, row.objective 7
        const int x = lp.addColumn(-10, 10, 1), f = lp.addColumn(3, 3, 2);
        lp.rows.push_back({{x, f}, {1, 1}, -kInf, 4});
        break;
    }
    case 4: { // max x + y with three constraints through the optimum (1, 1)
        const int x = lp.addColumn(0, kInf, 1), y = lp.addColumn(0, kInf, 1);
        lp.rows.push_back({{x}, {1}, -kInf, 1});
        lp.rows.push_back({{y}, {1}, -kInf, 1});
        lp.rows.push_back({{x, y}, {1, 1}, -kInf, 2});
        break;
    }
    }
    LpOptions o;
    o.method = LpMethod::InteriorPoint;
    o.tight = true; // gap 1e-9 (the ascent's default gap is 1e-6: checked against it below)
    const LpSolution s = solveLinearProgram(lp, o);
    VERIFY2(s.ok(), s.message.c_str());
    o.tight = false;
    const LpSolution loose = solveLinearProgram(lp, o);
    VERIFY2(loose.ok() &&
                std::fabs(loose.objective - row.objective) < 1e-5 * (1 + std::fabs(row.objective)),
            loose.message.c_str());
    VERIFY2(std::fabs(s.objective - row.objective) < 1e-7,

            argf("objective %1, expected %2", s.objective, row.objective));
    const LpSolution ref = solveLinearProgram(lp); // the simplex
    VERIFY(ref.ok());
    for (size_t j = 0; j < s.x.size(); ++j) {
        VERIFY(s.x[j] >= lp.columnLower[j] && s.x[j] <= lp.columnUpper[j]);
        if (row.which != 4) VERIFY(std::fabs(s.x[j] - ref.x[j]) < 1e-7); // unique optima
    }
}

MAXLOAD_TEST(interiorPointReportsFailureNotOptimal) {
    // An interior point cannot certify infeasibility; it must never return "optimal" for it.
    LpOptions o;
    o.method = LpMethod::InteriorPoint;
    LinearProgram lp;
    const int x = lp.addColumn(0, 1, 1), y = lp.addColumn(0, 1, 1);
    lp.rows.push_back({{x, y}, {1, 1}, 3, kInf});
    LpSolution s = solveLinearProgram(lp, o);
    VERIFY(!s.ok());
    VERIFY(!s.message.empty());
    // crossed bounds are named
    LinearProgram bad;
    bad.addColumn(2, 1, 1);
    s = solveLinearProgram(bad, o);
    COMPARE(s.status, LpStatus::Infeasible);
    VERIFY(s.message.find("column 1") != std::string::npos);
    // cancel
    std::atomic<bool> cancel{true};
    s = solveLinearProgram(lp, o, &cancel);
    COMPARE(s.status, LpStatus::Cancelled);
}

namespace {
struct InteriorPointEqualsSimplexRow {
    int points;
    double radius;
    bool tolerance;
};
} // namespace

MAXLOAD_DATA_TEST(interiorPointEqualsSimplex, InteriorPointEqualsSimplexRow,
                  {{"m = 50, r = 0.2", {50, 0.2, false}},
                   {"m = 50, r = 1", {50, 1.0, false}},
                   {"m = 50, no trust box", {50, -1.0, false}},
                   {"m = 120, r = 0.5, end tolerances", {120, 0.5, true}}}) {
    // The same LP of an ILP iteration by both methods: m_L, the objective and the states agree
    // where the optimum is unique; both satisfy the linearized Euler steps.
    Scenario sc = paperScenario();
    sc.task.points = row.points;
    if (row.tolerance) sc.task.endTolerancePosition = 1e-3, sc.task.endToleranceVelocity = 1e-3;
    IlpSolver solver(sc);
    const LinearizedProblem p = solver.firstLinearization(row.radius, false);
    const auto [a, b] = simplexAnd(p, LpMethod::InteriorPoint);
    VERIFY2(a.lp.ok(), a.lp.message.c_str());
    VERIFY2(b.lp.ok(), b.lp.message.c_str());
    const double dm = std::fabs(a.m - b.m) / a.m;
    VERIFY2(dm < 1e-7, argf("m_L simplex %1, interior point %2", a.m, b.m));
    VERIFY(a.m > p.mLower + 0.1); // the LP moved
    const double residual = linearizedStepResidual(p, b.X, b.u, b.m);
    VERIFY2(residual < 1e-10, argf("Euler-step residual %1", residual));
    for (int j = 0; j < p.m; ++j)
        for (int k = 0; k < p.nu; ++k) {
            VERIFY(b.u(k, j) >= p.uLower(k, j) - 1e-12);
            VERIFY(b.u(k, j) <= p.uUpper(k, j) + 1e-12);
        }
    INFOF("m_L = %.10f kg (simplex, %lld pivots, %.4f s) vs %.10f kg (interior point, %lld "
          "iterations, %.4f s)",
          a.m, a.lp.iterations, a.lp.seconds, b.m, b.lp.iterations, b.lp.seconds);
}

MAXLOAD_TEST(interiorPointReferenceShift) {
    // Solving for the change from a reference point gives the same answer as from scratch,
    // whatever the reference (here: the optimum itself, and a far-off point).
    LinearProgram lp;
    const int x = lp.addColumn(0, 3, 3), y = lp.addColumn(0, kInf, 2),
              z = lp.addColumn(-kInf, kInf, 0);
    lp.rows.push_back({{x, y}, {1, 1}, -kInf, 4});
    lp.rows.push_back({{x, y}, {1, 3}, -kInf, 6});
    lp.rows.push_back({{x, z}, {1, 1}, 10, 10});
    LpOptions o;
    o.method = LpMethod::InteriorPoint;
    for (const std::vector<double>& ref :
         {std::vector<double>{3, 1, 7}, std::vector<double>{-50, 80, 1e3}}) {
        lp.reference = ref;
        lp.referenceStep = 0.0;
        LpSolution s = solveLinearProgram(lp, o);
        VERIFY2(s.ok(), s.message.c_str());
        VERIFY(std::fabs(s.x[0] - 3) < 1e-7 && std::fabs(s.x[1] - 1) < 1e-7 &&
               std::fabs(s.x[2] - 7) < 1e-7);
        lp.referenceStep = 1e-3; // the change measured in units of 1e-3
        s = solveLinearProgram(lp, o);
        VERIFY2(s.ok(), s.message.c_str());
        VERIFY(std::fabs(s.objective - 11.0) < 1e-7);
    }
}

// Clp as an LP backend: the small LPs' optima, their duals in the LP's own sense, infeasible and
// unbounded LPs told apart.
MAXLOAD_TEST(clpSmallLps) {
    LpOptions clp;
    clp.method = LpMethod::Clp;
    // max x + y  s.t.  x + 2y <= 4, 3x + y <= 6, x, y >= 0: x = 1.6, y = 1.2, z = 2.8, and the
    // duals solve A'y = c: y = (0.4, 0.2)
    LinearProgram lp;
    const int x = lp.addColumn(0, kInf, 1), y = lp.addColumn(0, kInf, 1);
    lp.rows.push_back({{x, y}, {1, 2}, -kInf, 4});
    lp.rows.push_back({{x, y}, {3, 1}, -kInf, 6});
    LpSolution s = solveLinearProgram(lp, clp);
    VERIFY2(s.ok(), s.message.c_str());
    VERIFY(std::fabs(s.x[0] - 1.6) < 1e-12 && std::fabs(s.x[1] - 1.2) < 1e-12);
    VERIFY(std::fabs(s.objective - 2.8) < 1e-12);
    COMPARE(s.rowDuals.size(), size_t(2));
    VERIFY2(std::fabs(s.rowDuals[0] - 0.4) < 1e-12 && std::fabs(s.rowDuals[1] - 0.2) < 1e-12,
            argf("duals %1 %2", s.rowDuals[0], s.rowDuals[1]));
    // the same with a reference point far away: the shift is undone exactly
    lp.reference = {1e3, -2e3};
    s = solveLinearProgram(lp, clp);
    VERIFY(s.ok() && std::fabs(s.objective - 2.8) < 1e-9 && std::fabs(s.x[0] - 1.6) < 1e-9);
    // free column, two-sided row, minimize: x = -5
    LinearProgram fr;
    fr.maximize = false;
    const int a = fr.addColumn(-kInf, kInf, 1), b = fr.addColumn(0, 1, 0);
    fr.rows.push_back({{a, b}, {1, -1}, -5, -2});
    s = solveLinearProgram(fr, clp);
    VERIFY(s.ok() && std::fabs(s.x[0] + 5.0) < 1e-12);
    LinearProgram inf;
    const int c = inf.addColumn(0, 1, 1);
    inf.rows.push_back({{c}, {1}, 2, kInf});
    COMPARE(solveLinearProgram(inf, clp).status, LpStatus::Infeasible);
    LinearProgram ub;
    const int u = ub.addColumn(0, kInf, 1), v = ub.addColumn(0, kInf, 1);
    ub.rows.push_back({{u, v}, {1, -1}, -kInf, 1});
    COMPARE(solveLinearProgram(ub, clp).status, LpStatus::Unbounded);
}

// A set cancel flag stops Clp at its first iteration; a budget of half its pivots ends it as
// "iteration limit".
MAXLOAD_TEST(clpCancelAndBudget) {
    const LinearProgram lp = denseRandomLp(400);
    LpOptions clp;
    clp.method = LpMethod::Clp;
    const LpSolution full = solveLinearProgram(lp, clp);
    VERIFY2(full.ok(), full.message.c_str());
    const LpSolution ref = solveLinearProgram(lp);
    VERIFY(std::fabs(full.objective - ref.objective) < 1e-9 * std::fabs(ref.objective));
    std::atomic<bool> cancel{true};
    COMPARE(solveLinearProgram(lp, clp, &cancel).status, LpStatus::Cancelled);
    clp.pivotsPerRowAndColumn = 0.5 * static_cast<double>(full.iterations) / 800;
    clp.pivotsPerNonZero = 0;
    const LpSolution cut = solveLinearProgram(lp, clp);
    COMPARE(cut.status, LpStatus::IterationLimit);
    INFOF("Clp: %lld iterations to the optimum (lp_solve %lld pivots), %.4f s against %.4f s",
          full.iterations, ref.iterations, full.seconds, ref.seconds);
}

// The ILP's own LPs (the sparse form about the initial trajectory, with the elastic slacks):
// Clp's optimum is lp_solve's (tight) to 1e-9 relative, its m_L too.
namespace {
struct ClpEqualsSimplexRow {
    std::string scene;
    int points;
    double radius;
};
} // namespace

MAXLOAD_DATA_TEST(clpEqualsSimplex, ClpEqualsSimplexRow,
                  {{"paper, m = 50, r = 0.2", {"puma_tracked_paper.json", 50, 0.2}},
                   {"defaults, m = 50, r = 1", {"puma_tracked.json", 50, 1.0}},
                   {"defaults, m = 120, r = 0.5", {"puma_tracked.json", 120, 0.5}}}) {
    Scenario sc = loadScenarioFile(scenePath(row.scene)).scenario;
    sc.task.points = row.points;
    IlpSolver solver(sc);
    const LinearizedProblem p = solver.firstLinearization(row.radius, true);
    const auto [a, b] = simplexAnd(p, LpMethod::Clp);
    VERIFY2(a.lp.ok(), a.lp.message.c_str());
    VERIFY2(b.lp.ok(), b.lp.message.c_str());
    const double scale = std::max(1.0, std::fabs(a.lp.objective));
    VERIFY2(std::fabs(a.lp.objective - b.lp.objective) < 1e-9 * scale,
            argf("objective lp_solve %1, Clp %2", a.lp.objective, b.lp.objective));
    VERIFY(std::fabs(a.m - b.m) < 1e-7 * a.m);
    VERIFY(a.m > p.mLower + 0.1);
    INFOF("m_L = %.10f kg (lp_solve, %lld pivots, %.4f s) vs %.10f kg (Clp, %lld, %.4f s)", a.m,
          a.lp.iterations, a.lp.seconds, b.m, b.lp.iterations, b.lp.seconds);
}

// The LP certificate on an LP whose optimum and duals are known: max x + y,
// x + 2y <= 4, 3x + y <= 6, x, y >= 0 at x = (1.6, 1.2), y = (0.4, 0.2). The exact pair passes
// with residuals and gap at rounding; each kind of defect shows in its own figure.
MAXLOAD_TEST(certificateOfKnownOptimum) {
    LinearProgram lp;
    const int x = lp.addColumn(0, kInf, 1), y = lp.addColumn(0, kInf, 1);
    lp.rows.push_back({{x, y}, {1, 2}, -kInf, 4});
    lp.rows.push_back({{x, y}, {3, 1}, -kInf, 6});
    LpCertificate c = certifyOptimum(lp, {1.6, 1.2}, {0.4, 0.2});
    VERIFY(c.computed && c.passed);
    VERIFY(c.primalResidual < 1e-15 && c.dualResidual == 0.0 && std::fabs(c.gap) < 1e-15);
    // a suboptimal vertex (0, 2) with its basis's duals (0.5, 0): x's reduced cost 0.5 points
    // where x has no bound of its own, but 3x + y <= 6 implies x <= 2: a gap of 0.5 (2 - 0)
    // relative to 2, which bounds the true shortfall 0.8
    c = certifyOptimum(lp, {0.0, 2.0}, {0.5, 0.0});
    VERIFY(!c.passed && c.dualResidual == 0.0);
    VERIFY2(std::fabs(c.gap - 0.5) < 1e-12, str(c.gap));
    // a feasible suboptimal point (1, 1) with the optimal duals: the gap is the objective's
    // shortfall 2.8 - 2, relative to |c'x| = 2
    c = certifyOptimum(lp, {1.0, 1.0}, {0.4, 0.2});
    VERIFY(!c.passed && c.primalResidual == 0.0 && c.dualResidual == 0.0);
    VERIFY2(std::fabs(c.gap - 0.4) < 1e-12, str(c.gap));
    // an infeasible point: row 1 over by 0.1 of 1 + 6
    c = certifyOptimum(lp, {1.6 + 0.1 / 3.0, 1.2}, {0.4, 0.2});
    VERIFY(!c.passed);
    VERIFY(std::fabs(c.primalResidual - 0.1 / 7.0) < 1e-12);
    // a dual of the wrong sign for a <= row (maximize: must be >= 0) is dropped, not trusted:
    // with y = (0, 0.2) the reduced costs (0.4, 0.8) meet the implied x <= 2, y <= 2: gap
    // 0.4 (2 - 1.6) + 0.8 (2 - 1.2) = 0.8, relative to 2.8
    c = certifyOptimum(lp, {1.6, 1.2}, {-0.4, 0.2});
    VERIFY(!c.passed && c.dualResidual == 0.0);
    VERIFY2(std::fabs(c.gap - 0.8 / 2.8) < 1e-12, str(c.gap));
    // x free: duals (0.36, 0.28) leave x a reduced cost of -0.2, pointing down, where neither
    // x nor its rows (both <= rows) give a bound: dual infeasible by 0.2 / (1 + max |c|)
    LinearProgram fr = lp;
    fr.columnLower[0] = -kInf;
    c = certifyOptimum(fr, {1.6, 1.2}, {0.36, 0.28});
    VERIFY(!c.passed);
    VERIFY2(std::fabs(c.dualResidual - 0.2 / 2.0) < 1e-12, str(c.dualResidual));
    // no duals: no certificate
    VERIFY(!certifyOptimum(lp, {1.6, 1.2}, {}).computed);
}

// The interior point's duals mapped back through its shift, step unit, Ruiz scaling, fixed
// columns and range rows: its answer carries a passed certificate and duals equal to Clp's
// where the optimum is non-degenerate; on the ILP's first LP at m = 50 (paper scene) both
// certificates pass and the objectives agree to 1e-8.
namespace {
struct InteriorPointDualsCertifiedRow {
    int which;
};
} // namespace

MAXLOAD_DATA_TEST(interiorPointDualsCertified, InteriorPointDualsCertifiedRow,
                  {{"two inequalities, maximize", {0}},
                   {"reference point far away, step unit 1e-3", {1}},
                   {"the ILP's first LP", {2}}}) {
    LinearProgram lp;
    if (row.which < 2) {
        const int x = lp.addColumn(0, kInf, 1), y = lp.addColumn(0, kInf, 1);
        const int f = lp.addColumn(2, 2, 5); // fixed: out of A, back in the answer
        lp.rows.push_back({{x, y, f}, {1, 2, 1}, -kInf, 6});
        lp.rows.push_back({{x, y}, {3, 1}, -1, 6}); // a range row
        if (row.which == 1) lp.reference = {1e3, -2e3, 2}, lp.referenceStep = 1e-3;
    } else {
        Scenario sc = paperScenario();
        IlpSolver solver(sc);
        LinearizedProblem p = solver.firstLinearization(0.2, false);
        LinearizedSolution s = solveSparseForm(p, {}); // builds the LP; lp_solve gives no duals
        VERIFY(s.lp.ok());
        VERIFY(!s.lp.certificate.computed);
        LpOptions ipm, clp;
        ipm.method = LpMethod::InteriorPoint, clp.method = LpMethod::Clp;
        const LinearizedSolution a = solveSparseForm(p, ipm), b = solveSparseForm(p, clp);
        VERIFY2(a.lp.ok() && b.lp.ok(), (a.lp.message + b.lp.message).c_str());
        VERIFY(a.lp.certificate.passed && b.lp.certificate.passed);
        VERIFY(std::fabs(a.lp.objective - b.lp.objective) <= 1e-8 * std::fabs(b.lp.objective));
        INFOF("first LP: interior point %s; Clp %s", a.lp.certificate.describe().c_str(),
              b.lp.certificate.describe().c_str());
        return;
    }
    LpOptions ipm, clp;
    ipm.method = LpMethod::InteriorPoint, clp.method = LpMethod::Clp;
    const LpSolution a = solveLinearProgram(lp, ipm), b = solveLinearProgram(lp, clp);
    VERIFY2(a.ok() && b.ok(), (a.message + b.message).c_str());
    VERIFY(a.certificate.passed && b.certificate.passed);
    COMPARE(a.rowDuals.size(), b.rowDuals.size());
    for (size_t i = 0; i < a.rowDuals.size(); ++i)
        VERIFY2(std::fabs(a.rowDuals[i] - b.rowDuals[i]) < 1e-6,

                argf("row %1: %2 against %3", i, a.rowDuals[i], b.rowDuals[i]));
    for (size_t j = 0; j < a.reducedCosts.size(); ++j)
        VERIFY(std::fabs(a.reducedCosts[j] - b.reducedCosts[j]) < 1e-6);
}

// The fallback's crossover: Clp started from the basis the interior point's answer identifies
// (LpOptions::crossoverFrom) ends at the optimum Clp finds from scratch, certified, in fewer
// pivots, on the ILP's first LP (paper scene, m = 50) and on its tight-tolerance (polish) variant;
// from a poor answer it still ends there.
MAXLOAD_TEST(clpCrossoverFromInteriorPoint) {
    Scenario sc = paperScenario();
    IlpSolver solver(sc);
    const LinearizedProblem p = solver.firstLinearization(0.2, false);
    for (bool tight : {true, false}) {
        LpOptions ipm, clp;
        ipm.method = LpMethod::InteriorPoint, clp.method = LpMethod::Clp;
        ipm.tight = clp.tight = tight;
        const LinearizedSolution a = solveSparseForm(p, ipm), cold = solveSparseForm(p, clp);
        VERIFY2(a.lp.ok() && cold.lp.ok(), (a.lp.message + cold.lp.message).c_str());
        clp.crossoverFrom = &a.lp;
        const LinearizedSolution warm = solveSparseForm(p, clp);
        VERIFY2(warm.lp.ok(), warm.lp.message.c_str());
        VERIFY(warm.lp.certificate.passed);
        VERIFY(std::fabs(warm.lp.objective - cold.lp.objective) <=
               1e-9 * std::max(1.0, std::fabs(cold.lp.objective)));
        VERIFY2(warm.lp.iterations < cold.lp.iterations,
                argf("%1 pivots from the interior point, %2 from scratch", warm.lp.iterations,
                     cold.lp.iterations));
        INFOF("tight %d: crossover %lld pivots, from scratch %lld", tight, warm.lp.iterations,
              cold.lp.iterations);
    }
    // From a poor answer (another LP's: the trust radius 0.2 against 1.5, or its duals lost)
    // the crossover still ends at the optimum, by the values pass or from scratch.
    const LinearizedProblem wide = solver.firstLinearization(1.5, false);
    LpOptions ipm, clp;
    ipm.method = LpMethod::InteriorPoint, clp.method = LpMethod::Clp;
    const LinearizedSolution other = solveSparseForm(p, ipm), cold = solveSparseForm(wide, clp);
    VERIFY2(other.lp.ok() && cold.lp.ok(), (other.lp.message + cold.lp.message).c_str());
    LpSolution noDuals = other.lp;
    std::fill(noDuals.rowDuals.begin(), noDuals.rowDuals.end(), 0.0);
    const LpSolution* poor[] = {&other.lp, &noDuals};
    for (const LpSolution* from : poor) {
        clp.crossoverFrom = from;
        const LinearizedSolution c = solveSparseForm(wide, clp);
        VERIFY2(c.lp.ok() && c.lp.certificate.passed, c.lp.message.c_str());
        VERIFY(std::fabs(c.lp.objective - cold.lp.objective) <=
               1e-9 * std::max(1.0, std::fabs(cold.lp.objective)));
        INFOF("from a poor answer: %lld pivots, from scratch %lld", c.lp.iterations,
              cold.lp.iterations);
    }
}

// The ILP's next LP from the previous one's basis (LpOptions::startBasis): the same LP from its
// own optimal basis takes no pivot; an LP of the same shape with other bounds (another trust
// radius) reaches the optimum of a cold solve, certified, in fewer pivots.
MAXLOAD_TEST(clpWarmStartFromPreviousBasis) {
    Scenario sc = paperScenario();
    IlpSolver solver(sc);
    const LinearizedProblem first = solver.firstLinearization(0.2, false);
    const LinearizedProblem next = solver.firstLinearization(0.3, false);
    LpOptions clp;
    clp.method = LpMethod::Clp;
    const LinearizedSolution a = solveSparseForm(first, clp);
    VERIFY2(a.lp.ok(), a.lp.message.c_str());
    COMPARE(a.lp.basis.size(), static_cast<size_t>(a.cols + a.rows));
    const LinearizedSolution cold = solveSparseForm(next, clp);
    VERIFY2(cold.lp.ok(), cold.lp.message.c_str());
    clp.startBasis = &a.lp.basis;
    const LinearizedSolution again = solveSparseForm(first, clp), warm = solveSparseForm(next, clp);
    VERIFY2(again.lp.ok() && warm.lp.ok(), (again.lp.message + warm.lp.message).c_str());
    COMPARE(again.lp.iterations, 0LL);
    VERIFY(warm.lp.certificate.passed);
    VERIFY(std::fabs(warm.lp.objective - cold.lp.objective) <=
           1e-9 * std::max(1.0, std::fabs(cold.lp.objective)));
    VERIFY2(warm.lp.iterations < cold.lp.iterations,

            argf("%1 pivots warm, %2 cold", warm.lp.iterations, cold.lp.iterations));
    INFOF("next LP: %lld pivots from the previous basis, %lld from scratch", warm.lp.iterations,
          cold.lp.iterations);
    // a basis of another shape is not used: the solve is the cold one
    std::vector<unsigned char> wrong(a.lp.basis.begin(), a.lp.basis.end() - 1);
    clp.startBasis = &wrong;
    const LinearizedSolution other = solveSparseForm(next, clp);
    COMPARE(other.lp.iterations, cold.lp.iterations);
}

// The interior point's LDL' with its symbolic work done once: bit-identical to Eigen's
// simplicial LDL' (the same arithmetic in the same order) on random quasi-definite matrices
// of the Newton systems' kind, refactorized with new values on the same pattern, and its
// solution within 1e-12 of a dense one.
MAXLOAD_TEST(staticLdltMatchesEigen) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    using SpMat = StaticLdlt::SpMat;
    for (int trial = 0; trial < 20; ++trial) {
        const int n = 30 + 7 * trial, m = 20 + 5 * trial, N = n + m;
        // [-D A'; A delta] with a block-banded A and a dense column (m_L's)
        std::vector<Eigen::Triplet<double>> t;
        for (int i = 0; i < m; ++i) {
            for (int k = 0; k < 4; ++k) t.emplace_back(i, (i * n / m + k) % n, u(rng));
            t.emplace_back(i, n - 1, u(rng));
        }
        SpMat A(m, n);
        A.setFromTriplets(t.begin(), t.end());
        SpMat K(N, N);
        std::vector<Eigen::Triplet<double>> k;
        for (int round = 0; round < 2; ++round) { // the pattern analysed once, two value sets
            k.clear();
            for (int j = 0; j < n; ++j) k.emplace_back(j, j, -(0.1 + std::abs(u(rng)) * 10));
            for (int i = 0; i < m; ++i) k.emplace_back(n + i, n + i, 1e-8);
            for (int c = 0; c < A.outerSize(); ++c)
                for (SpMat::InnerIterator it(A, c); it; ++it)
                    k.emplace_back(c, n + static_cast<int>(it.row()), it.value() * (1 + round));
            K.setFromTriplets(k.begin(), k.end()); // the upper triangle
            static std::optional<StaticLdlt> ours;
            if (round == 0) ours.emplace(K);
            VERIFY(ours->factorize(K));
            Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::NaturalOrdering<int>> eigen(K);
            VERIFY(eigen.info() == Eigen::Success);
            COMPARE(ours->factorNonZeros(),
                    static_cast<int>(eigen.matrixL().nestedExpression().nonZeros()));
            Eigen::VectorXd b(N);
            for (int i = 0; i < N; ++i) b(i) = u(rng);
            Eigen::VectorXd x = b;
            ours->solveInPlace(x);
            const Eigen::VectorXd xe = eigen.solve(b);
            for (int i = 0; i < N; ++i)
                VERIFY2(x(i) == xe(i),
                        str("trial ", trial, " entry ", i, ": ", x(i), " vs ", xe(i)));
            const Eigen::MatrixXd dense = Eigen::MatrixXd(K).selfadjointView<Eigen::Upper>();
            const Eigen::VectorXd xd = dense.lu().solve(b);
            VERIFY2((x - xd).norm() <= 1e-12 * (1 + xd.norm()), str((x - xd).norm()));
        }
    }
    // a zero pivot is reported, as Eigen's
    SpMat Z(2, 2);
    Z.insert(0, 0) = 0.0, Z.insert(0, 1) = 1.0, Z.insert(1, 1) = 1.0;
    Z.makeCompressed();
    StaticLdlt z(Z);
    VERIFY(!z.factorize(Z));
}

// The quasi-definite factorization's pivots: one of the wrong sign (or zero) no larger than the
// regularization is rounding's and takes the regularization of its sign; one of the right sign,
// or of the wrong sign and larger, is kept; a pivot that is not finite is reported (-1).
namespace {
struct QuasiDefinitePivotRow {
    double corner;     ///< K(1, 1) of [[1, 1], [1, corner]]: the pivot corner - 1
    signed char sign;  ///< the second pivot's expected sign
    int replaced;      ///< pivots replaced, -1: not finite
    double pivotAfter; ///< the second pivot kept, as seen through the solve
};
} // namespace
MAXLOAD_DATA_TEST(quasiDefinitePivots, QuasiDefinitePivotRow,
                  {{"zero, negative expected", {1.0, -1, 1, -1e-10}},
                   {"zero, positive expected", {1.0, +1, 1, 1e-10}},
                   {"tiny, wrong sign", {1.0 + 1e-12, -1, 1, -1e-10}},
                   {"tiny, right sign", {1.0 + 1e-12, +1, 0, 1e-12}},
                   {"large, wrong sign", {3.0, -1, 0, 2.0}},
                   {"not finite", {std::nan(""), +1, -1, 0.0}}}) {
    using SpMat = StaticLdlt::SpMat;
    SpMat K(2, 2);
    K.insert(0, 0) = 1.0, K.insert(0, 1) = 1.0, K.insert(1, 1) = row.corner;
    K.makeCompressed();
    StaticLdlt ldlt(K);
    const double delta = 1e-10;
    const int replaced = ldlt.factorizeQuasiDefinite(K, {+1, row.sign}, delta);
    COMPARE(replaced, row.replaced);
    if (replaced < 0) return;
    // K^-1 e_2 = [-1; 1] / d_2 for the pivots (1, d_2): the pivot the factor kept
    Eigen::VectorXd e = Eigen::VectorXd::Unit(2, 1);
    ldlt.solveInPlace(e);
    const double d2 = 1.0 / e(1);
    // (1 + 1e-12 - 1 is 1.00009e-12 in doubles)
    VERIFY2(std::abs(d2 - row.pivotAfter) <= 1e-4 * std::abs(row.pivotAfter), str(d2));
    COMPARE(e(0), -e(1));
}

MAXLOAD_TEST_MAIN("TstLp")
