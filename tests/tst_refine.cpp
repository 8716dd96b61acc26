// A certified optimum: the refinement (Ipopt on the transcribed NLP) reaches one KKT point from
// every start and LP backend; the KKT residual tells an unfinished ILP from a local optimum;
// the sensitivities of the multipliers against finite differences of re-solves; the what-if
// re-solve warm from the optimum.

#include "CoreTest.h"
#include "TestSupport.h"

#include "ilp/IlpSolver.h"
#include "sensitivity/Sensitivity.h"
#include "sensitivity/WhatIf.h"
#include "support/Format.h"
#include "support/Parallel.h"

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace maxload;
using namespace maxload::test;

namespace {
SceneDocument document(const std::string& file) {
    return readSceneDocument(scenePath(file));
}

/// The scene of `file` solved with the refinement and `sets` applied.
IlpResult refinedSolve(const SceneDocument& sd,
                       const std::vector<std::pair<std::string, std::string>>& sets) {
    LoadedScenario ls = changedScenario(sd, sets); // (solver.refine = ipopt)
    ls.scenario.solver.threads = 1;                // the tests run their solves two at a time
    return IlpSolver(ls.scenario).solve();
}

std::string value(double v) {
    return numberText(v, 17);
}

/// Every start (initial radius) and LP backend on one scene: one m_L, a certified KKT point.
void oneKktPoint(const std::string& file, const std::vector<std::pair<std::string, double>>& runs) {
    const SceneDocument sd = document(file);
    std::vector<IlpResult> results(runs.size());
    parallelRanges(static_cast<int>(runs.size()), 2, [&](int from, int to) {
        for (int k = from; k < to; ++k)
            results[size_t(k)] =
                refinedSolve(sd, {{"solver.lp_method", runs[size_t(k)].first},
                                  {"solver.initial_radius", value(runs[size_t(k)].second)},
                                  // lp_solve's scenes default to no smoothing: the same problem
                                  {"solver.torque_rate_weight", "0.001"}});
    });
    double lo = kInf, hi = -kInf;
    for (size_t k = 0; k < runs.size(); ++k) {
        const IlpResult& r = results[k];
        INFOF("%s from r = %g: m_L %.12f, KKT residual %.3g, %d LPs + %d Ipopt iterations",
              runs[k].first.c_str(), runs[k].second, r.loadMass, r.optimality.kkt.residual(),
              r.lpSolves, r.optimality.refineIterations);
        VERIFY(r.status == IlpStatus::Converged);
        VERIFY2(r.optimality.refined, r.optimality.note);
        VERIFY(r.optimality.certified);
        VERIFY(r.optimality.kkt.residual() <= 1e-8);
        lo = std::min(lo, r.loadMass), hi = std::max(hi, r.loadMass);
    }
    INFOF("spread of m_L: %.3g relative", (hi - lo) / hi);
    VERIFY((hi - lo) / hi <= 1e-6);
}
} // namespace

MAXLOAD_TEST(refinementReachesOneKktPointOnTheDefaultScene) {
    oneKktPoint("puma_tracked.json", {{"interior-point", 0.05},
                                      {"interior-point", 0.2},
                                      {"interior-point", 0.4},
                                      {"clp", 0.05},
                                      {"clp", 0.2},
                                      {"clp", 0.4},
                                      {"simplex", 0.05},
                                      {"simplex", 0.2},
                                      {"simplex", 0.4}});
}

// From r = 0.05 the ILP itself does not converge on Clp or lp_solve there (its initial path
// runs through the crate and the trust radius collapses before it is out): no optimum to
// refine, so those two starts are not among these.
MAXLOAD_TEST(refinementReachesOneKktPointOnTheObstacleScene) {
    oneKktPoint("puma_tracked_obstacle.json", {{"interior-point", 0.05},
                                               {"interior-point", 0.2},
                                               {"interior-point", 0.4},
                                               {"clp", 0.4},
                                               {"simplex", 0.4}});
}

// The ILP alone ends where its last LP still wants to move: the trust region holds it, and the
// KKT residual with that LP's multipliers says so. The refined point is stationary; its
// multipliers off by 1 % are not (the residual can fail).
MAXLOAD_TEST(kktResidualTellsAnUnfinishedIlpFromAnOptimum) {
    Scenario sc = defaultScenario();
    const IlpResult ilp = IlpSolver(sc).solve();
    const OptimalityReport& o = ilp.optimality;
    INFOF("ILP alone: KKT residual %.3g (stationarity %.3g at %s), trust region %s",
          o.kkt.residual(), o.kkt.stationarity, o.kkt.worstColumn.c_str(),
          o.trustRegionActive ? "active" : "not");
    VERIFY(o.computed && !o.refined);
    VERIFY(!o.certified && o.trustRegionActive);
    VERIFY(o.kkt.stationarity > 1e-4);
    sc.solver.refine = RefineMethod::Ipopt;
    // in a folder with an ipopt.opt that would stop Ipopt at once: MaxLoad reads no such file
    IlpResult refined;
    {
        TemporaryDir dir;
        std::ofstream(dir.filePath("ipopt.opt")) << "max_iter 0\n";
        struct InFolder { // (back where it was whatever the solve does)
            std::filesystem::path was = std::filesystem::current_path();
            explicit InFolder(const std::string& p) { std::filesystem::current_path(p); }
            ~InFolder() { std::filesystem::current_path(was); }
        } in(dir.path());
        refined = IlpSolver(sc).solve();
    }
    VERIFY(refined.optimality.certified);
    // the stated objective did not fall, and the load rose
    VERIFY(refined.optimality.objective >= o.objective);
    VERIFY(refined.loadMass > ilp.loadMass);
    INFOF("refined: m_L %+.3g kg, objective %+.3g kg", refined.loadMass - ilp.loadMass,
          refined.optimality.objective - o.objective);
    // the paper's method file keeps the paper's ILP alone
    const Scenario paper = paperScenario();
    VERIFY(paper.solver.refine == RefineMethod::None);
}

