#pragma once
// A linear program as plain data (columns with bounds and costs, sparse range rows), and the
// one wrapper around the lp_solve C library that solves it.

#include "model/Methods.h"
#include "support/Numbers.h"

#include <atomic>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace maxload {

struct LinearProgram {
    struct Row {
        std::vector<int> index; ///< 0-based column indices
        std::vector<double> value;
        double lower = -kInf, upper = kInf; ///< lower == upper: equality
        int group = 0;                      ///< index into `groups`, for diagnostics
    };
    int addColumn(double lower, double upper, double cost) {
        columnLower.push_back(lower);
        columnUpper.push_back(upper);
        objective.push_back(cost);
        return static_cast<int>(objective.size()) - 1;
    }
    int addGroup(std::string name) {
        groups.push_back(std::move(name));
        return static_cast<int>(groups.size()) - 1;
    }
    int columns() const { return static_cast<int>(objective.size()); }
    int rowCount() const { return static_cast<int>(rows.size()); }
    size_t nonZeros() const {
        size_t nz = 0;
        for (const auto& r : rows) nz += r.index.size();
        return nz;
    }

    bool maximize = true;
    std::vector<double> columnLower, columnUpper, objective;
    std::vector<Row> rows;
    std::vector<std::string> groups;
    /// Optional (empty, or one value per column): a point near the expected solution, e.g. the
    /// linearization point of an ILP step. The interior-point method solves for the change
    /// from it, so its accuracy is relative to the step, not to the size of the variables.
    std::vector<double> reference;
    /// With `reference`: the expected size of the change from it (0: unknown).
    double referenceStep = 0.0;
};

enum class LpStatus {
    Optimal,
    Infeasible,
    Unbounded,
    Degenerate,
    NumericalFailure,
    Suboptimal,
    Cancelled,
    Timeout,
    IterationLimit, ///< the simplex's pivot budget (LpOptions::pivotsPerRowAndColumn)
    OutOfMemory,
    /// The solver's own test said optimal but the certificate (certifyOptimum) did not: its
    /// residuals or gap, measured against the LP's own data, exceed LpOptions' tolerances.
    Uncertified,
    Failed,
};
const char* lpStatusName(LpStatus s);

/// How far a primal point and row duals are from an optimum of the LP, measured against the
/// LP's own data (LpCertificate.cpp): the largest bound or row violation relative to 1 + the
/// largest finite bound of the step from the reference point; the duality gap, summed as the
/// complementarity of the projected duals and the reduced costs (against the bounds the rows
/// imply where a column has none), relative to max(1, |c'x|); the dual infeasibility (reduced
/// costs that no bound, given or implied, supports) relative to 1 + max |c|. A negative gap is
/// a point whose violations (within the primal tolerance) buy objective against the duals.
struct LpCertificate {
    bool computed = false; ///< false: the solver gave no duals (lp_solve)
    double primalResidual = 0.0, dualResidual = 0.0, gap = 0.0;
    bool passed = false;
    std::string describe() const;
};

struct LpSolution {
    LpStatus status = LpStatus::Failed;
    std::vector<double> x;
    double objective = 0.0;
    double seconds = 0.0;
    long long iterations = 0; ///< simplex pivots or interior-point iterations
    std::string message;      ///< the solver's code and meaning when not optimal
    /// Duals where the solver gives them (Clp): one per row of the LinearProgram and the
    /// reduced cost of each column, in the LP's own sense (maximize: d objective / d rhs).
    std::vector<double> rowDuals, reducedCosts;
    LpCertificate certificate; ///< of an optimum with duals (interior point, Clp)
    /// Clp's optimal basis (its status array: columns, then rows), for LpOptions::startBasis
    std::vector<unsigned char> basis;
    bool ok() const { return status == LpStatus::Optimal; }
};

