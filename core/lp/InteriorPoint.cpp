// A primal-dual interior-point method (Mehrotra's predictor-corrector) for the LPs of the ILP.
//
// Why it exists: the simplex (lp_solve) needs O(m) pivots per LP and each pivot costs O(m) on
// these time-staged LPs (the basis is a chain of Euler steps, so every FTRAN fills in), which
// makes one LP O(m^2): measured 0.026 s at m = 50 and 9.7 s at m = 800 on the paper scene. An
// interior-point method needs a nearly m-independent number of iterations, each one a sparse
// LDL' factorization of the quasi-definite augmented system
//
//     [ -(Theta^-1 + rho I)   A' ] [dx]   [r_d']
//     [        A           delta ] [dy] = [r_p ]
//
// whose fill, under an approximate-minimum-degree ordering, is O(m) for block-banded A: the
// whole LP is then O(m). The dense m_L column of the Euler rows becomes one dense row/column of
// this matrix, which the ordering puts last, so it costs O(m) too (the normal equations A D A'
// would be dense).
//
// Formulation. Every row l <= a'x <= u with l < u gets a column w (a'x - w = 0, l <= w <= u), so
// the problem is  min c'x  s.t.  A x = b,  lo <= x <= up  (either bound may be infinite). With
// s_l = x - lo, s_u = up - x and their duals z_l, z_u the perturbed KKT conditions are
//     A x = b,  A'y + z_l - z_u = c,  s_l z_l = mu,  s_u z_u = mu,
// and Newton's method on them, with z eliminated, gives the system above with
// Theta^-1 = Z_l / S_l + Z_u / S_u. The regularizations rho and delta (1e-10 on the Ruiz-scaled
// problem) make the matrix quasi-definite, so LDL' exists for any symmetric ordering, free
// columns included; iterative refinement against the unregularized matrix removes their bias.

#include "lp/LinearProgram.h"
#include "lp/StaticLdlt.h"

#include "support/Format.h"
#include "support/Profile.h"

#include <Eigen/QR>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

namespace maxload {

namespace {
using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXd;

struct StandardForm {
    int n = 0;         ///< columns of A: the LP's columns, then one w per range row
    int rows = 0;      ///< rows of A
    int nOriginal = 0; ///< the LP's own columns
    std::vector<Eigen::Triplet<double>> entries;
    Vec b, c, lo, up;
    double objectiveSign = 1.0; ///< -1: the LP maximizes
    std::vector<int> fixed;     ///< columns with lower == upper, substituted out of A
    std::vector<double> fixedValue;
    std::vector<int> rowOf; ///< per LP row its row of A (-1: a row with no finite bound)
};

/// LDL' of the augmented matrix under an approximate-minimum-degree ordering computed once:
/// the permuted matrix's pattern and where each of its values comes from are fixed, so a
/// factorization copies the values into it and factorizes it as it stands (Eigen's own
/// ordering would build and permute a new matrix at every factorization).
class PermutedLdlt {
public:
    PermutedLdlt(const SpMat& lower, int columns) : columns_(columns) {
        const SpMat full = lower.selfadjointView<Eigen::Lower>();
        Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
        Eigen::AMDOrdering<int>()(full, pinv);
        perm_ = pinv.inverse();
        // the same twist applied to the positions of the values tells where each comes from
        SpMat positions = lower;
        for (int k = 0; k < positions.nonZeros(); ++k) positions.valuePtr()[k] = k;
        permuted_.resize(lower.rows(), lower.cols());
        permuted_.selfadjointView<Eigen::Upper>() =
            positions.selfadjointView<Eigen::Lower>().twistedBy(perm_);
        permuted_.makeCompressed();
        source_.resize(static_cast<size_t>(permuted_.nonZeros()));
        for (int k = 0; k < permuted_.nonZeros(); ++k)
            source_[static_cast<size_t>(k)] = static_cast<int>(permuted_.valuePtr()[k]);
        ldlt_.emplace(permuted_);
        signs_.resize(static_cast<size_t>(lower.rows()));
        for (int i = 0; i < lower.rows(); ++i)
            signs_[static_cast<size_t>(perm_.indices()(i))] = i < columns ? -1 : 1;
    }
    /// The augmented matrix's leading columns, whose pivots are negative.
    int columns() const { return columns_; }
    /// Factorizes `lower` (the pattern given to the constructor); false on a zero pivot.
    bool factorize(const SpMat& lower) {
        ScopedPhase phase(ProfilePhase::Factorization);
        copyValues(lower);
        replaced_ = 0;
        return ldlt_->factorize(permuted_);
    }
    /// The same, quasi-definite with the regularization `delta`
    /// (StaticLdlt::factorizeQuasiDefinite); false if a pivot is not finite or more than
    /// `maxReplaced` were replaced.
    bool factorizeQuasiDefinite(const SpMat& lower, double delta, int maxReplaced) {
        ScopedPhase phase(ProfilePhase::Factorization);
        copyValues(lower);
        replaced_ = ldlt_->factorizeQuasiDefinite(permuted_, signs_, delta);
        return replaced_ >= 0 && replaced_ <= maxReplaced;
    }
    /// Whether the last factorization replaced a pivot (its solves need refining).
    bool perturbed() const { return replaced_ > 0; }
    Vec solve(const Vec& b) const {
        Vec x(b.size());
        solveInto(b, x);
        return x;
    }
    /// x = K^-1 b (x sized as b; it may be b itself).
    void solveInto(const Vec& b, Vec& x) const {
        ScopedPhase phase(ProfilePhase::LinearSolves);
        work_ = perm_ * b;
        ldlt_->solveInPlace(work_);
        x = perm_.transpose() * work_;
    }

private:
    void copyValues(const SpMat& lower) {
        const double* from = lower.valuePtr();
        double* to = permuted_.valuePtr();
        for (size_t k = 0; k < source_.size(); ++k) to[k] = from[source_[k]];
    }

    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm_;
    SpMat permuted_;
    std::vector<int> source_;
    std::optional<StaticLdlt> ldlt_; ///< of permuted_ (its upper triangle)
    int columns_ = 0;
    std::vector<signed char> signs_; ///< each permuted pivot's sign
    int replaced_ = 0;               ///< pivots the last factorization replaced
    mutable Vec work_;               ///< a solve's right-hand side, permuted
};

} // namespace

/// The last pattern's analysis: the lower triangle's column starts and row indices, with the
/// LDL' analysed (and its storage) for it. One pattern only: a run's LPs come in long stretches
/// of one pattern (the ascent's, then the polish's), and each kept factor is the size of an
/// LP's (at m = 800 about 5 MB), so a second one would cost more memory than it saves time.
class InteriorPointCache {
public:
    std::shared_ptr<PermutedLdlt> find(const SpMat& lower, int columns) const {
        return ldlt_ && ldlt_->columns() == columns && samePattern(lower) ? ldlt_ : nullptr;
    }
    void keep(const SpMat& lower, std::shared_ptr<PermutedLdlt> ldlt) {
        outer_.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + lower.outerSize() + 1);
        inner_.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
        ldlt_ = std::move(ldlt);
    }
    /// Drops the kept analysis (its storage freed before the next one is built).
    void forget() { ldlt_.reset(); }

private:
    bool samePattern(const SpMat& a) const {
        return static_cast<size_t>(a.outerSize()) + 1 == outer_.size() &&
               static_cast<size_t>(a.nonZeros()) == inner_.size() &&
               std::equal(outer_.begin(), outer_.end(), a.outerIndexPtr()) &&
               std::equal(inner_.begin(), inner_.end(), a.innerIndexPtr());
    }
    std::vector<int> outer_, inner_;
    std::shared_ptr<PermutedLdlt> ldlt_;
};

