#pragma once
// The transcribed problem as one nonlinear program (NLP), in the sparse LP's columns
// (lp/LinearizedProblem.h): the ILP's LPs are its linearizations, this is what they linearize.
//
//   maximize  m_L - W . e - sum_j,i w_i |tau_i(j+1) - tau_i(j)|      (eq. 46 and the smoothing)
//   subject to the transcription's steps (eq. 13 or the trapezoidal rule) = 0,
//              every constraint family's rows (eqs. 29, 32-37, clearance, no slip, tip-over),
//              -e <= X(m) - X_f <= e, 0 <= e <= e_max (eqs. 32-33), 0 <= m_L <= max_load.
//
// No trust region and no elastic slacks: the clearance is hard, as the problem states it.
// It is evaluated by linearizing at the point itself: the sparse LP's row i about z reads
// lower_i(z) <= a_i(z) . z <= upper_i(z), where for the true constraint L_i <= c_i(z) <= U_i
// the linearization puts lower_i(z) = L_i - c_i(z) + a_i(z) . z. So
//   g_i(z) = a_i(z) . z - lower_i(z) = c_i(z) - L_i,  within [0, U_i - L_i],
// with gradient a_i(z) = dc_i/dz: the LP's own rows give the NLP's values and exact first
// derivatives. (A row without a finite lower bound is taken against its upper one.) The rows
// are every row each family can have (LinearizationPoint::everyRow), so they are the same at
// every point; the Jacobian's pattern is fixed at the first point.

#include "constraints/ConstraintFamily.h"
#include "lp/LinearizedProblem.h"

#include <vector>

namespace maxload {

class IlpWorkspace;

class TranscribedNlp {
public:
    /// The NLP of the workspace's scenario; `start` fixes X(0), the rows and the pattern.
    TranscribedNlp(const IlpWorkspace& ws, const Iterate& start);

    int variables() const { return static_cast<int>(cost_.size()); }
    int constraints() const { return static_cast<int>(gLower_.size()); }
    /// Objective coefficients (maximized; the objective is linear in the columns).
    const std::vector<double>& cost() const { return cost_; }
    const std::vector<double>& columnLower() const { return xLower_; }
    const std::vector<double>& columnUpper() const { return xUpper_; }
    const std::vector<double>& rowLower() const { return gLower_; }
    const std::vector<double>& rowUpper() const { return gUpper_; }
    /// The Jacobian's pattern: entry k is (jacRow[k], jacCol[k]).
    const std::vector<int>& jacobianRows() const { return jacRow_; }
    const std::vector<int>& jacobianColumns() const { return jacCol_; }
    const std::string& rowGroup(int row) const;
    const LpColumns& layout() const { return cols_; }
    /// A column in the problem's terms: "m_L", "q of theta1 at t = 0.48 s", "tau of x_b at
    /// t = 0 s", "end error of ...", "torque rate of ... at t = ... s".
    std::string columnName(int column) const;

    /// The columns of an iterate: e = |X(m) - X_f|, the torque rates split into v+ - v-.
    std::vector<double> point(const Iterate& z) const;
    Iterate iterate(const double* x) const;
    double objective(const double* x) const;

    struct Evaluation {
        std::vector<double> g;        ///< row values, constraints()
        std::vector<double> jacobian; ///< in the pattern's order
        /// the largest Jacobian entry outside the fixed pattern (dropped; 0 if none)
        double droppedEntry = 0.0;
        bool finite = true;
    };
    Evaluation evaluate(const double* x) const;
    /// J(x)' lambda of an evaluation: the rows' part of the Lagrangian's gradient.
    std::vector<double> rowsGradient(const Evaluation& ev, const double* lambda) const;

    /// The columns whose rows are nonlinear, by node: X(j) (j >= 1) and tau(j); m_L apart.
    /// (e and the torque-rate columns enter linear rows only: no curvature.)
    std::vector<std::vector<int>> nodeColumns() const;

private:
    LinearProgram program(const Iterate& z) const;

    const IlpWorkspace& ws_;
    VecX x0_;
    LpColumns cols_;
    std::vector<double> cost_, xLower_, xUpper_, gLower_, gUpper_;
    /// per row: g = a . x - lower (true) or a . x - upper (false)
    std::vector<char> againstLower_;
    std::vector<int> jacRow_, jacCol_;
    std::vector<std::vector<std::pair<int, int>>> rowPattern_; ///< per row: (column, entry)
    std::vector<int> rowGroupIndex_;
    std::vector<std::string> groups_;
};

} // namespace maxload
