#pragma once
// First-order optimality (KKT) of a point of the transcribed NLP (ilp/TranscribedNlp.h)
// with given row multipliers. In the minimization form min -c.x s.t. gl <= g(x) <= gu,
// xl <= x <= xu, the Lagrangian is -c.x + lambda . g(x) - zl . (x - xl) + zu . (xu - x):
// lambda_i > 0 holds row i at its upper bound, < 0 at its lower one (the LP's row duals in
// their maximizing sense are the same numbers). The bound multipliers are not given: for the
// stationarity d = -c + J' lambda each column takes the one its bounds allow (zl = d_k where
// d_k > 0 and x_k has a finite lower bound, zu = -d_k likewise), and what no bound can take is
// the stationarity residual.

#include "ilp/TranscribedNlp.h"

#include <string>
#include <vector>

namespace maxload {

struct KktResidual {
    /// max_k |d_k| over the columns whose needed bound is infinite, kg per unit of the column
    double stationarity = 0.0;
    /// the largest violation of a row's or a column's bounds, in the row's unit
    double primal = 0.0;
    /// max over rows and columns of |multiplier| x distance to the bound it holds
    double complementarity = 0.0;
    /// a row multiplier of the sign its bounds do not allow (an infinite side), kg per unit
    double dualSign = 0.0;
    std::string worstColumn; ///< where the stationarity residual is largest ("" if 0)
    /// where the complementarity is largest: a column's name or a row's group and index
    std::string worstComplementarity;
    /// The residual the verdict is judged on: max(stationarity, dual sign, primal,
    /// complementarity).
    double residual() const;
};

/// Whether the result is a local optimum of the transcribed problem, and how it was judged.
struct OptimalityReport {
    /// false: not judged (no converged ILP optimum, the paper's method, or cancelled)
    bool computed = false;
    /// the result is the refinement's KKT point (ilp/Refinement.h), not the ILP's polished one
    bool refined = false;
    bool certified = false; ///< kkt.residual() <= IlpTunables::kktTolerance
    double tolerance = 0.0; ///< that tolerance
    /// the multipliers the residual is taken with: the refinement's, or those of the LP about
    /// the result (which, where its step ends on the trust box, leaves a stationarity residual)
    std::string multipliers;
    bool trustRegionActive = false; ///< the LP about the result ends on its trust box
    KktResidual kkt;
    double objective = 0.0;    ///< the stated objective at the result, kg
    double smoothing = 0.0;    ///< the torque-rate term in it, kg
    double endErrorCost = 0.0; ///< W . e in it, kg
    std::string refineStatus;  ///< Ipopt's end ("" if not run)
    int refineIterations = 0;
    double refineSeconds = 0.0;
    double loadBeforeRefine = 0.0; ///< m_L of the ILP's polished optimum, kg
    double objectiveBeforeRefine = 0.0;
    std::string note; ///< why the refinement's point was not taken, or other remarks
    /// The result's columns in the NLP and the rows' multipliers (for the sensitivities)
    std::vector<double> x, lambda;
};

KktResidual kktResidual(const TranscribedNlp& nlp, const double* x,
                        const TranscribedNlp::Evaluation& ev, const std::vector<double>& lambda);

} // namespace maxload