std::shared_ptr<InteriorPointCache> newInteriorPointCache() {
    return std::make_shared<InteriorPointCache>();
}

namespace {

StandardForm toStandardForm(const LinearProgram& lp) {
    StandardForm f;
    f.nOriginal = lp.columns();
    std::vector<double> lo(lp.columnLower), up(lp.columnUpper), c(lp.objective);
    f.objectiveSign = lp.maximize ? -1.0 : 1.0;
    for (double& v : c) v *= f.objectiveSign;
    std::vector<double> b;
    int n = f.nOriginal;
    for (const auto& r : lp.rows) {
        const bool l = std::isfinite(r.lower), u = std::isfinite(r.upper);
        f.rowOf.push_back(l || u ? static_cast<int>(b.size()) : -1);
        if (!l && !u) continue; // constrains nothing (lp_solve's wrapper skips it too)
        const int row = static_cast<int>(b.size());
        double shift = 0.0; // fixed columns move to the right-hand side
        for (size_t k = 0; k < r.index.size(); ++k) {
            if (r.value[k] == 0.0) continue;
            const auto col = static_cast<size_t>(r.index[k]);
            if (lo[col] == up[col])
                shift += r.value[k] * lo[col];
            else
                f.entries.emplace_back(row, r.index[k], r.value[k]);
        }
        if (l && u && r.lower == r.upper) {
            b.push_back(r.lower - shift);
        } else {
            f.entries.emplace_back(row, n, -1.0);
            lo.push_back(l ? r.lower - shift : -kInf);
            up.push_back(u ? r.upper - shift : kInf);
            c.push_back(0.0);
            b.push_back(0.0);
            ++n;
        }
    }
    // A fixed column (lower == upper) is out of A now; give it no bounds and no cost, so its
    // Newton row is decoupled, and restore its value at the end.
    for (int j = 0; j < f.nOriginal; ++j)
        if (lo[static_cast<size_t>(j)] == up[static_cast<size_t>(j)]) {
            f.fixed.push_back(j);
            f.fixedValue.push_back(lo[static_cast<size_t>(j)]);
            lo[static_cast<size_t>(j)] = -kInf, up[static_cast<size_t>(j)] = kInf;
            c[static_cast<size_t>(j)] = 0.0;
        }
    f.n = n;
    f.rows = static_cast<int>(b.size());
    f.b = Eigen::Map<Vec>(b.data(), f.rows);
    f.c = Eigen::Map<Vec>(c.data(), n);
    f.lo = Eigen::Map<Vec>(lo.data(), n);
    f.up = Eigen::Map<Vec>(up.data(), n);
    return f;
}

double infNorm(const Vec& v) {
    return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0;
}

/// Right-preconditioned GMRES on K sol = rhs from the given sol, the regularized factorization
/// as preconditioner, at most `maxSteps` Krylov steps, until |rhs - K sol|_2 <= tol. It is the
/// iterative refinement that does not stall: where K is nearly singular (free columns, whose
/// pivot is only the regularization) plain refinement with the regularized factors stops
/// improving at ~1e-9, which leaves the dual residual at 1e-6 absolute and the duality gap
/// uncertifiable; the Krylov space removes the few directions the preconditioner gets wrong.
template <class ApplyK, class Preconditioner>
void refineByGmres(const ApplyK& applyK, const Preconditioner& precondition, const Vec& rhs,
                   Vec& sol, int maxSteps, double tol) {
    Vec r(rhs.size());
    applyK(sol, r);
    r = rhs - r;
    const double beta = r.norm();
    if (beta <= tol || maxSteps <= 0) return;
    std::vector<Vec> V{r / beta}, Z;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(maxSteps + 1, maxSteps);
    Eigen::VectorXd coef;
    for (int k = 0; k < maxSteps; ++k) {
        Z.push_back(precondition(V[static_cast<size_t>(k)]));
        Vec w(rhs.size());
        applyK(Z.back(), w);
        for (int i = 0; i <= k; ++i) { // modified Gram-Schmidt
            H(i, k) = w.dot(V[static_cast<size_t>(i)]);
            w -= H(i, k) * V[static_cast<size_t>(i)];
        }
        H(k + 1, k) = w.norm();
        Eigen::VectorXd g = Eigen::VectorXd::Zero(k + 2);
        g(0) = beta;
        const auto Hk = H.topLeftCorner(k + 2, k + 1);
        coef = Hk.colPivHouseholderQr().solve(g);
        if ((g - Hk * coef).norm() <= tol || H(k + 1, k) <= 1e-14 * beta) break;
        V.push_back(w / H(k + 1, k));
    }
    for (int i = 0; i < coef.size(); ++i) sol += coef(i) * Z[static_cast<size_t>(i)];
}

/// The cost side of the equilibration, downward only: a column whose cost exceeds its largest
/// constraint coefficient (1 after Ruiz) is scaled down until it does not, by at most
/// `maxScaleDown`. Why: the costs are divided by their largest, so a penalty column (the
/// clearance rows' elastic slacks cost 1e3 per metre, the end errors' 10, against m_L's 1
/// and the torque rates' 1e-4) would leave every other cost, and the duals, 1e3 times smaller
/// against the linear solves' relative accuracy; the torque-rate columns' reduced costs then
/// carry errors that the certificate counts as gap. A scaled column keeps its bounds (0 and
/// infinity) and the problem stays the same. The limit: a slack that is positive at the
/// optimum (the elastic LPs) takes values 1/scale times its size.
void capCosts(SpMat& A, const Vec& cost, Vec& C, double maxScaleDown) {
    for (int j = 0; j < A.outerSize(); ++j) {
        double coefficient = 0.0;
        for (SpMat::InnerIterator it(A, j); it; ++it)
            coefficient = std::max(coefficient, std::abs(it.value()));
        const double scaledCost = std::abs(cost(j) * C(j));
        if (coefficient == 0.0 || scaledCost <= coefficient) continue;
        const double s = std::max(1.0 / maxScaleDown, coefficient / scaledCost);
        C(j) *= s;
        for (SpMat::InnerIterator it(A, j); it; ++it) it.valueRef() *= s;
    }
}

/// How far a certificate is from passing: its worst figure against its tolerance (<= 1: passed;
/// infinite where a figure is not finite).
double certificateShortfall(const LpCertificate& c, const LpOptions& o) {
    const double worst =
        std::max({c.primalResidual / o.certificatePrimalTolerance,
                  c.dualResidual / o.certificateDualTolerance, c.gap / o.certificateGapTolerance});
    return std::isfinite(worst) ? worst : kInf;
}

/// Largest step in (0, 1] keeping v + a sign dv >= 0 for the entries in `idx` (sign +-1).
double maxStep(const std::vector<int>& idx, const Vec& v, const Vec& dv, double sign = 1.0) {
    double a = 1.0;
    for (int i : idx) {
        const double d = sign * dv(i);
        if (d < 0.0) a = std::min(a, -v(i) / d);
    }
    return a;
}

// The products of the iterations without temporaries, each in the order of the Eigen
// expression it replaces (SparseDenseProduct.h, and the rule that evaluates dst = u +- A v as
// dst = u, dst += +-A v), so that every result is the same to the last bit: A v column by
// column, each entry added into its row; A' v column by column, each column's sum from zero.

/// out += alpha A x (alpha 1 or -1).
void addProduct(const SpMat& A, const double* x, double alpha, double* out) {
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const double* value = A.valuePtr();
    for (int j = 0; j < A.outerSize(); ++j) {
        const double xj = alpha * x[j];
        for (int p = outer[j]; p < outer[j + 1]; ++p) out[inner[p]] += value[p] * xj;
    }
}
/// out = A x.
void multiply(const SpMat& A, const double* x, double* out) {
    std::fill(out, out + A.rows(), 0.0);
    addProduct(A, x, 1.0, out);
}
/// A's column j times y.
double columnTimes(const SpMat& A, int j, const double* y) {
    const int* inner = A.innerIndexPtr();
    const double* value = A.valuePtr();
    double t = 0.0;
    for (int p = A.outerIndexPtr()[j]; p < A.outerIndexPtr()[j + 1]; ++p)
        t += value[p] * y[inner[p]];
    return t;
}

/// The loop's measures of an iterate, on the scaled problem.
struct Measures {
    double pres = 0, dres = 0, gap = 0; ///< primal and dual residual, gap (see measure())
    double comp = 0, mu = 0;            ///< complementarity s'z and its mean
    bool finite() const { return std::isfinite(pres) && std::isfinite(dres) && std::isfinite(gap); }
};

/// Why the loop ended without an answer.
struct Failure {
    LpStatus status;
    std::string message;
};

/// One solve: the problem in standard form, shifted, scaled and assembled once, then the
/// predictor-corrector iterations, the end corrections and the answer in the LP's own terms.
/// The members are the run's workspace; each step is one method.
class InteriorPointRun {
public:
    InteriorPointRun(const LinearProgram& lp, const LpOptions& options,
                     const std::atomic<bool>* cancel)
        : lp_(lp), options_(options), t_(options.interiorPoint), cancel_(cancel),
          t0_(std::chrono::steady_clock::now()) {}