/// The interior point's constants (InteriorPoint.cpp), each with why it has its value; the
/// measurements behind them are in docs/benchmarks.md. Not scene keys: they are the method's
/// numerics, not a model a user describes, and every figure of the ILP was measured with them.
struct InteriorPointTunables {
    /// Ruiz equilibration: passes until every row and column of A has an infinity norm within
    /// `ruizTolerance` of 1, at most `ruizPasses`.
    int ruizPasses = 12;
    double ruizTolerance = 1e-3;
    /// A column whose cost exceeds its largest coefficient is scaled down by at most this
    /// (capCosts): past 100 the primal residual of the LPs with active elastic slacks no longer
    /// converges.
    double maxCostScaleDown = 100.0;
    /// rho and delta, on the scaled problem: the best of 1e-13..1e-7 measured. In the ascent's
    /// LPs a pivot of the wrong sign no larger than this (zero included) takes this value, of
    /// its sign, up to krylovSteps - 1 of them (GMRES then refines); more, a pivot that is not
    /// finite, or a zero pivot of a polish LP retry with 100x more, `regularizationRetries`
    /// times (up to 1e-2).
    double regularization = 1e-10;
    int regularizationRetries = 4;
    /// Iterative refinement of the corrector's direction, at most these steps: the triangular
    /// solves are the largest cost of a run, about twice the factorizations. The predictor's
    /// direction only sets the centring, so it is not refined.
    int refinements = 3;
    /// Once the loop's measures pass and the certificate does not, or after a factorization
    /// that replaced pivots, GMRES instead, at most these Krylov steps (plain refinement stalls
    /// at ~1e-9 there): 30 certified no more LPs than 8 on the crate scene, and GMRES from the
    /// start cost 1.8x the LP time at m = 400.
    int krylovSteps = 8;
    double refineTolerance = 1e-12; ///< refinement stops at this relative residual
    /// The primal residual the ILP's Euler steps need, absolute (its defect target is 1e-10):
    /// on the problem measured in units of the expected step, a relative tolerance of
    /// primalTarget / step, kept within [1e-9, 1e-6].
    double primalTarget = 1e-12;
    /// The loop's dual residual and gap tolerances, which only set how close to optimal m_L
    /// is (the ascent stops on 2e-4 relative changes); the polish's LPs ask for the tight ones.
    double dualTolerance = 1e-8, gapTolerance = 1e-6;
    double tightDualTolerance = 1e-9, tightGapTolerance = 1e-9; ///< LpOptions::tight
    /// An iterate whose dual residual and gap pass goes to the primal correction once its
    /// primal residual is below this.
    double correctablePrimal = 1e-6;
    /// An iterate accepted at a stall or at the iteration cap: dual residual and gap within
    /// this multiple of their tolerances.
    double nearlyConverged = 100.0;
    int maxIterations = 200;
    double stepFraction = 0.995; ///< of the way to the boundary
    /// Iterations past the loop's own test, to pass the certificate (a dual residual small
    /// against |A'y| but not against |c| usually passes in a few); then the answer is
    /// returned as uncertified.
    int certificateIterations = 10;
    double divergence = 1e14; ///< |x| or |y| past this: probably infeasible or unbounded
    /// Rounds of the dual correction after the loop, each kept only if it brings the
    /// certificate nearer passing.
    int dualCorrectionRounds = 3;
};

/// What the interior point keeps from one LP to the next of a run (lp/InteriorPoint.cpp): the
/// ordering and symbolic factorization of the last augmented-matrix pattern it met. The ILP's
/// LPs keep their pattern for long stretches (the ascent's, then the polish's), so a pattern
/// is analysed once per stretch, not once per LP. Not for concurrent solves.
class InteriorPointCache;
std::shared_ptr<InteriorPointCache> newInteriorPointCache();

