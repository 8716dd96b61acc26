#include "lp/LinearProgram.h"
#include "support/Profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <lpsolve/lp_lib.h>
#include <stdexcept>
#include <string>

namespace maxload {

const char* lpStatusName(LpStatus s) {
    switch (s) {
    case LpStatus::Optimal:
        return "optimal";
    case LpStatus::Infeasible:
        return "infeasible";
    case LpStatus::Unbounded:
        return "unbounded";
    case LpStatus::Degenerate:
        return "degenerate";
    case LpStatus::NumericalFailure:
        return "numerical failure";
    case LpStatus::Suboptimal:
        return "suboptimal";
    case LpStatus::Cancelled:
        return "cancelled";
    case LpStatus::Timeout:
        return "time limit";
    case LpStatus::IterationLimit:
        return "iteration limit";
    case LpStatus::OutOfMemory:
        return "out of memory";
    case LpStatus::Uncertified:
        return "uncertified";
    case LpStatus::Failed:
        return "failed";
    }
    return "?";
}

namespace {
constexpr double kLpInfinity = 1e30;

double toLp(double v) {
    if (v >= kLpInfinity || v == kInf) return kLpInfinity;
    if (v <= -kLpInfinity || v == -kInf) return -kLpInfinity;
    return v;
}

/// What lp_solve's abort callback watches: the user's cancel and the pivot budget.
struct AbortWatch {
    const std::atomic<bool>* cancel = nullptr;
    long long pivotBudget = 0; ///< 0: none
    bool budgetSpent = false;
};

int __WINAPI abortCallback(lprec* lp, void* handle) {
    auto* w = static_cast<AbortWatch*>(handle);
    if (w->cancel && w->cancel->load(std::memory_order_relaxed)) return TRUE;
    if (w->pivotBudget > 0 && static_cast<long long>(get_total_iter(lp)) > w->pivotBudget) {
        w->budgetSpent = true;
        return TRUE;
    }
    return FALSE;
}

LpStatus mapStatus(int code, std::string& message) {
    switch (code) {
    case OPTIMAL:
    case PRESOLVED:
        return LpStatus::Optimal;
    case SUBOPTIMAL:
        message = "lp_solve: SUBOPTIMAL (1), the solve stopped early";
        return LpStatus::Suboptimal;
    case INFEASIBLE:
        message = "lp_solve: INFEASIBLE (2), no point satisfies every constraint";
        return LpStatus::Infeasible;
    case UNBOUNDED:
        message = "lp_solve: UNBOUNDED (3), the objective is unbounded";
        return LpStatus::Unbounded;
    case DEGENERATE:
        message = "lp_solve: DEGENERATE (4)";
        return LpStatus::Degenerate;
    case NUMFAILURE:
        message = "lp_solve: NUMFAILURE (5), numerical failure";
        return LpStatus::NumericalFailure;
    case USERABORT:
        message = "lp_solve: USERABORT (6), cancelled";
        return LpStatus::Cancelled;
    case TIMEOUT:
        message = "lp_solve: TIMEOUT (7), time limit reached";
        return LpStatus::Timeout;
    case NOMEMORY:
        message = "lp_solve: NOMEMORY (-2), out of memory";
        return LpStatus::OutOfMemory;
    case ACCURACYERROR:
        message = "lp_solve: ACCURACYERROR (25), the solution is not accurate";
        return LpStatus::NumericalFailure;
    case PROCFAIL:
        message = "lp_solve: PROCFAIL (10), the B&B routine failed";
        return LpStatus::Failed;
    case PROCBREAK:
        message = "lp_solve: PROCBREAK (11), break at first / break at value";
        return LpStatus::Failed;
    case NOFEASFOUND:
        message = "lp_solve: NOFEASFOUND (13)";
        return LpStatus::Infeasible;
    default:
        message = "lp_solve: unexpected return code " + std::to_string(code);
        return LpStatus::Failed;
    }
}
} // namespace

struct LpSolveModel::Impl {
    lprec* lp = nullptr;
    int ncols = 0;
    long long pivotBudget = 0;
};

namespace {
/// Tolerances, scaling and the time limit of one lp_solve model.
void configure(lprec* lp, const LpOptions& options) {
    set_verbose(lp, CRITICAL);
    set_infinite(lp, kLpInfinity);
    // lp_solve's default tolerances leave the torque windows violated by ~1e-8 N·m; the tight
    // set brings that to ~1e-12 (measured on the paper scene). It is used where the result is
    // final (the polish); on the ascent LPs it made one simplex run for minutes (measured: 215 s
    // against 0.05 s), so those keep lp_solve's defaults.
    if (options.tight) {
        set_epslevel(lp, EPS_TIGHT);
        set_epsb(lp, options.feasibilityTolerance);
        set_epsd(lp, options.optimalityTolerance);
    }
    // Scaling: lp_solve's default (geometric + equilibrate, 196) made single LPs of this problem
    // take tens of seconds from m = 100 on. Mean scaling with equilibrate was measured, CLI runs
    // on the paper scene: m = 50 0.9 s (default 1.1-1.5 s), m = 150 7.4 s (38.7 s),
    // m = 200 13.7 s (166 s).
    set_scaling(lp, SCALE_MEAN + SCALE_EQUILIBRATE);
    if (options.timeLimitSeconds > 0)
        set_timeout(lp, static_cast<long>(std::ceil(options.timeLimitSeconds)));
}

/// The objective (set before the rows: lp_solve's fast path for building in row mode).
void setObjective(lprec* lp, const LinearProgram& prog) {
    std::vector<int> colno;
    std::vector<REAL> vals;
    for (int c = 0; c < prog.columns(); ++c)
        if (prog.objective[static_cast<size_t>(c)] != 0.0) {
            colno.push_back(c + 1);
            vals.push_back(prog.objective[static_cast<size_t>(c)]);
        }
    set_obj_fnex(lp, static_cast<int>(colno.size()), vals.data(), colno.data());
    if (prog.maximize)
        set_maxim(lp);
    else
        set_minim(lp);
}

/// The rows in row mode, a two-sided row as LE with its range; a row with no finite bound is
/// left out (it constrains nothing).
void addRows(lprec* lp, const LinearProgram& prog) {
    std::vector<int> colno;
    std::vector<REAL> vals;
    set_add_rowmode(lp, TRUE);
    std::vector<std::pair<int, double>> ranges; // (row number, width) for two-sided rows
    int rownr = 0;
    for (const auto& r : prog.rows) {
        if (!std::isfinite(r.lower) && !std::isfinite(r.upper)) continue; // constrains nothing
        colno.resize(r.index.size());
        vals.resize(r.index.size());
        for (size_t k = 0; k < r.index.size(); ++k) {
            colno[k] = r.index[k] + 1;
            vals[k] = r.value[k];
        }
        const bool lo = std::isfinite(r.lower), hi = std::isfinite(r.upper);
        int type = FR;
        double rh = 0.0;
        if (lo && hi && r.lower == r.upper)
            type = EQ, rh = r.lower;
        else if (hi)
            type = LE, rh = r.upper;
        else if (lo)
            type = GE, rh = r.lower;
        if (!add_constraintex(lp, static_cast<int>(colno.size()), vals.data(), colno.data(), type,
                              rh)) {
            std::string detail = "lp_solve: add_constraintex failed on row " +
                                 std::to_string(rownr + 1) + " (" + std::to_string(colno.size()) +
                                 " entries, rhs " + std::to_string(rh) + ")";
            for (size_t k = 0; k < colno.size(); ++k)
                if (!std::isfinite(vals[k]))
                    detail += ", non-finite coefficient at column " + std::to_string(colno[k]);
            throw std::runtime_error(detail);
        }
        ++rownr;
        if (lo && hi && r.lower != r.upper) ranges.emplace_back(rownr, r.upper - r.lower);
    }
    set_add_rowmode(lp, FALSE);
    for (auto [row, width] : ranges) set_rh_range(lp, row, width); // LE row: [upper - width, upper]
}

/// The column bounds: infinite ones as lp_solve's 1e30, free columns set unbounded.
void setColumnBounds(lprec* lp, const LinearProgram& prog) {
    for (int c = 0; c < prog.columns(); ++c) {
        const double lo = prog.columnLower[static_cast<size_t>(c)];
        const double hi = prog.columnUpper[static_cast<size_t>(c)];
        if (std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0)
            set_unbounded(lp, c + 1);
        else
            set_bounds(lp, c + 1, toLp(lo), toLp(hi));
    }
}
} // namespace

LpSolveModel::LpSolveModel(const LinearProgram& prog, const LpOptions& options)
    : d_(std::make_unique<Impl>()) {
    d_->ncols = prog.columns();
    d_->lp = make_lp(0, d_->ncols);
    if (!d_->lp) throw std::runtime_error("lp_solve: make_lp failed (out of memory?)");
    configure(d_->lp, options);
    d_->pivotBudget = pivotBudget(prog, options);
    setObjective(d_->lp, prog);
    addRows(d_->lp, prog);
    setColumnBounds(d_->lp, prog);
}

LpSolveModel::~LpSolveModel() {
    if (d_ && d_->lp) delete_lp(d_->lp);
}

LpSolution LpSolveModel::solve(const std::atomic<bool>* cancel) {
    LpSolution s;
    AbortWatch watch{cancel, d_->pivotBudget};
    put_abortfunc(d_->lp, abortCallback, &watch);
    const auto t0 = std::chrono::steady_clock::now();
    const int code = ::solve(d_->lp);
    put_abortfunc(d_->lp, nullptr, nullptr);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.status = mapStatus(code, s.message);
    // an abort after the first feasible basis comes back as SUBOPTIMAL, before it as USERABORT
    const bool aborted = code == USERABORT || code == SUBOPTIMAL;
    if (aborted && cancel && cancel->load()) {
        s.status = LpStatus::Cancelled;
        s.message = "lp_solve: cancelled";
    } else if (aborted && watch.budgetSpent) {
        s.status = LpStatus::IterationLimit;
        s.message = "lp_solve: the pivot budget of " + std::to_string(watch.pivotBudget) +
                    ", set by the LP's size, is spent";
    }
    if (s.status == LpStatus::Optimal) {
        s.x.resize(static_cast<size_t>(d_->ncols));
        get_variables(d_->lp, s.x.data());
        s.objective = get_objective(d_->lp);
    }
    s.iterations = static_cast<long long>(get_total_iter(d_->lp));
    return s;
}

long long pivotBudget(const LinearProgram& lp, const LpOptions& options) {
    const double perSize =
        options.pivotsPerRowAndColumn * (static_cast<double>(lp.rowCount()) + lp.columns());
    const double perNonZero = options.pivotsPerNonZero * static_cast<double>(lp.nonZeros());
    return static_cast<long long>(std::ceil(std::max({0.0, perSize, perNonZero})));
}

LpSolution solveLinearProgram(const LinearProgram& lp, const LpOptions& options,
                              const std::atomic<bool>* cancel) {
    if (options.method == LpMethod::InteriorPoint) return solveInteriorPoint(lp, options, cancel);
    ScopedPhase phase(ProfilePhase::Simplex);
    if (options.method == LpMethod::Clp) return solveClp(lp, options, cancel);
    try {
        LpSolveModel model(lp, options);
        return model.solve(cancel);
    } catch (const std::exception& e) { // building the model failed: report, never crash
        LpSolution s;
        s.status = LpStatus::Failed;
        s.message = e.what();
        return s;
    }
}

} // namespace maxload