    LpSolution solve() {
        if (auto bad = setUp()) return finishWith(std::move(*bad));
        if (auto failed = [&] {
                ScopedPhase phase(ProfilePhase::IpIterations);
                return iterate();
            }())
            return finishWith(std::move(*failed));
        out_.iterations = iter_;
        const bool certified = certifyAnswer();
        out_.reducedCosts = reducedCostsOf(lp_, out_.rowDuals);
        if (!certified)
            return finishWith(
                {LpStatus::Uncertified, "interior point: converged by its own measures, but " +
                                            out_.certificate.describe()});
        return finishWith({LpStatus::Optimal, ""});
    }

private:
    /// The problem in standard form, shifted, measured, scaled and assembled, and the starting
    /// point; a failure if the LP cannot be solved as given.
    std::optional<Failure> setUp() {
        ScopedPhase phase(ProfilePhase::LpSetup);
        if (auto bad = checkColumns()) return bad;
        form_ = toStandardForm(lp_);
        shiftToReference();
        measureInStepUnits();
        if (auto bad = checkStandardForm()) return bad;
        scale();
        assembleAugmented();
        startingPoint();
        return std::nullopt;
    }
    LpSolution finishWith(Failure end) {
        out_.status = end.status;
        out_.message = std::move(end.message);
        out_.seconds = elapsed();
        return out_;
    }
    double elapsed() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }

