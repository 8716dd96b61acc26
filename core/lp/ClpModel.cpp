// The COIN-OR Clp backend: one ClpSimplex per solve, built from a LinearProgram, solved by the
// dual simplex after presolve, every status mapped.

#include "lp/LinearProgram.h"

#include <ClpEventHandler.hpp>
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinFinite.hpp>
#include <CoinPackedMatrix.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace maxload {

namespace {

double toClp(double v) {
    if (v == kInf) return COIN_DBL_MAX;
    if (v == -kInf) return -COIN_DBL_MAX;
    return v;
}

/// Stops Clp at the end of an iteration once the cancel flag is set.
class CancelHandler : public ClpEventHandler {
public:
    explicit CancelHandler(const std::atomic<bool>* cancel) : cancel_(cancel) {}
    int event(Event e) override {
        if (e == endOfIteration && cancel_ && cancel_->load(std::memory_order_relaxed)) {
            cancelled_ = true;
            return 5; // stop: Clp's status 5, "stopped by event handler"
        }
        return -1; // carry on
    }
    ClpEventHandler* clone() const override { return new CancelHandler(*this); }
    bool cancelled() const { return cancelled_ || (cancel_ && cancel_->load()); }

private:
    const std::atomic<bool>* cancel_;
    bool cancelled_ = false;
};

/// The LP in the variables d = x - x_ref (x_ref: LinearProgram::reference, or 0): the ILP's
/// LPs are steps about a linearization point, and the simplex's tolerances then act on the
/// step, not on the size of the states.
struct ShiftedLp {
    std::vector<double> xref;
    std::vector<double> colLower, colUpper, rowLower, rowUpper;
    double objectiveShift = 0.0; ///< c'x_ref
};

ShiftedLp shifted(const LinearProgram& lp) {
    ShiftedLp s;
    const size_t n = lp.objective.size();
    s.xref = lp.reference.size() == n ? lp.reference : std::vector<double>(n, 0.0);
    s.colLower.resize(n), s.colUpper.resize(n);
    for (size_t j = 0; j < n; ++j) {
        s.colLower[j] = toClp(lp.columnLower[j] - s.xref[j]);
        s.colUpper[j] = toClp(lp.columnUpper[j] - s.xref[j]);
        s.objectiveShift += lp.objective[j] * s.xref[j];
    }
    for (const auto& r : lp.rows) {
        double a = 0.0; // the row's activity at x_ref
        for (size_t k = 0; k < r.index.size(); ++k)
            a += r.value[k] * s.xref[static_cast<size_t>(r.index[k])];
        s.rowLower.push_back(toClp(r.lower - a));
        s.rowUpper.push_back(toClp(r.upper - a));
    }
    return s;
}

/// Clp's status and secondary status as an LpStatus; an "optimal" whose unscaled solution
/// breaks a bound or a dual sign (secondary 2-4) is a numerical failure, not an optimum.
LpStatus mapStatus(const ClpSimplex& m, bool cancelled, std::string& message) {
    const int st = m.status(), sec = m.secondaryStatus();
    auto say = [&](const std::string& what) {
        message = "Clp: status " + std::to_string(st) + ", secondary " + std::to_string(sec) +
                  ": " + what;
    };
    switch (st) {
    case 0:
        if (sec == 0) return LpStatus::Optimal;
        if (sec >= 2 && sec <= 4) {
            say(sec == 2   ? "the scaled LP is optimal, the unscaled one primal infeasible"
                : sec == 3 ? "the scaled LP is optimal, the unscaled one dual infeasible"
                           : "the scaled LP is optimal, the unscaled one primal and dual "
                             "infeasible");
            return LpStatus::NumericalFailure;
        }
        say("optimal with an unexpected secondary status");
        return LpStatus::NumericalFailure;
    case 1:
        say("primal infeasible");
        return LpStatus::Infeasible;
    case 2:
        say("dual infeasible (the LP is unbounded)");
        return LpStatus::Unbounded;
    case 3:
        say(sec == 9 ? "the time limit was reached" : "the iteration limit was reached");
        return sec == 9 ? LpStatus::Timeout : LpStatus::IterationLimit;
    case 4:
        say("stopped on numerical errors");
        return LpStatus::NumericalFailure;
    case 5:
        say(cancelled ? "cancelled" : "stopped by the event handler");
        return cancelled ? LpStatus::Cancelled : LpStatus::Failed;
    default:
        say("unknown status");
        return LpStatus::Failed;
    }
}

/// Largest violation of a row or column bound by x, relative to 1 + |bound|.
double primalViolation(const LinearProgram& lp, const std::vector<double>& x) {
    double worst = 0.0;
    auto over = [&](double v, double lo, double hi) {
        if (v < lo) worst = std::max(worst, (lo - v) / (1.0 + std::fabs(lo)));
        if (v > hi) worst = std::max(worst, (v - hi) / (1.0 + std::fabs(hi)));
    };
    for (size_t j = 0; j < x.size(); ++j) over(x[j], lp.columnLower[j], lp.columnUpper[j]);
    for (const auto& r : lp.rows) {
        double a = 0.0;
        for (size_t k = 0; k < r.index.size(); ++k)
            a += r.value[k] * x[static_cast<size_t>(r.index[k])];
        over(a, r.lower, r.upper);
    }
    return worst;
}

void load(ClpSimplex& m, const LinearProgram& lp, const ShiftedLp& s) {
    std::vector<int> rowIdx, colIdx;
    std::vector<double> vals;
    rowIdx.reserve(lp.nonZeros()), colIdx.reserve(lp.nonZeros()), vals.reserve(lp.nonZeros());
    for (size_t i = 0; i < lp.rows.size(); ++i) {
        const auto& r = lp.rows[i];
        for (size_t k = 0; k < r.index.size(); ++k) {
            rowIdx.push_back(static_cast<int>(i));
            colIdx.push_back(r.index[k]);
            vals.push_back(r.value[k]);
        }
    }
    CoinPackedMatrix A(true, rowIdx.data(), colIdx.data(), vals.data(),
                       static_cast<CoinBigIndex>(vals.size()));
    A.setDimensions(lp.rowCount(), lp.columns()); // empty trailing rows and columns count too
    m.loadProblem(A, s.colLower.data(), s.colUpper.data(), lp.objective.data(), s.rowLower.data(),
                  s.rowUpper.data());
    m.setOptimizationDirection(lp.maximize ? -1.0 : 1.0);
}
/// A basis guessed from an interior point's answer (x and row duals), Clp's status array
/// (columns, then rows): a column or row sits at a bound where its distance to it is within
/// rounding or below the size of its reduced cost or dual of that bound's sign (the interior
/// point's own indicator: s_j < z_j at the end means the bound is active), and is basic
/// otherwise. The count of basic ones need not match the rows: Clp's factorization makes up
/// the difference with slacks or nonbasic columns.
std::vector<unsigned char> basisFrom(const LinearProgram& lp, const LpSolution& from) {
    const size_t n = lp.objective.size(), m = lp.rows.size();
    const double sign = lp.maximize ? -1.0 : 1.0; // reduced costs and duals of  min (sign c)'x
    const std::vector<double> d = reducedCostsOf(lp, from.rowDuals);
    auto status = [](double v, double lo, double up, double z) {
        const double rounding = 1e-13 * (1.0 + std::fabs(v));
        if (lo == up) return ClpSimplex::atLowerBound;
        if (std::isfinite(lo) && (v - lo <= rounding || (z > 0 && v - lo < z)))
            return ClpSimplex::atLowerBound;
        if (std::isfinite(up) && (up - v <= rounding || (z < 0 && up - v < -z)))
            return ClpSimplex::atUpperBound;
        return ClpSimplex::basic;
    };
    std::vector<unsigned char> basis(n + m);
    for (size_t j = 0; j < n; ++j)
        basis[j] = static_cast<unsigned char>(
            status(from.x[j], lp.columnLower[j], lp.columnUpper[j], sign * d[j]));
    for (size_t i = 0; i < m; ++i) {
        const auto& r = lp.rows[i];
        double a = 0.0;
        for (size_t k = 0; k < r.index.size(); ++k)
            a += r.value[k] * from.x[static_cast<size_t>(r.index[k])];
        basis[n + i] =
            static_cast<unsigned char>(status(a, r.lower, r.upper, sign * from.rowDuals[i]));
    }
    return basis;
}
bool cleanOptimum(const ClpSimplex& m) {
    return m.status() == 0 && m.secondaryStatus() == 0;
}

/// Optimal when scaled, infeasible unscaled (secondary status 2-4): clean up unscaled from the
/// basis found, with the primal simplex (Clp's own remedy). Returns its pivots.
int cleanUpUnscaled(ClpSimplex& m, const CancelHandler& handler) {
    if (m.status() != 0 || m.secondaryStatus() < 2 || m.secondaryStatus() > 4 ||
        handler.cancelled())
        return 0;
    m.scaling(0);
    m.primal(1);
    return m.numberIterations();
}

/// The primal point `x` as Clp's starting solution (shifted), each column at a bound it sits
/// on (within the primal tolerance) nonbasic there, the rest superbasic, rows basic.
void startFromPoint(ClpSimplex& m, const ShiftedLp& sh, const std::vector<double>& x) {
    double* col = m.primalColumnSolution();
    const double tol = m.primalTolerance();
    for (size_t j = 0; j < x.size(); ++j) {
        const double d = x[j] - sh.xref[j];
        col[j] = d;
        const int js = static_cast<int>(j);
        if (sh.colLower[j] > -COIN_DBL_MAX && std::fabs(d - sh.colLower[j]) <= tol)
            m.setColumnStatus(js, ClpSimplex::atLowerBound);
        else if (sh.colUpper[j] < COIN_DBL_MAX && std::fabs(d - sh.colUpper[j]) <= tol)
            m.setColumnStatus(js, ClpSimplex::atUpperBound);
        else
            m.setColumnStatus(js, ClpSimplex::superBasic);
    }
    for (int i = 0; i < m.numberRows(); ++i) m.setRowStatus(i, ClpSimplex::basic);
}

/// Crossover from an interior point's answer. First the primal simplex from the basis the
/// answer identifies (basisFrom): primal feasible but for the answer's small errors, it needs
/// few pivots where the answer is near the optimum. From an answer further off it can wander,
/// so past a tenth of the rows' pivots it gives way to a values pass from the point, which
/// costs about one pivot per superbasic column (measured in docs/method.md). Returns the
/// pivots.
long long crossOver(ClpSimplex& m, const LinearProgram& lp, const ShiftedLp& sh,
                    const LpSolution& from, const CancelHandler& handler) {
    const std::vector<unsigned char> identified = basisFrom(lp, from);
    const int budget = m.maximumIterations(), scaling = m.scalingFlag();
    m.copyinStatus(identified.data());
    m.setMaximumIterations(std::min(budget, std::max(100, lp.rowCount() / 10)));
    m.primal(0);
    long long pivots = m.numberIterations();
    m.setMaximumIterations(budget);
    pivots += cleanUpUnscaled(m, handler);
    if (cleanOptimum(m) || handler.cancelled()) return pivots;
    m.scaling(scaling);
    startFromPoint(m, sh, from.x);
    m.primal(1); // a values pass from the point
    return pivots + m.numberIterations() + cleanUpUnscaled(m, handler);
}

/// The dual simplex from the previous LP's optimal basis: the ILP's next LP is the previous one
/// linearized about a nearby trajectory, so only bounds and coefficients move and the basis
/// stays dual feasible as a rule. Returns the pivots.
long long warmStart(ClpSimplex& m, const std::vector<unsigned char>& basis,
                    const CancelHandler& handler) {
    m.copyinStatus(basis.data());
    m.dual(0);
    return m.numberIterations() + cleanUpUnscaled(m, handler);
}

/// The dual simplex after presolve, from Clp's own crash basis. Returns the pivots.
long long coldSolve(ClpSimplex& m, const CancelHandler& handler) {
    ClpSolve how;
    how.setSolveType(ClpSolve::useDual);
    how.setPresolveType(ClpSolve::presolveOn);
    m.initialSolve(how);
    return m.numberIterations() + cleanUpUnscaled(m, handler);
}
} // namespace