struct LpOptions {
    LpMethod method = LpMethod::Simplex;
    InteriorPointTunables interiorPoint; ///< LpMethod::InteriorPoint's constants
    bool tight = false;                  ///< tight tolerances below (else lp_solve's defaults)
    double feasibilityTolerance = 1e-11; ///< primal (rhs/bounds) tolerance when tight
    double optimalityTolerance = 1e-11;  ///< dual (reduced cost) tolerance when tight
    double timeLimitSeconds = 0.0;       ///< 0: none
    /// The simplex's budget: this many pivots per row and column of the LP, or one per non-zero
    /// if that is more (0: none). The sparse form's LPs take 0.7 to 1.8 pivots per row and
    /// column (paper scene, m = 50 to 200), the dense condensed form's up to 5.6 at m = 100,
    /// growing with m as its non-zeros do; a badly scaled LP can pivot without end (80,000 in
    /// 2 s on 462 rows with K1 = 1e-9 N·m) and then ends as "iteration limit", its cost bounded
    /// by the LP's size and not by the clock.
    double pivotsPerRowAndColumn = 20.0;
    double pivotsPerNonZero = 1.0; ///< the budget's other term (0: rows and columns only)
    double clpTolerance = 1e-9;    ///< Clp's primal and dual feasibility tolerances
    /// Clp: an interior point's answer (x and row duals; null: none) to cross over from, e.g.
    /// one that failed its certificate: the primal simplex starts from the basis it identifies
    /// (ClpModel.cpp crossOver; presolve off), then from the point in a values pass, and Clp
    /// solves from scratch should neither end optimal. Takes precedence over startBasis.
    const LpSolution* crossoverFrom = nullptr;
    /// Clp: a basis to start the dual simplex from (LpSolution::basis of an LP of the same
    /// shape, e.g. the ILP's previous LP; null or another size: none). Presolve is off then,
    /// and should the warm start not end optimal, Clp solves from scratch.
    const std::vector<unsigned char>* startBasis = nullptr;
    /// The interior point: the analysis of the run's last LP pattern (null: none kept).
    std::shared_ptr<InteriorPointCache> interiorPointCache;
    /// The certificate of an "optimal" (LpCertificate). Its gap bounds the objective's error
    /// from above (weak duality, with the bounds the rows imply where a column has none), so
    /// 1e-6 relative guarantees what the oracle test asks of every LP. (Before the implied
    /// bounds, a free column's reduced cost within the dual tolerance went uncounted, and a
    /// crate-scene LP passed with gap 1e-6 that missed Clp's optimum by 1.14e-6.) The
    /// residuals at 1e-9 are three orders above the rounding of the LPs' data.
    double certificatePrimalTolerance = 1e-9;
    double certificateDualTolerance = 1e-9;
    double certificateGapTolerance = 1e-6;
};

/// d = c - A'y for row duals y in the LP's own sense (LinearProgram::maximize kept).
std::vector<double> reducedCostsOf(const LinearProgram& lp, const std::vector<double>& rowDuals);

/// The certificate of (x, y) as an optimum of `lp` (LpCertificate), against the tolerances of
/// `options`; `rowDuals` in the LP's own sense (maximize: d objective / d bound).
LpCertificate certifyOptimum(const LinearProgram& lp, const std::vector<double>& x,
                             const std::vector<double>& rowDuals, const LpOptions& options = {});

/// RAII owner of one lp_solve model (lprec). Columns are 1-based in lp_solve and 0-based here;
/// infinite bounds map to lp_solve's 1e30; free columns are set unbounded; the objective is set
/// before the rows are added in row mode; every return code maps to an LpStatus, and
/// DEGENERATE, NUMFAILURE and SUBOPTIMAL count as failures.
class LpSolveModel {
public:
    explicit LpSolveModel(const LinearProgram& lp, const LpOptions& options = {});
    ~LpSolveModel();
    LpSolveModel(const LpSolveModel&) = delete;
    LpSolveModel& operator=(const LpSolveModel&) = delete;

    /// Solve; `cancel` (may be null) aborts the simplex from lp_solve's abort callback, which
    /// also enforces the pivot budget.
    LpSolution solve(const std::atomic<bool>* cancel = nullptr);

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

/// Mehrotra predictor-corrector on the sparse augmented system (InteriorPoint.cpp). It does
/// not certify infeasibility or unboundedness: it reports Failed and the caller asks the simplex.
LpSolution solveInteriorPoint(const LinearProgram& lp, const LpOptions& options = {},
                              const std::atomic<bool>* cancel = nullptr);

/// The simplex's pivot budget for this LP (LpOptions::pivotsPerRowAndColumn and
/// pivotsPerNonZero; 0: none), the same for lp_solve and Clp.
long long pivotBudget(const LinearProgram& lp, const LpOptions& options);

/// COIN-OR Clp's dual simplex with presolve (ClpModel.cpp): the LP shifted to its reference
/// point, primal and dual tolerances LpOptions::clpTolerance, Clp's secondary status and the
/// unscaled solution checked, so that "optimal" means feasible and optimal as given.
LpSolution solveClp(const LinearProgram& lp, const LpOptions& options = {},
                    const std::atomic<bool>* cancel = nullptr);

/// Solve by options.method (build, solve, destroy).
LpSolution solveLinearProgram(const LinearProgram& lp, const LpOptions& options = {},
                              const std::atomic<bool>* cancel = nullptr);

} // namespace maxload