    std::optional<Failure> checkColumns() const {
        for (size_t j = 0; j < lp_.objective.size(); ++j)
            if (!std::isfinite(lp_.objective[j]) || std::isnan(lp_.columnLower[j]) ||
                std::isnan(lp_.columnUpper[j]))
                return Failure{LpStatus::Failed, "interior point: column " + std::to_string(j + 1) +
                                                     " has a non-finite cost or a NaN bound"};
        return std::nullopt;
    }
    std::optional<Failure> checkStandardForm() const {
        for (int j = 0; j < form_.n; ++j)
            if (form_.lo(j) > form_.up(j))
                return Failure{LpStatus::Infeasible,
                               "interior point: lower bound above upper bound on column " +
                                   std::to_string(j + 1)};
        for (const auto& t : form_.entries)
            if (!std::isfinite(t.value()))
                return Failure{LpStatus::Failed, "interior point: non-finite coefficient in row " +
                                                     std::to_string(t.row() + 1)};
        return std::nullopt;
    }

    /// x = xref + d, with a range row's w referenced at its row activity: the method's
    /// accuracy is then relative to the change, not to the size of the variables.
    void shiftToReference() {
        StandardForm& f = form_;
        xref_ = Vec::Zero(f.n);
        if (lp_.reference.size() != lp_.objective.size()) return;
        for (int j = 0; j < f.nOriginal; ++j) {
            const double v = lp_.reference[static_cast<size_t>(j)];
            xref_(j) = std::isfinite(v) ? v : 0.0;
        }
        for (size_t k = 0; k < f.fixed.size(); ++k) xref_(f.fixed[k]) = 0.0; // out of A
        std::vector<double> act(static_cast<size_t>(f.rows), 0.0);
        for (const auto& t : f.entries)
            if (t.col() < f.nOriginal)
                act[static_cast<size_t>(t.row())] += t.value() * xref_(t.col());
        for (const auto& t : f.entries)
            if (t.col() >= f.nOriginal) xref_(t.col()) = act[static_cast<size_t>(t.row())];
        for (const auto& t : f.entries) f.b(t.row()) -= t.value() * xref_(t.col());
        f.lo -= xref_, f.up -= xref_;
    }
    /// The change measured in units of its expected size, so that the method's relative
    /// accuracy applies to the step (a polish step of 1e-9 is resolved to 1e-17, not to 1e-9);
    /// the primal tolerance follows (InteriorPointTunables::primalTarget).
    void measureInStepUnits() {
        const bool referenced = lp_.reference.size() == lp_.objective.size();
        stepUnit_ = lp_.referenceStep > 0 && referenced ? lp_.referenceStep : 1.0;
        form_.b /= stepUnit_, form_.lo /= stepUnit_, form_.up /= stepUnit_;
        tol_ = std::min(1e-6, std::max(1e-9, t_.primalTarget / stepUnit_));
        dualTol_ = options_.tight ? t_.tightDualTolerance : t_.dualTolerance;
        gapTol_ = options_.tight ? t_.tightGapTolerance : t_.gapTolerance;
    }

    /// Ruiz equilibration (x = C xs, rows R) until every row and column of A has an infinity
    /// norm near 1, then the costs capped (capCosts); bounds and costs follow, the costs
    /// divided by their largest.
    void scale() {
        const StandardForm& f = form_;
        mr_ = f.rows, n_ = f.n;
        A_.resize(mr_, n_);
        A_.setFromTriplets(f.entries.begin(), f.entries.end());
        A_.makeCompressed();
        R_ = Vec::Ones(mr_), C_ = Vec::Ones(n_);
        for (int pass = 0; pass < t_.ruizPasses; ++pass)
            if (ruizPass() < t_.ruizTolerance) break;
        capCosts(A_, f.c, C_, t_.maxCostScaleDown);
        b_ = R_.cwiseProduct(f.b), c_ = C_.cwiseProduct(f.c);
        lo_ = f.lo.cwiseQuotient(C_), up_ = f.up.cwiseQuotient(C_);
        cScale_ = std::max(1.0, infNorm(c_));
        c_ /= cScale_;
        bScale_ = std::max(1.0, infNorm(b_));
        for (int j = 0; j < n_; ++j) {
            if (std::isfinite(lo_(j))) hasLo_.push_back(j);
            if (std::isfinite(up_(j))) hasUp_.push_back(j);
        }
        nComp_ = static_cast<int>(hasLo_.size() + hasUp_.size());
    }
    /// One pass of Ruiz's scaling; returns the largest change of a factor.
    double ruizPass() {
        Vec rn = Vec::Zero(mr_), cn = Vec::Zero(n_);
        const int* outer = A_.outerIndexPtr();
        const int* inner = A_.innerIndexPtr();
        double* value = A_.valuePtr();
        for (int k = 0; k < n_; ++k) {
            double c = 0.0;
            for (int p = outer[k]; p < outer[k + 1]; ++p) {
                const double v = std::abs(value[p]);
                rn(inner[p]) = std::max(rn(inner[p]), v);
                c = std::max(c, v);
            }
            cn(k) = c;
        }
        double worst = 0.0;
        for (int i = 0; i < mr_; ++i) {
            const double s = rn(i) > 0 ? 1.0 / std::sqrt(rn(i)) : 1.0;
            R_(i) *= s, rn(i) = s, worst = std::max(worst, std::abs(1.0 - s));
        }
        for (int j = 0; j < n_; ++j) {
            const double s = cn(j) > 0 ? 1.0 / std::sqrt(cn(j)) : 1.0;
            C_(j) *= s, cn(j) = s, worst = std::max(worst, std::abs(1.0 - s));
        }
        for (int k = 0; k < n_; ++k)
            for (int p = outer[k]; p < outer[k + 1]; ++p) value[p] *= rn(inner[p]) * cn(k);
        return worst;
    }

