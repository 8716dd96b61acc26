#include "ilp/Refinement.h"

#include "ilp/IlpWorkspace.h"
#include "ilp/TranscribedNlp.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <unordered_map>

namespace maxload {

namespace {
constexpr double kIpoptInf = 1e20; ///< Ipopt's infinity (nlp_lower/upper_bound_inf at 1e19)

double ipoptBound(double b) {
    return std::isfinite(b) ? b : (b > 0 ? kIpoptInf : -kIpoptInf);
}

const char* statusText(Ipopt::ApplicationReturnStatus s) {
    using namespace Ipopt;
    switch (s) {
    case Solve_Succeeded:
        return "optimal";
    case Solved_To_Acceptable_Level:
        return "optimal to its acceptable tolerances";
    case Infeasible_Problem_Detected:
        return "infeasible";
    case Search_Direction_Becomes_Too_Small:
        return "search direction too small";
    case Diverging_Iterates:
        return "diverging iterates";
    case User_Requested_Stop:
        return "cancelled";
    case Feasible_Point_Found:
        return "feasible point found";
    case Maximum_Iterations_Exceeded:
        return "iteration limit";
    case Restoration_Failed:
        return "restoration failed";
    case Error_In_Step_Computation:
        return "error in the step computation";
    case Maximum_CpuTime_Exceeded:
        return "time limit";
    case Not_Enough_Degrees_Of_Freedom:
        return "not enough degrees of freedom";
    case Invalid_Problem_Definition:
        return "invalid problem definition";
    case Invalid_Option:
        return "invalid option";
    case Invalid_Number_Detected:
        return "invalid number detected";
    case Unrecoverable_Exception:
        return "unrecoverable exception";
    case NonIpopt_Exception_Thrown:
        return "exception";
    case Insufficient_Memory:
        return "insufficient memory";
    case Internal_Error:
        return "internal error";
    }
    return "unknown status";
}

/// The Hessian of the Lagrangian, sum_i lambda_i d2 g_i / dx2 (the objective is linear), by
/// forward differences of the exact J(x)' lambda. A node's columns meet only its neighbours'
/// in any row, so every third node is perturbed at once: 3 (n_x + n_u) + 1 evaluations (the
/// last for m_L, which meets every column) give the whole lower triangle.
class DifferenceHessian {
public:
    explicit DifferenceHessian(const TranscribedNlp& nlp)
        : nlp_(nlp), nodes_(nlp.nodeColumns()), mL_(nlp.layout().mL) {
        const int m = static_cast<int>(nodes_.size()) - 1;
        for (int j = 0; j <= m; ++j) {
            for (int i = std::max(0, j - 1); i <= j; ++i)
                for (int a : nodes_[size_t(j)])
                    for (int b : nodes_[size_t(i)]) entry(a, b);
            for (int a : nodes_[size_t(j)]) entry(a, mL_);
        }
        entry(mL_, mL_);
    }
    int size() const { return static_cast<int>(row_.size()); }
    const std::vector<int>& rows() const { return row_; }
    const std::vector<int>& columns() const { return col_; }
    int evaluations() const { return evaluations_; }

