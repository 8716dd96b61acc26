#pragma once
// What a change of a scene parameter would buy (issue: "what would a bigger shoulder motor buy
// me?"): the derivative of the optimal stated objective (m_L less the smoothing and the end
// error's weight, kg) with respect to the parameter, from the multipliers of a certified KKT
// point (envelope theorem): d obj*/dp = dL/dp at fixed x*, lambda*, where the Lagrangian's
// dependence on p is the rows' and bounds' (ilp/Optimality.h's convention):
//   dL/dp = dc/dp . x* - sum_i lambda_i d r_i/dp + sum_k d_k d b_k/dp,
// r_i the row's value less the bound it holds, b_k the bound a column holds, d = c - J' lambda.
// The rows and bounds under p +- delta come from the same transcription built for the changed
// scene (central differences in p at fixed x*; the solution is not re-solved).
//
// Where the active constraints' gradients are dependent (LICQ fails: the multipliers are not
// unique) a parameter whose rows move along that dependence has no single derivative: it is
// reported as degenerate instead of a number. A point that is not certified gets none.

#include "ilp/IlpSolver.h"
#include "scene/SceneLoader.h"

#include <atomic>
#include <string>
#include <vector>

namespace maxload {

struct Sensitivity {
    std::string parameter; ///< the scene's dotted path (--set, whatif), e.g. joints.theta1.motor.K1
    std::string label;     ///< "theta1 stall torque K1"
    std::string unit;      ///< of the parameter: "N·m", "N·m·s/rad", "s", "share of K1", "m"
    std::string
        kind; ///< "motor", "duration", "reserve", "joint limit", "clearance", "end tolerance"
    double value = 0.0;      ///< the parameter now
    double derivative = 0.0; ///< d obj*/dp, kg per unit (NaN: degenerate)
    bool degenerate = false; ///< the multipliers do not determine it (see the header)
    /// the first-order change of the load for +1 % of the parameter, kg
    double perPercent() const { return derivative * value / 100.0; }
};

struct SensitivityReport {
    bool computed = false;
    std::string why; ///< when not computed: why not (not certified, no multipliers, ...)
    std::vector<Sensitivity> items;
    /// active constraints and the dimension of their dependence (0: LICQ holds)
    int activeRows = 0, activeBounds = 0, dependentDirections = 0;
    double seconds = 0.0;
};

/// The sensitivities of result r (of sd's scenario sc) to its motors' K1 and K2, T, the torque
/// reserve, the clearance, the end tolerances and every joint limit the result holds.
SensitivityReport sensitivities(const SceneDocument& sd, const Scenario& sc, const IlpResult& r,
                                const std::atomic<bool>* cancel = nullptr);

} // namespace maxload