    /// The lower triangle of [-(Theta^-1 + rho) A'; A delta], its pattern fixed, the positions
    /// of its diagonal, and its ordering and symbolic factorization, computed once.
    void assembleAugmented() {
        const int N = n_ + mr_;
        std::vector<Eigen::Triplet<double>> t;
        t.reserve(static_cast<size_t>(A_.nonZeros() + N));
        for (int j = 0; j < N; ++j) t.emplace_back(j, j, 1.0);
        for (int k = 0; k < A_.outerSize(); ++k)
            for (SpMat::InnerIterator it(A_, k); it; ++it)
                t.emplace_back(n_ + it.row(), k, it.value());
        K_.resize(N, N);
        K_.setFromTriplets(t.begin(), t.end());
        K_.makeCompressed();
        diagPos_.resize(static_cast<size_t>(N));
        for (int j = 0; j < N; ++j)
            for (int p = K_.outerIndexPtr()[j]; p < K_.outerIndexPtr()[j + 1]; ++p)
                if (K_.innerIndexPtr()[p] == j) diagPos_[static_cast<size_t>(j)] = p;
        // the pattern's ordering and symbolic factorization: the run's earlier LP's, if it had it
        const auto& cache = options_.interiorPointCache;
        ldlt_ = cache ? cache->find(K_, n_) : nullptr;
        if (!ldlt_) {
            if (cache) cache->forget();
            ldlt_ = std::make_shared<PermutedLdlt>(K_, n_);
            if (cache) cache->keep(K_, ldlt_);
        }
        rhs_.resize(N), sol_.resize(N), res_.resize(N);
    }
    /// Sets the diagonal of K: -(columnTerm + primalReg) on the columns (primalReg 0: the column
    /// term as it is, its zeros keeping their sign), dualReg on the rows.
    void setDiagonal(const Vec& columnTerm, double primalReg, double dualReg) {
        double* kv = K_.valuePtr();
        for (int j = 0; j < n_; ++j)
            kv[diagPos_[static_cast<size_t>(j)]] =
                -(primalReg == 0.0 ? columnTerm(j) : columnTerm(j) + primalReg);
        for (int i = 0; i < mr_; ++i) kv[diagPos_[static_cast<size_t>(n_ + i)]] = dualReg;
    }

    /// The reference point (x = 0 here) moved inside the bounds, at least min(1, half the
    /// width) where both are finite; bound duals 1, row duals 0.
    void startingPoint() {
        x_.resize(n_), y_ = Vec::Zero(mr_), zl_ = Vec::Zero(n_), zu_ = Vec::Zero(n_);
        for (int j = 0; j < n_; ++j) {
            const bool l = std::isfinite(lo_(j)), u = std::isfinite(up_(j));
            if (l && u)
                x_(j) = std::clamp(0.0, lo_(j) + std::min(1.0, 0.5 * (up_(j) - lo_(j))),
                                   up_(j) - std::min(1.0, 0.5 * (up_(j) - lo_(j))));
            else if (l)
                x_(j) = std::max(lo_(j) + 1.0, 0.0);
            else if (u)
                x_(j) = std::min(up_(j) - 1.0, 0.0);
            else
                x_(j) = 0.0;
        }
        for (int j : hasLo_) zl_(j) = 1.0;
        for (int j : hasUp_) zu_(j) = 1.0;
        sl_ = Vec::Zero(n_), su_ = Vec::Zero(n_), theta_.resize(n_);
        dx_.resize(n_), dy_.resize(mr_), dzl_ = Vec::Zero(n_), dzu_ = Vec::Zero(n_);
        rp_.resize(mr_), rd_.resize(n_), rl_ = Vec::Zero(n_), ru_ = Vec::Zero(n_);
        ax_.resize(mr_), aty_.resize(n_);
        xPrev_ = x_, yPrev_ = y_, zlPrev_ = zl_, zuPrev_ = zu_;
    }

    /// Mehrotra's predictor-corrector until the loop's measures and the certificate pass (or
    /// an iterate is accepted at a stall or at the cap); nullopt: out_ or the iterate holds the
    /// answer.
    std::optional<Failure> iterate() {
        Measures last{kInf, kInf, kInf, kInf, 0.0};
        for (;; ++iter_) {
            if (auto stop = interrupted()) return stop;
            const Measures now = measure();
            if (now.finite() && now.dres < dualTol_ && now.gap < gapTol_ &&
                now.pres < t_.correctablePrimal && finishesHere(now))
                return std::nullopt;
            if (!now.finite() || now.mu < 1e-300 || (iter_ > 0 && now.comp > 1e3 * last.comp)) {
                // Rounding has stalled the method at the boundary: the last finite iterate is
                // the answer if it is nearly converged, else the caller falls back to a simplex.
                x_ = xPrev_, y_ = yPrev_, zl_ = zlPrev_, zu_ = zuPrev_;
                if (nearlyConverged(last) && correctPrimal() < tol_) return std::nullopt;
                return Failure{LpStatus::NumericalFailure, "interior point: stalled at iteration " +
                                                               std::to_string(iter_) + " (" +
                                                               describe(last) + ")"};
            }
            xPrev_ = x_, yPrev_ = y_, zlPrev_ = zl_, zuPrev_ = zu_;
            last = now;
            if (iter_ >= t_.maxIterations) {
                if (nearlyConverged(now) && correctPrimal() < tol_) return std::nullopt;
                return Failure{LpStatus::Failed, "interior point: no convergence in " +
                                                     std::to_string(t_.maxIterations) +
                                                     " iterations (" + describe(now) + ")"};
            }
            if (infNorm(x_) > t_.divergence || infNorm(y_) > t_.divergence)
                return Failure{LpStatus::Failed, "interior point: the iterates diverge (the LP is "
                                                 "probably infeasible or unbounded)"};
            if (!factorizeNewtonMatrix())
                return Failure{LpStatus::NumericalFailure,
                               "interior point: the augmented system cannot be factorized "
                               "(iteration " +
                                   std::to_string(iter_) + ")"};
            const double sigma = predict(now.mu);
            correct(sigma, now.mu);
        }
    }
    std::optional<Failure> interrupted() const {
        if (cancel_ && cancel_->load(std::memory_order_relaxed))
            return Failure{LpStatus::Cancelled, "interior point: cancelled"};
        if (options_.timeLimitSeconds > 0 && elapsed() > options_.timeLimitSeconds)
            return Failure{LpStatus::Timeout, "interior point: time limit reached"};
        return std::nullopt;
    }
    bool nearlyConverged(const Measures& m) const {
        return m.pres < t_.correctablePrimal && m.dres < t_.nearlyConverged * dualTol_ &&
               m.gap < t_.nearlyConverged * gapTol_;
    }
    static std::string describe(const Measures& m) {
        return "primal residual " + formatted("%.2e", m.pres) + ", dual residual " +
               formatted("%.2e", m.dres) + ", gap " + formatted("%.2e", m.gap);
    }