    /// The lower triangle at x for row multipliers lambda; `base` is J(x)' lambda.
    bool values(const double* x, const double* lambda, const std::vector<double>& base,
                double* out) {
        std::vector<double> sum(row_.size(), 0.0);
        std::vector<int> count(row_.size(), 0);
        std::vector<double> xp(x, x + nlp_.variables());
        auto column = [&](int k, double step, const std::vector<double>& g,
                          const std::vector<int>& rowsOf) {
            for (int a : rowsOf) {
                const auto it = index_.find(key(a, k));
                if (it == index_.end()) continue;
                sum[size_t(it->second)] += (g[size_t(a)] - base[size_t(a)]) / step;
                ++count[size_t(it->second)];
            }
        };
        auto gradientAt = [&](std::vector<double>& g) {
            const TranscribedNlp::Evaluation ev = nlp_.evaluate(xp.data());
            ++evaluations_;
            if (!ev.finite) return false;
            g = nlp_.rowsGradient(ev, lambda);
            return true;
        };
        const int m = static_cast<int>(nodes_.size()) - 1;
        size_t width = 0;
        for (const auto& n : nodes_) width = std::max(width, n.size());
        std::vector<double> g;
        for (int color = 0; color < 3; ++color)
            for (size_t d = 0; d < width; ++d) {
                std::vector<std::pair<int, double>> moved; // (column, step)
                for (int j = color; j <= m; j += 3)
                    if (d < nodes_[size_t(j)].size()) {
                        const int k = nodes_[size_t(j)][d];
                        const double step = kStep * std::max(1.0, std::abs(x[k]));
                        xp[size_t(k)] = x[k] + step;
                        moved.push_back({k, step});
                    }
                if (moved.empty()) continue;
                const bool ok = gradientAt(g);
                for (auto [k, step] : moved) xp[size_t(k)] = x[k];
                if (!ok) return false;
                size_t next = 0;
                for (int j = color; j <= m; j += 3) {
                    if (d >= nodes_[size_t(j)].size()) continue;
                    const auto [k, step] = moved[next++];
                    std::vector<int> near;
                    for (int i = std::max(0, j - 1); i <= std::min(m, j + 1); ++i)
                        near.insert(near.end(), nodes_[size_t(i)].begin(), nodes_[size_t(i)].end());
                    column(k, step, g, near);
                }
            }
        const double step = kStep * std::max(1.0, std::abs(x[mL_]));
        xp[size_t(mL_)] = x[mL_] + step;
        const bool ok = gradientAt(g);
        xp[size_t(mL_)] = x[mL_];
        if (!ok) return false;
        std::vector<int> all{mL_};
        for (const auto& n : nodes_) all.insert(all.end(), n.begin(), n.end());
        column(mL_, step, g, all);
        for (size_t e = 0; e < row_.size(); ++e) out[e] = count[e] ? sum[e] / count[e] : 0.0;
        return true;
    }

private:
    static constexpr double kStep = 1e-7; ///< relative forward step, about sqrt(eps)
    static long long key(int a, int b) {
        const int hi = std::max(a, b), lo = std::min(a, b);
        return (static_cast<long long>(hi) << 32) | static_cast<unsigned>(lo);
    }
    void entry(int a, int b) {
        if (index_.emplace(key(a, b), static_cast<int>(row_.size())).second)
            row_.push_back(std::max(a, b)), col_.push_back(std::min(a, b));
    }

    const TranscribedNlp& nlp_;
    std::vector<std::vector<int>> nodes_;
    int mL_;
    std::vector<int> row_, col_;
    std::unordered_map<long long, int> index_;
    int evaluations_ = 0;
};

/// The transcribed NLP as Ipopt's TNLP: minimize -(c . x) (Ipopt minimizes), rows and their
/// Jacobian from one evaluation per point.
class IpoptProblem final : public Ipopt::TNLP {
public:
    IpoptProblem(const TranscribedNlp& nlp, std::vector<double> x0, const Multipliers& guess,
                 bool exactHessian, const std::atomic<bool>* cancel)
        : nlp_(nlp), x0_(std::move(x0)), guess_(guess), cancel_(cancel) {
        if (exactHessian) hessian_ = std::make_unique<DifferenceHessian>(nlp);
    }

    bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnzJac, Ipopt::Index& nnzHess,
                      IndexStyleEnum& style) override {
        n = nlp_.variables(), m = nlp_.constraints();
        nnzJac = static_cast<Ipopt::Index>(nlp_.jacobianRows().size());
        nnzHess = hessian_ ? hessian_->size() : 0; // 0: limited-memory
        style = C_STYLE;
        return true;
    }
    bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                         Ipopt::Number* gl, Ipopt::Number* gu) override {
        for (int k = 0; k < n; ++k)
            xl[k] = ipoptBound(nlp_.columnLower()[size_t(k)]),
            xu[k] = ipoptBound(nlp_.columnUpper()[size_t(k)]);
        for (int i = 0; i < m; ++i)
            gl[i] = ipoptBound(nlp_.rowLower()[size_t(i)]),
            gu[i] = ipoptBound(nlp_.rowUpper()[size_t(i)]);
        return true;
    }
    bool get_starting_point(Ipopt::Index n, bool initX, Ipopt::Number* x, bool initZ,
                            Ipopt::Number* zl, Ipopt::Number* zu, Ipopt::Index m, bool initLambda,
                            Ipopt::Number* lambda) override {
        if ((initZ || initLambda) && guess_.empty()) return false;
        if (initX) std::copy(x0_.begin(), x0_.begin() + n, x);
        if (initLambda) std::copy(guess_.rows.begin(), guess_.rows.begin() + m, lambda);
        if (initZ)
            for (int k = 0; k < n; ++k) {
                const double d = guess_.columns[size_t(k)];
                zl[k] = std::max(-d, kWarmMultiplier), zu[k] = std::max(d, kWarmMultiplier);
            }
        return true;
    }
    bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
        f = -nlp_.objective(x);
        return std::isfinite(f);
    }
    bool eval_grad_f(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number* g) override {
        for (int k = 0; k < n; ++k) g[k] = -nlp_.cost()[size_t(k)];
        return true;
    }
    bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool newX, Ipopt::Index m,
                Ipopt::Number* g) override {
        if (!evaluateAt(n, x, newX)) return false;
        std::copy(ev_.g.begin(), ev_.g.begin() + m, g);
        return true;
    }
    bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool newX, Ipopt::Index,
                    Ipopt::Index nnz, Ipopt::Index* iRow, Ipopt::Index* jCol,
                    Ipopt::Number* values) override {
        if (!values) {
            for (int e = 0; e < nnz; ++e)
                iRow[e] = nlp_.jacobianRows()[size_t(e)],
                jCol[e] = nlp_.jacobianColumns()[size_t(e)];
            return true;
        }
        if (!evaluateAt(n, x, newX)) return false;
        std::copy(ev_.jacobian.begin(), ev_.jacobian.begin() + nnz, values);
        return true;
    }
    bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool newX, Ipopt::Number, Ipopt::Index,
                const Ipopt::Number* lambda, bool, Ipopt::Index nnz, Ipopt::Index* iRow,
                Ipopt::Index* jCol, Ipopt::Number* values) override {
        if (!hessian_) return false;
        if (!values) {
            for (int e = 0; e < nnz; ++e)
                iRow[e] = hessian_->rows()[size_t(e)], jCol[e] = hessian_->columns()[size_t(e)];
            return true;
        }
        if (!cached_.empty() && hessianAge_ < hessianEvery) {
            ++hessianAge_;
            std::copy(cached_.begin(), cached_.end(), values);
            return true;
        }
        if (!evaluateAt(n, x, newX)) return false;
        const std::vector<double> base = nlp_.rowsGradient(ev_, lambda);
        if (!hessian_->values(x, lambda, base, values)) return false;
        cached_.assign(values, values + nnz);
        hessianAge_ = 1;
        return true;
    }
    int hessianEvaluations() const { return hessian_ ? hessian_->evaluations() : 0; }

    bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number,
                               Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                               Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                               const Ipopt::IpoptData*,
                               Ipopt::IpoptCalculatedQuantities*) override {
        iterations = iter;
        return !(cancel_ && cancel_->load());
    }
    void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                           const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index m,
                           const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                           const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
        x_.assign(x, x + n);
        lambda_.assign(lambda, lambda + m);
    }

    std::vector<double> x_, lambda_;
    int iterations = 0;
    double droppedJacobian = 0.0;

