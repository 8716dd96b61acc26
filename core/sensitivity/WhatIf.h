#pragma once
// What if a parameter changed: the scene re-solved with the change, warm from the optimum
// before it (IlpSolver::setWarmStart), beside the first-order prediction of the sensitivities
// (sensitivity/Sensitivity.h). Both solves end with the refinement, so that the two loads are KKT
// points of their problems and the prediction has multipliers to come from.

#include "ilp/IlpSolver.h"
#include "scene/SceneLoader.h"
#include "sensitivity/Sensitivity.h"

#include <atomic>
#include <string>
#include <utility>
#include <vector>

namespace maxload {

struct WhatIfChange {
    std::string parameter; ///< dotted path
    std::string text;      ///< the value as given
    double before = 0.0, after = 0.0;
};

struct WhatIfOutcome {
    std::vector<WhatIfChange> changes;
    /// the first-order prediction of the objective: base + sum of derivative x change (NaN:
    /// a parameter without a sensitivity: degenerate, not certified, or not one of them)
    double predicted = 0.0;
    std::string predictionNote; ///< why there is none, where there is none
    IlpResult result;           ///< the warm re-solve
    double seconds = 0.0;
};

/// The scenario of sd with `sets` applied (dotted path, value), or ScenarioError.
LoadedScenario changedScenario(const SceneDocument& sd,
                               const std::vector<std::pair<std::string, std::string>>& sets);

/// The value at a dotted path of a scenario, where it is one the sensitivities know (NaN else).
double parameterValue(const Scenario& sc, const std::string& path);

/// Re-solve sd with `sets` from `base` (of sd's scenario `sc`), whose sensitivities are `sens`.
WhatIfOutcome whatIf(const SceneDocument& sd, const Scenario& sc, const IlpResult& base,
                     const SensitivityReport& sens,
                     const std::vector<std::pair<std::string, std::string>>& sets,
                     const IlpProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

} // namespace maxload