    /// The residuals r_p = b - A x and r_d = c - A'y - z_l + z_u, relative to the size of the
    /// terms that make them up (rounding in A'y or A x is the floor the method can reach), and
    /// the gap in the LP's own units: the costs span 1 (m_L) to 1e4 (elastic slacks), so a gap
    /// relative to the scaled costs would leave m_L accurate to 1e-5 only. It is the
    /// complementarity, which equals c'x - (b'y + lo'z_l - up'z_u) up to the residual terms
    /// y'r_p and r_d'x that the residual tolerances bound.
    Measures measure() {
        Measures m;
        slacks();
        residuals();
        // the sizes the residuals are measured against, from them: |A x| and |A'y| to rounding,
        // without the products again
        ax_ = b_ - rp_, aty_ = c_ - rd_ - zl_ + zu_;
        for (int j : hasLo_) m.comp += sl_(j) * zl_(j);
        for (int j : hasUp_) m.comp += su_(j) * zu_(j);
        m.mu = nComp_ > 0 ? m.comp / nComp_ : 0.0;
        const double pobj = c_.dot(x_);
        m.pres = infNorm(rp_) / (1.0 + std::max(bScale_, infNorm(ax_)));
        m.dres = infNorm(rd_) /
                 (1.0 + std::max({infNorm(c_), infNorm(aty_), infNorm(zl_), infNorm(zu_)}));
        m.gap = m.comp * cScale_ / (1.0 + std::abs(pobj) * cScale_);
        return m;
    }
    /// r_p = b - A x and r_d = c - A'y - z_l + z_u.
    void residuals() {
        rp_ = b_;
        addProduct(A_, x_.data(), -1.0, rp_.data());
        dualResidual();
    }
    /// r_d = c - A'y - z_l + z_u.
    void dualResidual() {
        for (int j = 0; j < n_; ++j)
            rd_(j) = ((c_(j) - (0.0 + columnTimes(A_, j, y_.data()))) - zl_(j)) + zu_(j);
    }
    void slacks() {
        for (int j : hasLo_) sl_(j) = x_(j) - lo_(j);
        for (int j : hasUp_) su_(j) = up_(j) - x_(j);
    }

    /// The loop's measures pass: the primal correction, then the certificate; where it fails,
    /// the dual correction with GMRES-refined directions from now on, for at most
    /// InteriorPointTunables::certificateIterations tries. False: not yet, iterate on (from
    /// the iterate as it was).
    bool finishesHere(const Measures& now) {
        const Vec keep = x_;
        if (now.pres < tol_ || correctPrimal() < tol_) {
            extracted_ = true;
            if (extractAnswer()) return true;
            krylov_ = true;
            const Vec keepY = y_;
            correctDual();
            if (extractAnswer() || ++certificateTries_ > t_.certificateIterations) return true;
            y_ = keepY;
        }
        extracted_ = false;
        x_ = keep;
        return false;
    }

    /// Theta = Z_l / S_l + Z_u / S_u into K, factorized with the regularization.
    bool factorizeNewtonMatrix() {
        for (int j = 0; j < n_; ++j) theta_(j) = 0.0;
        for (int j : hasLo_) theta_(j) += zl_(j) / sl_(j);
        for (int j : hasUp_) theta_(j) += zu_(j) / su_(j);
        return factorizeRegularized() != 0.0;
    }
    /// K with Theta and the regularization rho = delta factorized. A pivot that rounding near
    /// the end (where Theta spans 1e-10..1e10) leaves zero or of the wrong sign is replaced by
    /// the regularization of its sign, in that pivot only: the factors are then those of K plus
    /// a diagonal of rank r (r pivots replaced), which r + 1 GMRES steps remove (solveRefined).
    /// A 100x stronger regularization of every pivot, as on any zero pivot before, biased every
    /// later direction by ~1e-8 that the refinement did not remove, and the free columns'
    /// reduced costs (the torques') stalled at that level, which the certificate counts as gap
    /// (the crate scene's failures, docs/benchmarks.md). More replaced pivots than the GMRES
    /// steps can remove, or a pivot that is not finite, retry with the 100x stronger one.
    /// Returns the regularization used, 0 if none worked.
    double factorizeRegularized() {
        for (int attempt = 0; attempt <= t_.regularizationRetries; ++attempt) {
            const double reg = t_.regularization * std::pow(100.0, attempt);
            setDiagonal(theta_, reg, reg);
            if (factorizeAt(reg)) return reg;
        }
        return 0.0;
    }

    /// The polish LPs (LpOptions::tight) keep the plain factorization, a zero pivot retrying
    /// with the 100x stronger regularization: at m = 800 their late iterations replace hundreds
    /// of pivots, more than GMRES corrects, and the stronger regularization answered them
    /// better (docs/benchmarks.md).
    bool factorizeAt(double reg) {
        return options_.tight ? ldlt_->factorize(K_)
                              : ldlt_->factorizeQuasiDefinite(K_, reg, t_.krylovSteps - 1);
    }