private:
    bool evaluateAt(int n, const double* x, bool newX) {
        if (newX || !haveEv_ || !std::equal(x, x + n, evX_.begin())) {
            ev_ = nlp_.evaluate(x);
            evX_.assign(x, x + n);
            haveEv_ = true;
            droppedJacobian = std::max(droppedJacobian, ev_.droppedEntry);
        }
        return ev_.finite;
    }

    /// a bound multiplier's least start (Ipopt's must be positive)
    static constexpr double kWarmMultiplier = 1e-9;
    const TranscribedNlp& nlp_;
    std::vector<double> x0_;
    const Multipliers& guess_;
    const std::atomic<bool>* cancel_;
    TranscribedNlp::Evaluation ev_;
    std::vector<double> evX_;
    bool haveEv_ = false;
    std::unique_ptr<DifferenceHessian> hessian_;
    std::vector<double> cached_;
    int hessianAge_ = 0;

public:
    int hessianEvery = 1;
};
} // namespace

Refinement refineWithIpopt(const TranscribedNlp& nlp, const Iterate& start,
                           const Multipliers& guess, const SolverSettings& s,
                           const std::atomic<bool>* cancel) {
    const auto t0 = std::chrono::steady_clock::now();
    Refinement out;
    out.ran = true;
    const std::vector<double> x0 = nlp.point(start);
    out.objectiveStart = nlp.objective(x0.data());
    Ipopt::SmartPtr<IpoptProblem> problem =
        new IpoptProblem(nlp, x0, guess, s.tunables.refineExactHessian, cancel);
    problem->hessianEvery = std::max(1, s.tunables.refineHessianEvery);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    auto& o = *app->Options();
    o.SetIntegerValue("print_level", 0);
    o.SetStringValue("sb", "yes");
    o.SetStringValue("hessian_approximation",
                     s.tunables.refineExactHessian ? "exact" : "limited-memory");
    o.SetNumericValue("tol", s.tunables.refineTolerance);
    o.SetNumericValue("constr_viol_tol", s.tunables.refineTolerance);
    // and unscaled: Ipopt's tol scales the dual and complementarity errors down by the
    // multipliers' size (the steps' run to hundreds of kg per unit), the certificate does not
    o.SetNumericValue("dual_inf_tol", s.tunables.refineTolerance);
    o.SetNumericValue("compl_inf_tol", s.tunables.refineTolerance);
    o.SetIntegerValue("max_iter", s.tunables.refineMaxIterations);
    // a start at the ILP's optimum: keep it where it is (the defaults push it 1 % inside its
    // bounds and start the barrier at 0.1)
    o.SetNumericValue("mu_init", s.tunables.refineMuInit);
    o.SetNumericValue("bound_push", 1e-8);
    o.SetNumericValue("bound_frac", 1e-8);
    o.SetNumericValue("slack_bound_push", 1e-8);
    o.SetNumericValue("slack_bound_frac", 1e-8);
    o.SetNumericValue("bound_relax_factor", 1e-12);
    if (!guess.empty() && guess.rows.size() == size_t(nlp.constraints()) &&
        guess.columns.size() == size_t(nlp.variables())) {
        o.SetStringValue("warm_start_init_point", "yes");
        o.SetNumericValue("warm_start_bound_push", 1e-9);
        o.SetNumericValue("warm_start_bound_frac", 1e-9);
        o.SetNumericValue("warm_start_slack_bound_push", 1e-9);
        o.SetNumericValue("warm_start_slack_bound_frac", 1e-9);
        o.SetNumericValue("warm_start_mult_bound_push", 1e-9);
    }
    // Debian's Ipopt solves with the sequential MUMPS, whose MPI stand-in keeps global state:
    // two solves at once (a sweep's jobs) corrupt each other's memory. One at a time.
    static std::mutex oneAtATime;
    std::lock_guard lock(oneAtATime);
    // (no options file: an ipopt.opt in the working directory would change the result)
    Ipopt::ApplicationReturnStatus st = app->Initialize(std::string());
    if (st == Ipopt::Solve_Succeeded) st = app->OptimizeTNLP(problem);
    out.status = statusText(st);
    out.converged = st == Ipopt::Solve_Succeeded;
    out.iterations = problem->iterations;
    out.droppedJacobian = problem->droppedJacobian;
    if (!problem->x_.empty()) {
        out.z = nlp.iterate(problem->x_.data());
        out.lambda = problem->lambda_;
        out.objectiveEnd = nlp.objective(problem->x_.data());
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace maxload