LpSolution solveClp(const LinearProgram& lp, const LpOptions& options,
                    const std::atomic<bool>* cancel) {
    LpSolution s;
    const auto t0 = std::chrono::steady_clock::now();
    try {
        const ShiftedLp sh = shifted(lp);
        ClpSimplex m;
        m.setLogLevel(0);
        load(m, lp, sh);
        // the polish LPs (tight) need their equalities to the last digits
        const double tol = options.tight
                               ? std::min(options.clpTolerance, options.feasibilityTolerance)
                               : options.clpTolerance;
        m.setPrimalTolerance(tol);
        m.setDualTolerance(tol);
        if (options.timeLimitSeconds > 0) m.setMaximumSeconds(options.timeLimitSeconds);
        if (const long long budget = pivotBudget(lp, options); budget > 0)
            m.setMaximumIterations(static_cast<int>(std::min<long long>(budget, 2000000000)));
        CancelHandler handler(cancel);
        m.passInEventHandler(&handler);
        // A start, with presolve off, which would discard it: the interior point's answer to
        // cross over from, else the previous LP's basis; from scratch if neither ends optimal.
        const size_t statuses = lp.objective.size() + lp.rows.size();
        const int scaling = m.scalingFlag();
        const LpSolution* from = options.crossoverFrom;
        const bool crossover = from && from->x.size() == lp.objective.size() &&
                               from->rowDuals.size() == lp.rows.size();
        const bool warm =
            !crossover && options.startBasis && options.startBasis->size() == statuses;
        long long iterations = 0;
        if (crossover) iterations += crossOver(m, lp, sh, *from, handler);
        if (warm) iterations += warmStart(m, *options.startBasis, handler);
        if ((crossover || warm) && !cleanOptimum(m) && !handler.cancelled()) {
            m.allSlackBasis(true); // start over, as without a start
            m.scaling(scaling);
        }
        if ((!crossover && !warm) || (!cleanOptimum(m) && !handler.cancelled()))
            iterations += coldSolve(m, handler);
        s.iterations = iterations;
        s.status = mapStatus(m, handler.cancelled(), s.message);
        if (s.status == LpStatus::Optimal) {
            const double* d = m.primalColumnSolution();
            s.x.resize(static_cast<size_t>(lp.columns()));
            for (size_t j = 0; j < s.x.size(); ++j) s.x[j] = sh.xref[j] + d[j];
            s.objective = m.objectiveValue() + sh.objectiveShift;
            // (Clp gives them in the LP's own sense, d objective / d bound; tst_lp checks it)
            s.rowDuals.assign(m.dualRowSolution(), m.dualRowSolution() + lp.rows.size());
            s.reducedCosts.assign(m.dualColumnSolution(), m.dualColumnSolution() + lp.columns());
            s.basis.assign(m.statusArray(), m.statusArray() + lp.columns() + lp.rowCount());
            const double v = primalViolation(lp, s.x);
            if (v > 1e3 * options.clpTolerance) { // the unscaled, unshifted answer is checked
                s.status = LpStatus::NumericalFailure;
                s.message = "Clp: \"optimal\" but a bound is violated by " + std::to_string(v) +
                            " (relative)";
                s.x.clear();
            }
            s.certificate = certifyOptimum(lp, s.x, s.rowDuals, options);
            if (s.status == LpStatus::Optimal && !s.certificate.passed) {
                s.status = LpStatus::Uncertified;
                s.message = "Clp: optimal by its own measures, but " + s.certificate.describe();
            }
        }
    } catch (const std::bad_alloc&) {
        s.status = LpStatus::OutOfMemory;
        s.message = "Clp: out of memory";
    } catch (const std::exception& e) {
        s.status = LpStatus::Failed;
        s.message = std::string("Clp: ") + e.what();
    } catch (...) { // CoinError is not a std::exception
        s.status = LpStatus::Failed;
        s.message = "Clp: the solver threw an error";
    }
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
}

} // namespace maxload
