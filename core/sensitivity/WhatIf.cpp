#include "sensitivity/WhatIf.h"

#include "support/Format.h"

#include <chrono>
#include <cmath>

namespace maxload {

LoadedScenario changedScenario(const SceneDocument& sd,
                               const std::vector<std::pair<std::string, std::string>>& sets) {
    SceneDocument changed = sd;
    for (const auto& [path, value] : sets) applyOverride(changed.doc, path, value);
    LoadedScenario ls = scenarioFromDocument(changed);
    ls.scenario.solver.refine = RefineMethod::Ipopt;
    return ls;
}

double parameterValue(const Scenario& sc, const std::string& path) {
    const RobotModel& model = sc.model;
    for (const Joint& j : model.joints()) {
        const std::string base = "joints." + j.name + ".";
        if (path == base + "motor.K1") return j.motor.K1;
        if (path == base + "motor.K2") return j.motor.K2;
        if (path == base + "limits.lower") return j.lower;
        if (path == base + "limits.upper") return j.upper;
    }
    if (path == "task.duration") return sc.task.duration;
    if (path == "task.torque_reserve") return sc.task.torqueReserve;
    if (path == "geometry.clearance") return sc.geometry.clearance;
    if (path == "task.end_tolerance.position") return sc.task.endTolerancePosition;
    return std::nan("");
}

WhatIfOutcome whatIf(const SceneDocument& sd, const Scenario& sc, const IlpResult& base,
                     const SensitivityReport& sens,
                     const std::vector<std::pair<std::string, std::string>>& sets,
                     const IlpProgress& progress, const std::atomic<bool>* cancel) {
    const auto t0 = std::chrono::steady_clock::now();
    WhatIfOutcome out;
    const LoadedScenario ls = changedScenario(sd, sets);
    out.predicted = base.optimality.computed ? base.optimality.objective : std::nan("");
    for (const auto& [path, text] : sets) {
        WhatIfChange c{path, text, parameterValue(sc, path), parameterValue(ls.scenario, path)};
        out.changes.push_back(c);
        const Sensitivity* s = nullptr;
        for (const Sensitivity& x : sens.items)
            if (x.parameter == path) s = &x;
        if (!sens.computed)
            out.predictionNote = sens.why;
        else if (!s)
            out.predictionNote = path + " has no sensitivity (not one of the parameters the "
                                        "multipliers price)";
        else if (s->degenerate)
            out.predictionNote = path + " is degenerate: the multipliers do not determine it";
        if (!s || s->degenerate || !sens.computed)
            out.predicted = std::nan("");
        else
            out.predicted += s->derivative * (c.after - c.before);
    }
    IlpSolver solver(ls.scenario);
    // the start: the optimum before the change, at the load the sensitivities predict
    const double load = std::isfinite(out.predicted) && base.optimality.computed
                            ? base.loadMass + (out.predicted - base.optimality.objective)
                            : base.loadMass;
    solver.setWarmStart(base.optimal, load);
    out.result = solver.solve(progress, cancel);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace maxload
