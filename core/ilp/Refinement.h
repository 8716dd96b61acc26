#pragma once
// The ILP's last, named step (solver.refine = "ipopt"): from the ILP's polished optimum, an
// interior-point NLP solver with second-order information (COIN-OR Ipopt; a limited-memory
// quasi-Newton Hessian, the NLP's exact first derivatives from the LP's own linearization)
// solves the same transcription with the same constraint families (ilp/TranscribedNlp.h)
// to a KKT point of the stated objective. The ILP creeps along the ridge of the optimum with
// steps the trust region bounds; Newton's method on the KKT conditions does not.

#include "constraints/ConstraintFamily.h"
#include "model/Scenario.h"

#include <atomic>
#include <string>
#include <vector>

namespace maxload {

class TranscribedNlp;

struct Refinement {
    bool ran = false;
    /// Ipopt ended at a KKT point within its tolerances (its own test; the caller checks the
    /// result's KKT residual and constraints again)
    bool converged = false;
    std::string status; ///< Ipopt's return status in words
    int iterations = 0;
    double seconds = 0.0;
    double objectiveStart = 0.0, objectiveEnd = 0.0; ///< the stated objective, kg
    Iterate z;                                       ///< the refined iterate
    std::vector<double> lambda;   ///< the rows' multipliers (ilp/Optimality.h's convention)
    double droppedJacobian = 0.0; ///< largest Jacobian entry outside the pattern (0: none)
};

/// Multipliers to start from (ilp/Optimality.h's convention): the rows' and the columns'
/// (d = zu - zl, the LP's reduced costs in its maximizing sense), e.g. the LP's about the start.
struct Multipliers {
    std::vector<double> rows, columns;
    bool empty() const { return rows.empty(); }
};

/// Ipopt on `nlp` (built at `start`) from `start`, warm from `guess` where
/// given. Polls `cancel` at every iteration; a cancel ends it with status "cancelled".
Refinement refineWithIpopt(const TranscribedNlp& nlp, const Iterate& start,
                           const Multipliers& guess, const SolverSettings& s,
                           const std::atomic<bool>* cancel);

} // namespace maxload