    /// The affine-scaling direction; returns the centring parameter sigma = (mu_aff / mu)^3.
    double predict(double mu) {
        for (int j : hasLo_) rl_(j) = -sl_(j) * zl_(j);
        for (int j : hasUp_) ru_(j) = -su_(j) * zu_(j);
        newton(0);
        const double ap = primalStep(), ad = dualStep();
        double muAff = 0.0;
        for (int j : hasLo_) muAff += (sl_(j) + ap * dx_(j)) * (zl_(j) + ad * dzl_(j));
        for (int j : hasUp_) muAff += (su_(j) - ap * dx_(j)) * (zu_(j) + ad * dzu_(j));
        muAff = nComp_ > 0 ? muAff / nComp_ : 0.0;
        return mu > 0 ? std::pow(std::clamp(muAff / mu, 0.0, 1.0), 3) : 0.0;
    }
    /// The corrector, centring plus Mehrotra's second-order term, and the step along it,
    /// `stepFraction` of the way to the boundary.
    void correct(double sigma, double mu) {
        for (int j : hasLo_) rl_(j) = sigma * mu - sl_(j) * zl_(j) - dx_(j) * dzl_(j);
        for (int j : hasUp_) ru_(j) = sigma * mu - su_(j) * zu_(j) + dx_(j) * dzu_(j);
        newton(t_.refinements);
        const double ap = std::min(1.0, t_.stepFraction * primalStep());
        const double ad = std::min(1.0, t_.stepFraction * dualStep());
        x_ += ap * dx_;
        y_ += ad * dy_;
        for (int j : hasLo_) zl_(j) += ad * dzl_(j);
        for (int j : hasUp_) zu_(j) += ad * dzu_(j);
    }
    double primalStep() const {
        return std::min(maxStep(hasLo_, sl_, dx_), maxStep(hasUp_, su_, dx_, -1.0));
    }
    double dualStep() const {
        return std::min(maxStep(hasLo_, zl_, dzl_), maxStep(hasUp_, zu_, dzu_));
    }

    /// The Newton system for the right-hand sides (r_d, r_p, r_l, r_u) solved and refined;
    /// dx, dy, dz_l, dz_u from it.
    void newton(int refinements) {
        const int n = n_, mr = mr_;
        rhs_.head(n) = rd_;
        for (int j : hasLo_) rhs_(j) -= rl_(j) / sl_(j);
        for (int j : hasUp_) rhs_(j) += ru_(j) / su_(j);
        rhs_.tail(mr) = rp_;
        solveRefined(refinements);
        dx_ = sol_.head(n);
        dy_ = sol_.tail(mr);
        for (int j : hasLo_) dzl_(j) = (rl_(j) - zl_(j) * dx_(j)) / sl_(j);
        for (int j : hasUp_) dzu_(j) = (ru_(j) + zu_(j) * dx_(j)) / su_(j);
    }
    /// sol = K^-1 rhs, refined: by GMRES once the certificate has failed or where the
    /// factorization replaced a pivot (a low-rank error of the preconditioner, which Krylov
    /// steps remove and plain refinement need not), else by plain iteration.
    void solveRefined(int refinements) {
        ldlt_->solveInto(rhs_, sol_);
        if (krylov_ || ldlt_->perturbed())
            refineByGmres([&](const Vec& v, Vec& o) { applyK(v, o); },
                          [&](const Vec& v) { return ldlt_->solve(v); }, rhs_, sol_, t_.krylovSteps,
                          t_.refineTolerance * (1.0 + rhs_.norm()));
        else
            refineByIteration(rhs_, refinements);
    }
    /// The unregularized matrix times v.
    void applyK(const Vec& v, Vec& o) const {
        const double* vy = v.data() + n_;
        for (int j = 0; j < n_; ++j) o(j) = -(theta_(j) * v(j)) + columnTimes(A_, j, vy);
        multiply(A_, v.data(), o.data() + n_);
    }
    /// Plain iterative refinement against the unregularized system, while it pays: it stops
    /// once converged or stalled.
    void refineByIteration(const Vec& target, int refinements) {
        double last = kInf;
        for (int it = 0; it < refinements; ++it) {
            applyK(sol_, res_);
            res_ = target - res_;
            const double r = infNorm(res_);
            if (r <= t_.refineTolerance * (1.0 + infNorm(target)) || r > 0.25 * last) break;
            last = r;
            ldlt_->solveInto(res_, res_);
            sol_ += res_;
        }
    }

    /// Primal correction at the end: the smallest weighted change that makes A x = b hold to
    /// rounding, with the columns at a bound (slack below its multiplier) held nearly fixed.
    /// Near mu = 0 the Newton systems are too ill-conditioned to bring A x - b below ~1e-9 on
    /// their own, and the ILP's polish needs its linearized Euler steps exact to ~1e-12.
    /// Returns the primal residual reached.
    double correctPrimal() {
        const double heldFixed = 1e12; // Theta of a column at a bound
        double pr = kInf, prevPr = kInf;
        for (int round = 0; round < 12; ++round, prevPr = pr) {
            ax_ = A_ * x_;
            rp_ = b_ - ax_;
            pr = infNorm(rp_) / (1.0 + std::max(bScale_, infNorm(ax_)));
            if (pr < 1e-2 * tol_ || pr > 0.9 * prevPr) break; // done, or no longer converging
            for (int j = 0; j < n_; ++j) theta_(j) = 1.0;
            for (int j : hasLo_)
                if (x_(j) - lo_(j) < zl_(j)) theta_(j) = heldFixed;
            for (int j : hasUp_)
                if (up_(j) - x_(j) < zu_(j)) theta_(j) = heldFixed;
            setDiagonal(theta_, 0.0, 1e-12);
            if (!ldlt_->factorize(K_)) break;
            rhs_.head(n_).setZero();
            rhs_.tail(mr_) = rp_;
            ldlt_->solveInto(rhs_, sol_);
            for (int it = 0; it < 3; ++it) {
                applyK(sol_, res_);
                res_ = rhs_ - res_;
                ldlt_->solveInto(res_, res_);
                sol_ += res_;
            }
            x_ += sol_.head(n_);
        }
        return pr;
    }
    /// Dual correction at the end, the counterpart of the primal one: the row duals moved by
    /// one Newton step on the dual residual alone (r_p = 0, no centring), taken in full. Near
    /// mu = 0 the dual steps are cut short by the bounds on z, and the residual of the columns
    /// between their bounds (whose multiplier must vanish) stalls at ~1e-8 absolute; times a
    /// distance of 10-40 to the bound that is a duality gap of 1e-6 that the certificate sees.
    /// The full step removes it; only y is kept (the certificate rebuilds the reduced costs).
    void correctDual() {
        slacks();
        dualResidual();
        // (the primal correction may have put a column on its bound, or a hair past it: it
        // counts as at the bound, Theta 1e20, no weight in the least squares below)
        const double atBound = 1e20;
        for (int j = 0; j < n_; ++j) theta_(j) = 0.0;
        for (int j : hasLo_) theta_(j) += sl_(j) > 0 ? std::min(zl_(j) / sl_(j), atBound) : atBound;
        for (int j : hasUp_) theta_(j) += su_(j) > 0 ? std::min(zu_(j) / su_(j), atBound) : atBound;
        // The regularized system is the right one here, not a stand-in for the exact one: with
        // dx eliminated it is the weighted least-squares problem
        //     min |D^(1/2) (A'dy - r_d)|^2 + delta |dy|^2,   D = 1 / (Theta + rho),
        // which removes r_d on the columns between their bounds (Theta << rho, weight 1/rho)
        // and leaves it, as reduced cost, on the columns at a bound (Theta >> rho).
        const double reg = factorizeRegularized();
        if (reg == 0.0) return;
        auto applyRegularized = [&](const Vec& v, Vec& o) {
            o.head(n_) = -(theta_.array() + reg).matrix().cwiseProduct(v.head(n_)) +
                         A_.transpose() * v.tail(mr_);
            o.tail(mr_) = A_ * v.head(n_) + reg * v.tail(mr_);
        };
        rhs_.head(n_) = rd_;
        rhs_.tail(mr_).setZero();
        ldlt_->solveInto(rhs_, sol_);
        refineByGmres(
            applyRegularized, [&](const Vec& v) { return ldlt_->solve(v); }, rhs_, sol_, 3,
            t_.refineTolerance * (1.0 + rhs_.norm()));
        if (sol_.tail(mr_).allFinite()) y_ += sol_.tail(mr_); // (a pivot can overflow at mu = 0)
    }