// Each sensitivity against the central difference of refined re-solves at +-1 % of the
// parameter: within 5 %, or 0.002 kg over the change, whichever is larger (the FD is of m_L, the
// sensitivity of the objective; their difference, the smoothing's, is inside that).
static void sensitivitiesAgainstDifferences(const std::string& file, int expected) {
    const SceneDocument sd = document(file);
    LoadedScenario ls = changedScenario(sd, {});
    const IlpResult r = IlpSolver(ls.scenario).solve();
    VERIFY(r.optimality.certified);
    const SensitivityReport s = sensitivities(sd, ls.scenario, r);
    VERIFY2(s.computed, s.why);
    std::vector<const Sensitivity*> items;
    for (const Sensitivity& x : s.items)
        if (!x.degenerate && x.value != 0.0) items.push_back(&x);
    COMPARE(static_cast<int>(items.size()), expected);
    std::vector<double> up(items.size()), down(items.size());
    parallelRanges(static_cast<int>(2 * items.size()), 2, [&](int from, int to) {
        for (int k = from; k < to; ++k) {
            const Sensitivity& x = *items[size_t(k / 2)];
            const double v = x.value * (k % 2 ? 0.99 : 1.01);
            (k % 2 ? down : up)[size_t(k / 2)] =
                refinedSolve(sd, {{x.parameter, value(v)}}).loadMass;
        }
    });
    for (size_t k = 0; k < items.size(); ++k) {
        const Sensitivity& x = *items[k];
        const double h = 0.01 * x.value;
        const double fd = (up[k] - down[k]) / (2 * h);
        const double tol = std::max(0.05 * std::abs(fd), 0.002 / std::abs(h));
        INFOF("%-30s %+.6g kg per %s, finite difference %+.6g (off by %.3g, allowed %.3g)",
              x.parameter.c_str(), x.derivative, x.unit.c_str(), fd, std::abs(x.derivative - fd),
              tol);
        VERIFY(std::abs(x.derivative - fd) <= tol);
    }
}

MAXLOAD_TEST(sensitivitiesAgainstFiniteDifferencesDefaultScene) {
    // K1, K2 of theta0, theta1, x_b; T; the reserve
    sensitivitiesAgainstDifferences("puma_tracked.json", 8);
}

MAXLOAD_TEST(sensitivitiesAgainstFiniteDifferencesObstacleScene) {
    // and the clearance d_min
    sensitivitiesAgainstDifferences("puma_tracked_obstacle.json", 9);
}

// A zero end tolerance fixes e = 0, and both rows -e <= X(m) - X_f <= e hold: their gradients
// are the same row, the multipliers of the pair are not unique, and the tolerance's price
// moves along that dependence: degenerate, said so, no number.
MAXLOAD_TEST(degenerateSensitivityIsReportedAsSuch) {
    const SceneDocument sd = document("puma_tracked.json");
    LoadedScenario ls = changedScenario(sd, {});
    const IlpResult r = IlpSolver(ls.scenario).solve();
    const SensitivityReport s = sensitivities(sd, ls.scenario, r);
    VERIFY(s.computed);
    VERIFY2(s.dependentDirections >= 6, argf("%1 dependent directions", s.dependentDirections));
    bool found = false;
    for (const Sensitivity& x : s.items)
        if (x.parameter == "task.end_tolerance.position") {
            found = true;
            VERIFY(x.degenerate && std::isnan(x.derivative));
        } else {
            VERIFY2(!x.degenerate, x.parameter);
        }
    VERIFY(found);
    // and a point that is not certified gets no numbers at all
    Scenario plain = ls.scenario;
    plain.solver.refine = RefineMethod::None;
    const IlpResult ilp = IlpSolver(plain).solve();
    const SensitivityReport none = sensitivities(sd, plain, ilp);
    VERIFY(!none.computed && contains(none.why, "not certified"));
}

// The what-if re-solve warm from the optimum: fewer LPs than cold, the same optimum, and near
// the first-order prediction.
MAXLOAD_TEST(whatIfWarmNeedsFewerLpsThanCold) {
    const SceneDocument sd = document("puma_tracked.json");
    LoadedScenario ls = changedScenario(sd, {});
    const IlpResult base = IlpSolver(ls.scenario).solve();
    const SensitivityReport s = sensitivities(sd, ls.scenario, base);
    const std::vector<std::pair<std::string, std::string>> change{
        {"joints.theta1.motor.K1", "30.3"}};
    const WhatIfOutcome w = whatIf(sd, ls.scenario, base, s, change);
    LoadedScenario changed = changedScenario(sd, change);
    const IlpResult cold = IlpSolver(changed.scenario).solve();
    INFOF("base %.9f, predicted objective %.9f, warm %.9f (%d LPs), cold %.9f (%d LPs)",
          base.optimality.objective, w.predicted, w.result.optimality.objective, w.result.lpSolves,
          cold.optimality.objective, cold.lpSolves);
    VERIFY(w.result.status == IlpStatus::Converged && w.result.optimality.certified);
    VERIFY(w.result.lpSolves < cold.lpSolves);
    VERIFY(std::abs(w.result.loadMass - cold.loadMass) <= 1e-6 * cold.loadMass);
    // +1 % of K1: the prediction's error is second order, well inside 10 % of the change
    const double change1 = w.result.optimality.objective - base.optimality.objective;
    VERIFY(std::abs(w.predicted - w.result.optimality.objective) <= 0.1 * std::abs(change1));
}

MAXLOAD_TEST_MAIN("TstRefine")
