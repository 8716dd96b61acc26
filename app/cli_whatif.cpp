// maxload-cli whatif: the scene solved and certified, the change re-solved warm from its
// optimum, the new load beside the sensitivities' first-order prediction (sensitivity/WhatIf.h).

#include "cli_batch.h"

#include "report/ResultReport.h"
#include "sensitivity/WhatIf.h"
#include "support/SceneError.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

namespace maxload::cli {

namespace {
/// One solve's line: load, objective, LP count, refinement and time.
void printSolve(const char* what, const IlpResult& r) {
    const OptimalityReport& o = r.optimality;
    std::printf("  %-22s m_L = %.9f kg, objective %.9f kg, %3d LPs%s, %.3f s: %s (KKT residual "
                "%.2g)\n",
                what, r.loadMass, o.computed ? o.objective : std::nan(""), r.lpSolves,
                o.refined ? " + refinement" : "", r.solveSeconds,
                r.status != IlpStatus::Converged ? ilpStatusName(r.status)
                : o.certified                    ? "certified"
                                                 : "not certified",
                o.computed ? o.kkt.residual() : std::nan(""));
}

nlohmann::ordered_json solveJson(const IlpResult& r) {
    const OptimalityReport& o = r.optimality;
    return {
        {"status", ilpStatusName(r.status)},
        {"m_load", r.loadMass},
        {"objective", o.computed ? nlohmann::ordered_json(o.objective) : nullptr},
        {"lp_solves", r.lpSolves},
        {"refined", o.refined},
        {"certified", o.certified},
        {"kkt_residual", o.computed ? nlohmann::ordered_json(o.kkt.residual()) : nullptr},
        {"stationarity", o.computed ? nlohmann::ordered_json(o.kkt.stationarity) : nullptr},
        {"complementarity", o.computed ? nlohmann::ordered_json(o.kkt.complementarity) : nullptr},
        {"worst_complementarity", o.kkt.worstComplementarity},
        {"refine_status", o.refineStatus},
        {"refine_iterations", o.refineIterations},
        {"seconds", r.solveSeconds}};
}
} // namespace

int whatIfCommand(const WhatIfArgs& args, const std::atomic<bool>& cancel) {
    SceneDocument sd;
    LoadedScenario base, changed;
    try {
        sd = readSceneDocument(args.scene);
        base = changedScenario(sd, {});
        changed = changedScenario(sd, args.sets); // refuse a bad change before any solve
    } catch (const ScenarioError& e) {
        std::cerr << "maxload-cli: " << args.scene << ": invalid scene or change\n";
        for (const auto& is : e.issues()) std::cerr << "  error: " << is.text() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "maxload-cli: " << args.scene << ": " << e.what() << "\n";
        return kExitBadInput;
    }
    base.scenario.solver.threads = changed.scenario.solver.threads = args.threads;
    const Scenario& sc = base.scenario;
    std::printf("MaxLoad %s: what if, %s\n", MAXLOAD_VERSION, sc.name.c_str());
    std::fflush(stdout);
    IlpResult r = IlpSolver(sc).solve({}, &cancel);
    printSolve("as it is:", r);
    if (r.status != IlpStatus::Converged) return kExitNotSolved;
    const SensitivityReport sens = sensitivities(sd, sc, r, &cancel);
    const WhatIfOutcome w = whatIf(sd, sc, r, sens, args.sets, {}, &cancel);
    for (const WhatIfChange& c : w.changes)
        std::printf("  change %s: %.9g -> %.9g (%+.3g %%)\n", c.parameter.c_str(), c.before,
                    c.after, 100 * (c.after / c.before - 1));
    if (std::isfinite(w.predicted))
        std::printf("  %-22s objective %.9f kg (%+.6f)\n", "predicted (1st order):", w.predicted,
                    w.predicted - r.optimality.objective);
    else
        std::printf("  predicted (1st order): none, %s\n", w.predictionNote.c_str());
    printSolve("re-solved warm:", w.result);
    std::optional<IlpResult> cold;
    if (args.cold) {
        cold = IlpSolver(changed.scenario).solve({}, &cancel);
        printSolve("re-solved cold:", *cold);
    }
    const bool ok =
        w.result.status == IlpStatus::Converged && (!cold || cold->status == IlpStatus::Converged);
    if (!args.json.empty()) {
        nlohmann::ordered_json j;
        j["scene"] = sc.name;
        j["base"] = solveJson(r);
        nlohmann::ordered_json changes = nlohmann::ordered_json::array();
        for (const WhatIfChange& c : w.changes)
            changes.push_back(
                {{"parameter", c.parameter}, {"before", c.before}, {"after", c.after}});
        j["changes"] = changes;
        j["predicted_objective"] =
            std::isfinite(w.predicted) ? nlohmann::ordered_json(w.predicted) : nullptr;
        j["prediction_note"] = w.predictionNote;
        j["warm"] = solveJson(w.result);
        j["cold"] = cold ? solveJson(*cold) : nullptr;
        try {
            writeOutput(args.json, j.dump(2) + "\n");
        } catch (const std::exception& e) {
            std::cerr << "maxload-cli: " << e.what() << "\n";
            return kExitBadInput;
        }
    }
    return ok ? kExitOk : kExitNotSolved;
}

} // namespace maxload::cli