    /// The answer in the LP's own terms: x unscaled, unshifted and clipped into its bounds (the
    /// iterate is inside them up to rounding), the fixed columns restored; the row duals
    /// y = cScale R y_s (the step unit scales x, not y) in the LP's own sense; and the
    /// certificate, which trusts none of the scaled measures of the loop. Returns whether it
    /// passed.
    bool extractAnswer() {
        ScopedPhase phase(ProfilePhase::Certificate); // (the answer in the LP's terms, certified)
        const StandardForm& f = form_;
        out_.x.resize(static_cast<size_t>(f.nOriginal));
        double obj = 0.0;
        for (int j = 0; j < f.nOriginal; ++j) {
            double v = x_(j) * C_(j);
            v = std::clamp(v, f.lo(j), f.up(j)) * stepUnit_ + xref_(j);
            out_.x[static_cast<size_t>(j)] = v;
            obj += lp_.objective[static_cast<size_t>(j)] * v;
        }
        for (size_t k = 0; k < f.fixed.size(); ++k) {
            const auto j = static_cast<size_t>(f.fixed[k]);
            obj += lp_.objective[j] * (f.fixedValue[k] - out_.x[j]);
            out_.x[j] = f.fixedValue[k];
        }
        out_.objective = obj;
        out_.rowDuals.assign(lp_.rows.size(), 0.0);
        for (size_t i = 0; i < lp_.rows.size(); ++i)
            if (const int row = f.rowOf[i]; row >= 0)
                out_.rowDuals[i] = f.objectiveSign * cScale_ * R_(row) * y_(row);
        out_.certificate = certifyOptimum(lp_, out_.x, out_.rowDuals, options_);
        return out_.certificate.passed;
    }
    /// An iterate accepted at a stall or at the iteration cap, or one the loop could not
    /// certify, gets the dual correction, kept only while it brings the certificate nearer
    /// passing. Returns whether the answer in out_ is certified.
    bool certifyAnswer() {
        bool certified = extracted_ ? out_.certificate.passed : extractAnswer();
        for (int round = 0; !certified && round < t_.dualCorrectionRounds; ++round) {
            const Vec keepY = y_;
            const LpSolution before = out_;
            correctDual();
            certified = extractAnswer();
            if (!certified && certificateShortfall(out_.certificate, options_) >=
                                  certificateShortfall(before.certificate, options_)) {
                y_ = keepY, out_ = before;
                break;
            }
        }
        return certified;
    }

    const LinearProgram& lp_;
    const LpOptions& options_;
    const InteriorPointTunables& t_;
    const std::atomic<bool>* cancel_;
    const std::chrono::steady_clock::time_point t0_;
    LpSolution out_;

    StandardForm form_;
    Vec xref_;            ///< the reference point (x = xref + stepUnit d)
    double stepUnit_ = 1; ///< the expected size of the change
    double tol_ = 0, dualTol_ = 0, gapTol_ = 0;
    int n_ = 0, mr_ = 0; ///< columns and rows of the standard form
    SpMat A_;            ///< scaled: R A C
    Vec R_, C_, b_, c_, lo_, up_;
    double cScale_ = 1, bScale_ = 1;
    std::vector<int> hasLo_, hasUp_; ///< columns with a finite lower, upper bound
    int nComp_ = 0;                  ///< complementarity pairs
    SpMat K_;                        ///< the augmented matrix's lower triangle
    std::vector<int> diagPos_;
    std::shared_ptr<PermutedLdlt> ldlt_;

    Vec x_, y_, zl_, zu_, sl_, su_, theta_; ///< the iterate, its slacks, Z/S
    Vec dx_, dy_, dzl_, dzu_;               ///< the Newton direction
    Vec rp_, rd_, rl_, ru_, ax_, aty_;      ///< residuals and right-hand sides
    Vec rhs_, sol_, res_;                   ///< the augmented system's vectors
    Vec xPrev_, yPrev_, zlPrev_, zuPrev_;   ///< the last iterate before this one
    bool krylov_ = false;                   ///< refine by GMRES (once the certificate has failed)
    bool extracted_ = false;                ///< out_ holds the answer of the current iterate
    int certificateTries_ = 0;
    int iter_ = 0;
};
} // namespace

LpSolution solveInteriorPoint(const LinearProgram& lp, const LpOptions& options,
                              const std::atomic<bool>* cancel) {
    return InteriorPointRun(lp, options, cancel).solve();
}

} // namespace maxload
