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

#include "ilp/LinearProgram.h"

#include <Eigen/QR>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
    explicit PermutedLdlt(const SpMat& lower) {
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
        ldlt_.analyzePattern(permuted_);
    }
    /// Factorizes `lower` (the pattern given to the constructor); false on a zero pivot.
    bool factorize(const SpMat& lower) {
        const double* from = lower.valuePtr();
        double* to = permuted_.valuePtr();
        for (size_t k = 0; k < source_.size(); ++k) to[k] = from[source_[k]];
        ldlt_.factorize(permuted_);
        return ldlt_.info() == Eigen::Success;
    }
    Vec solve(const Vec& b) const {
        const Vec pb = perm_ * b;
        return perm_.transpose() * Vec(ldlt_.solve(pb));
    }

private:
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm_;
    SpMat permuted_;
    std::vector<int> source_;
    Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::NaturalOrdering<int>> ldlt_;
};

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

std::string sci(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2e", v);
    return buf;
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
/// kMaxCostScaleDown. Why: the costs are divided by their largest, so a penalty column (the
/// clearance rows' elastic slacks cost 1e3 per metre, the end errors' 10, against m_L's 1
/// and the torque rates' 1e-4) would leave every other cost, and the duals, 1e3 times smaller
/// against the linear solves' relative accuracy; the torque-rate columns' reduced costs then
/// carry errors that the certificate counts as gap. A scaled column keeps its bounds (0 and
/// infinity) and the problem stays the same. The limit: a slack that is positive at the
/// optimum (the elastic LPs) takes values 1/scale times its size, and past 100 the primal
/// residual of those LPs no longer converges.
constexpr double kMaxCostScaleDown = 100.0;
void capCosts(SpMat& A, const Vec& cost, Vec& C) {
    for (int j = 0; j < A.outerSize(); ++j) {
        double coefficient = 0.0;
        for (SpMat::InnerIterator it(A, j); it; ++it)
            coefficient = std::max(coefficient, std::abs(it.value()));
        const double scaledCost = std::abs(cost(j) * C(j));
        if (coefficient == 0.0 || scaledCost <= coefficient) continue;
        const double s = std::max(1.0 / kMaxCostScaleDown, coefficient / scaledCost);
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

/// Largest step in (0, 1] keeping v + a dv >= 0 for the entries in `idx`.
double maxStep(const std::vector<int>& idx, const Vec& v, const Vec& dv) {
    double a = 1.0;
    for (int i : idx)
        if (dv(i) < 0.0) a = std::min(a, -v(i) / dv(i));
    return a;
}
} // namespace

LpSolution solveInteriorPoint(const LinearProgram& lp, const LpOptions& options,
                              const std::atomic<bool>* cancel) {
    const auto t0 = std::chrono::steady_clock::now();
    LpSolution out;
    auto finishWith = [&](LpStatus st, std::string msg) {
        out.status = st;
        out.message = std::move(msg);
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return out;
    };
    for (size_t j = 0; j < lp.objective.size(); ++j)
        if (!std::isfinite(lp.objective[j]) || std::isnan(lp.columnLower[j]) ||
            std::isnan(lp.columnUpper[j]))
            return finishWith(LpStatus::Failed, "interior point: column " + std::to_string(j + 1) +
                                                    " has a non-finite cost or a NaN bound");
    StandardForm f = toStandardForm(lp);
    // Shift to the reference point: x = xref + d, with w's reference its row activity.
    Vec xref = Vec::Zero(f.n);
    if (lp.reference.size() == lp.objective.size()) {
        for (int j = 0; j < f.nOriginal; ++j) {
            const double v = lp.reference[static_cast<size_t>(j)];
            xref(j) = std::isfinite(v) ? v : 0.0;
        }
        for (size_t k = 0; k < f.fixed.size(); ++k) xref(f.fixed[k]) = 0.0; // out of A
        std::vector<double> act(static_cast<size_t>(f.rows), 0.0);
        for (const auto& t : f.entries)
            if (t.col() < f.nOriginal)
                act[static_cast<size_t>(t.row())] += t.value() * xref(t.col());
        for (const auto& t : f.entries)
            if (t.col() >= f.nOriginal) xref(t.col()) = act[static_cast<size_t>(t.row())];
        for (const auto& t : f.entries) f.b(t.row()) -= t.value() * xref(t.col());
        f.lo -= xref, f.up -= xref;
    }
    // Measure the change in units of its expected size, so that the method's relative accuracy
    // applies to the step (a polish step of 1e-9 is resolved to 1e-17, not to 1e-9).
    const double stepUnit =
        lp.referenceStep > 0 && lp.reference.size() == lp.objective.size() ? lp.referenceStep : 1.0;
    f.b /= stepUnit, f.lo /= stepUnit, f.up /= stepUnit;
    const int n = f.n, mr = f.rows;
    for (int j = 0; j < n; ++j)
        if (f.lo(j) > f.up(j))
            return finishWith(LpStatus::Infeasible,
                              "interior point: lower bound above upper bound on column " +
                                  std::to_string(j + 1));
    for (const auto& t : f.entries)
        if (!std::isfinite(t.value()))
            return finishWith(LpStatus::Failed, "interior point: non-finite coefficient in row " +
                                                    std::to_string(t.row() + 1));

    SpMat A(mr, n);
    A.setFromTriplets(f.entries.begin(), f.entries.end());
    A.makeCompressed();

    // Ruiz equilibration: rows and columns scaled until every row and column of A has an
    // infinity norm near 1; x = C xs, rows R. Bounds and costs follow.
    Vec R = Vec::Ones(mr), C = Vec::Ones(n);
    for (int pass = 0; pass < 12; ++pass) {
        Vec rn = Vec::Zero(mr), cn = Vec::Zero(n);
        for (int k = 0; k < A.outerSize(); ++k)
            for (SpMat::InnerIterator it(A, k); it; ++it) {
                const double v = std::abs(it.value());
                rn(it.row()) = std::max(rn(it.row()), v);
                cn(it.col()) = std::max(cn(it.col()), v);
            }
        double worst = 0.0;
        for (int i = 0; i < mr; ++i) {
            const double s = rn(i) > 0 ? 1.0 / std::sqrt(rn(i)) : 1.0;
            R(i) *= s, rn(i) = s, worst = std::max(worst, std::abs(1.0 - s));
        }
        for (int j = 0; j < n; ++j) {
            const double s = cn(j) > 0 ? 1.0 / std::sqrt(cn(j)) : 1.0;
            C(j) *= s, cn(j) = s, worst = std::max(worst, std::abs(1.0 - s));
        }
        for (int k = 0; k < A.outerSize(); ++k)
            for (SpMat::InnerIterator it(A, k); it; ++it) it.valueRef() *= rn(it.row()) * cn(k);
        if (worst < 1e-3) break;
    }
    capCosts(A, f.c, C);
    Vec b = R.cwiseProduct(f.b), c = C.cwiseProduct(f.c);
    Vec lo = f.lo.cwiseQuotient(C), up = f.up.cwiseQuotient(C);
    const double cScale = std::max(1.0, infNorm(c));
    c /= cScale;
    const double bScale = std::max(1.0, infNorm(b));

    std::vector<int> hasLo, hasUp, freeCols;
    for (int j = 0; j < n; ++j) {
        if (std::isfinite(lo(j))) hasLo.push_back(j);
        if (std::isfinite(up(j))) hasUp.push_back(j);
        if (!std::isfinite(lo(j)) && !std::isfinite(up(j))) freeCols.push_back(j);
    }
    const int nComp = static_cast<int>(hasLo.size() + hasUp.size());

    // Augmented matrix: lower triangle of [-(Theta^-1 + rho) A'; A delta], pattern fixed.
    const int N = n + mr;
    SpMat K(N, N);
    {
        std::vector<Eigen::Triplet<double>> t;
        t.reserve(static_cast<size_t>(A.nonZeros() + N));
        for (int j = 0; j < N; ++j) t.emplace_back(j, j, 1.0);
        for (int k = 0; k < A.outerSize(); ++k)
            for (SpMat::InnerIterator it(A, k); it; ++it)
                t.emplace_back(n + it.row(), k, it.value());
        K.setFromTriplets(t.begin(), t.end());
        K.makeCompressed();
    }
    std::vector<int> diagPos(static_cast<size_t>(N));
    for (int j = 0; j < N; ++j) {
        for (int p = K.outerIndexPtr()[j]; p < K.outerIndexPtr()[j + 1]; ++p)
            if (K.innerIndexPtr()[p] == j) diagPos[static_cast<size_t>(j)] = p;
    }
    PermutedLdlt ldlt(K);

    // Starting point: the reference point (x = 0 here) moved inside the bounds, duals 1.
    Vec x(n), y = Vec::Zero(mr), zl = Vec::Zero(n), zu = Vec::Zero(n);
    for (int j = 0; j < n; ++j) {
        const bool l = std::isfinite(lo(j)), u = std::isfinite(up(j));
        if (l && u) // the reference (0) pushed at least min(1, half the width) inside
            x(j) = std::clamp(0.0, lo(j) + std::min(1.0, 0.5 * (up(j) - lo(j))),
                              up(j) - std::min(1.0, 0.5 * (up(j) - lo(j))));
        else if (l)
            x(j) = std::max(lo(j) + 1.0, 0.0);
        else if (u)
            x(j) = std::min(up(j) - 1.0, 0.0);
        else
            x(j) = 0.0;
    }
    for (int j : hasLo) zl(j) = 1.0;
    for (int j : hasUp) zu(j) = 1.0;

    const double regularization = 1e-10; // rho and delta (measured best of 1e-13..1e-7)
    // Iterative refinement while it pays: the triangular solves are the largest cost of a run,
    // about twice the factorizations (docs/benchmarks.md).
    const int maxRefine = 3;
    // Once the loop's own measures pass and the certificate does not, the directions are
    // refined by GMRES instead (refineByGmres), at most this many Krylov steps: plain
    // refinement stalls at ~1e-9 there. 30 certified no more LPs than 8 (crate scene); GMRES
    // from the start cost 1.8x the LP time on the default scene at m = 400.
    const int maxKrylov = 8;
    bool krylov = false;
    // The predictor only sets the centring parameter and the corrector's second-order term, so
    // its direction needs no refinement: the corrector's, which moves the iterate, is refined.
    const int kPredictorRefine = 0;
    const double refineTol = 1e-12;
    // Residual tolerances on the scaled problem, the gap in the LP's own units.
    // The primal tolerance is what the ILP's Euler steps need; the dual and gap tolerances only
    // set how close to optimal m_L is (the ascent stops on 2e-4 relative changes; the final
    // answer comes from the polish, run with options.tight).
    // With the change measured in units of the expected step (a polish step of 1e-5), a
    // relative residual of 1e-9 would ask for 1e-14 absolute; 1e-12 absolute is what the ILP
    // needs (its defect target is 1e-10), so the tolerance is relaxed to that, at most 1e-6.
    const double tol = std::min(1e-6, std::max(1e-9, 1e-12 / stepUnit));
    // (Measured at m = 800: 1e-8 and 1e-6 against 1e-9 and 1e-7 save 10 % of the iterations
    // and change the converged m_L by 1e-4 relative, within the stop tolerance.)
    const double dualTol = options.tight ? 1e-9 : 1e-8;
    const double gapTol = options.tight ? 1e-9 : 1e-6;
    const int maxIter = 200;
    Vec sl = Vec::Zero(n), su = Vec::Zero(n), theta(n);
    auto slacks = [&]() {
        for (int j : hasLo) sl(j) = x(j) - lo(j);
        for (int j : hasUp) su(j) = up(j) - x(j);
    };

    // Solve the Newton system for right-hand sides (rd, rp, rl, ru); returns dx, dy, dzl, dzu.
    Vec dx(n), dy(mr), dzl = Vec::Zero(n), dzu = Vec::Zero(n);
    Vec rhs(N), sol(N), res(N);
    auto applyK = [&](const Vec& v, Vec& o) { // the unregularized matrix times v
        o.head(n) = -theta.cwiseProduct(v.head(n)) + A.transpose() * v.tail(mr);
        o.tail(mr) = A * v.head(n);
    };
    // Plain iterative refinement against the unregularized system, while it pays (it stops
    // once converged or stalled).
    auto refineByIteration = [&](const Vec& target, int refinements) {
        double last = kInf;
        for (int it = 0; it < refinements; ++it) {
            applyK(sol, res);
            res = target - res;
            const double r = infNorm(res);
            if (r <= refineTol * (1.0 + infNorm(target)) || r > 0.25 * last) break; // or stalled
            last = r;
            sol += ldlt.solve(res);
        }
    };
    auto newton = [&](const Vec& rd, const Vec& rp, const Vec& rl, const Vec& ru, int refinements) {
        rhs.head(n) = rd;
        for (int j : hasLo) rhs(j) -= rl(j) / sl(j);
        for (int j : hasUp) rhs(j) += ru(j) / su(j);
        rhs.tail(mr) = rp;
        sol = ldlt.solve(rhs);
        if (krylov)
            refineByGmres(
                applyK, [&](const Vec& v) { return ldlt.solve(v); }, rhs, sol, maxKrylov,
                refineTol * (1.0 + rhs.norm()));
        else
            refineByIteration(rhs, refinements);
        dx = sol.head(n);
        dy = sol.tail(mr);
        for (int j : hasLo) dzl(j) = (rl(j) - zl(j) * dx(j)) / sl(j);
        for (int j : hasUp) dzu(j) = (ru(j) + zu(j) * dx(j)) / su(j);
    };

    Vec rp(mr), rd(n), rl = Vec::Zero(n), ru = Vec::Zero(n), ax(mr), aty(n);

    // Primal correction at the end: the smallest weighted change that makes A x = b hold to
    // rounding, with the columns at a bound (slack below its multiplier) held nearly fixed.
    // Near mu = 0 the Newton systems are too ill-conditioned to bring A x - b below ~1e-9 on
    // their own, and the ILP's polish needs its linearized Euler steps exact to ~1e-12.
    auto correctPrimal = [&]() {
        double pr = kInf, prevPr = kInf;
        for (int round = 0; round < 12; ++round, prevPr = pr) {
            ax = A * x;
            rp = b - ax;
            pr = infNorm(rp) / (1.0 + std::max(bScale, infNorm(ax)));
            if (pr < 1e-2 * tol || pr > 0.9 * prevPr) break; // done, or no longer converging
            for (int j = 0; j < n; ++j) theta(j) = 1.0;
            for (int j : hasLo)
                if (x(j) - lo(j) < zl(j)) theta(j) = 1e12;
            for (int j : hasUp)
                if (up(j) - x(j) < zu(j)) theta(j) = 1e12;
            double* kv = K.valuePtr();
            for (int j = 0; j < n; ++j) kv[diagPos[static_cast<size_t>(j)]] = -theta(j);
            for (int i = 0; i < mr; ++i) kv[diagPos[static_cast<size_t>(n + i)]] = 1e-12;
            if (!ldlt.factorize(K)) break;
            rhs.head(n).setZero();
            rhs.tail(mr) = rp;
            sol = ldlt.solve(rhs);
            for (int it = 0; it < 3; ++it) {
                applyK(sol, res);
                res = rhs - res;
                sol += ldlt.solve(res);
            }
            x += sol.head(n);
        }
        return pr;
    };
    // K with Theta and the regularization rho = delta factorized; on a zero pivot (rounding near
    // the end, where Theta spans 1e-10..1e10) retried with a 100x stronger one, up to 1e-2.
    // Returns the regularization used, 0 if none worked.
    auto factorizeRegularized = [&]() {
        for (int attempt = 0; attempt < 5; ++attempt) {
            const double reg = regularization * std::pow(100.0, attempt);
            double* kv = K.valuePtr();
            for (int j = 0; j < n; ++j) kv[diagPos[static_cast<size_t>(j)]] = -(theta(j) + reg);
            for (int i = 0; i < mr; ++i) kv[diagPos[static_cast<size_t>(n + i)]] = reg;
            if (ldlt.factorize(K)) return reg;
        }
        return 0.0;
    };
    // Dual correction at the end, the counterpart of the primal one: the row duals moved by one
    // Newton step on the dual residual alone (r_p = 0, no centring), taken in full. Near
    // mu = 0 the dual steps are cut short by the bounds on z, and the residual of the columns
    // between their bounds (whose multiplier must vanish) stalls at ~1e-8 absolute; times a
    // distance of 10-40 to the bound that is a duality gap of 1e-6 that the certificate sees.
    // The full step removes it; only y is kept (the certificate rebuilds the reduced costs).
    auto correctDual = [&]() {
        slacks();
        rd = c - A.transpose() * y - zl + zu;
        // (the primal correction may have put a column on its bound, or a hair past it: it
        // counts as at the bound, Theta 1e20, no weight in the least squares below)
        const double atBound = 1e20;
        for (int j = 0; j < n; ++j) theta(j) = 0.0;
        for (int j : hasLo) theta(j) += sl(j) > 0 ? std::min(zl(j) / sl(j), atBound) : atBound;
        for (int j : hasUp) theta(j) += su(j) > 0 ? std::min(zu(j) / su(j), atBound) : atBound;
        // The regularized system is the right one here, not a stand-in for the exact one: with
        // dx eliminated it is the weighted least-squares problem
        //     min |D^(1/2) (A'dy - r_d)|^2 + delta |dy|^2,   D = 1 / (Theta + rho),
        // which removes r_d on the columns between their bounds (Theta << rho, weight 1/rho)
        // and leaves it, as reduced cost, on the columns at a bound (Theta >> rho).
        const double reg = factorizeRegularized();
        if (reg == 0.0) return;
        auto applyRegularized = [&](const Vec& v, Vec& o) {
            o.head(n) = -(theta.array() + reg).matrix().cwiseProduct(v.head(n)) +
                        A.transpose() * v.tail(mr);
            o.tail(mr) = A * v.head(n) + reg * v.tail(mr);
        };
        rhs.head(n) = rd;
        rhs.tail(mr).setZero();
        sol = ldlt.solve(rhs);
        refineByGmres(
            applyRegularized, [&](const Vec& v) { return ldlt.solve(v); }, rhs, sol, 3,
            refineTol * (1.0 + rhs.norm()));
        if (sol.tail(mr).allFinite()) y += sol.tail(mr); // (a pivot can overflow at mu = 0)
    };
    // The answer in the LP's own terms: x unscaled, unshifted and clipped into its bounds (the
    // iterate is inside them up to rounding), the fixed columns restored; the row duals
    // y = cScale R y_s (the step unit scales x, not y) in the LP's own sense; and the
    // certificate, which trusts none of the scaled measures of the loop.
    auto extractAnswer = [&]() {
        out.x.resize(static_cast<size_t>(f.nOriginal));
        double obj = 0.0;
        for (int j = 0; j < f.nOriginal; ++j) {
            double v = x(j) * C(j);
            v = std::clamp(v, f.lo(j), f.up(j)) * stepUnit + xref(j);
            out.x[static_cast<size_t>(j)] = v;
            obj += lp.objective[static_cast<size_t>(j)] * v;
        }
        for (size_t k = 0; k < f.fixed.size(); ++k) {
            const auto j = static_cast<size_t>(f.fixed[k]);
            obj += lp.objective[j] * (f.fixedValue[k] - out.x[j]);
            out.x[j] = f.fixedValue[k];
        }
        out.objective = obj;
        out.rowDuals.assign(lp.rows.size(), 0.0);
        for (size_t i = 0; i < lp.rows.size(); ++i)
            if (const int row = f.rowOf[i]; row >= 0)
                out.rowDuals[i] = f.objectiveSign * cScale * R(row) * y(row);
        out.certificate = certifyOptimum(lp, out.x, out.rowDuals, options);
        return out.certificate.passed;
    };
    // Where the loop's own measures pass and the certificate does not (a dual residual that is
    // small against |A'y| but not against |c|), a few more iterations usually pass it; past
    // these the answer goes to the caller as uncertified.
    const int kCertificateIterations = 10;
    int certificateTries = 0;
    bool extracted = false; ///< out holds the answer of the current iterate
    int iter = 0;
    double pres = 0, dres = 0, gap = 0;
    double lastPres = kInf, lastDres = kInf, lastGap = kInf, lastComp = kInf;
    Vec xPrev = x, yPrev = y, zlPrev = zl, zuPrev = zu;
    for (;; ++iter) {
        if (cancel && cancel->load(std::memory_order_relaxed))
            return finishWith(LpStatus::Cancelled, "interior point: cancelled");
        if (options.timeLimitSeconds > 0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
                options.timeLimitSeconds)
            return finishWith(LpStatus::Timeout, "interior point: time limit reached");
        slacks();
        rp = b - A * x;
        rd = c - A.transpose() * y - zl + zu;
        double comp = 0.0;
        for (int j : hasLo) comp += sl(j) * zl(j);
        for (int j : hasUp) comp += su(j) * zu(j);
        const double mu = nComp > 0 ? comp / nComp : 0.0;
        double pobj = c.dot(x), dobj = b.dot(y);
        for (int j : hasLo) dobj += lo(j) * zl(j);
        for (int j : hasUp) dobj -= up(j) * zu(j);
        // Relative residuals, against the size of the terms that make them up (rounding in
        // A'y or A x is the floor the method can reach).
        ax = A * x, aty = A.transpose() * y;
        pres = infNorm(rp) / (1.0 + std::max(bScale, infNorm(ax)));
        dres = infNorm(rd) / (1.0 + std::max({infNorm(c), infNorm(aty), infNorm(zl), infNorm(zu)}));
        // The gap in the LP's own units: the costs span 1 (m_L) to 1e4 (elastic slacks), so a
        // gap relative to the scaled costs would leave m_L accurate to 1e-5 only. It is the
        // complementarity, which equals c'x - (b'y + lo'z_l - up'z_u) up to the residual
        // terms y'r_p and r_d'x; those are bounded by the residual tolerances, and measured
        // through c'x - b'y... they would only repeat the rounding floor of r_d (~1e-10 on
        // columns at a bound, where it merely perturbs their bound multiplier).
        gap = comp * cScale / (1.0 + std::abs(pobj) * cScale);
        (void)dobj;
        const bool finite = std::isfinite(pres) && std::isfinite(dres) && std::isfinite(gap);
        if (finite && dres < dualTol && gap < gapTol && pres < 1e-6) {
            const Vec keep = x;
            if (pres < tol || correctPrimal() < tol) {
                extracted = true;
                if (extractAnswer()) break;
                krylov = true;
                const Vec keepY = y;
                correctDual();
                if (extractAnswer() || ++certificateTries > kCertificateIterations) break;
                y = keepY;
            }
            extracted = false;
            x = keep; // not yet: iterate on
        }
        if (!finite || mu < 1e-300 || (iter > 0 && comp > 1e3 * lastComp)) {
            // Rounding has stalled the method at the boundary: the last finite iterate is the
            // answer if it is nearly converged, else the caller falls back to the simplex.
            x = xPrev, y = yPrev, zl = zlPrev, zu = zuPrev;
            if (lastPres < 1e-6 && lastDres < 100 * dualTol && lastGap < 100 * gapTol &&
                correctPrimal() < tol)
                break;
            return finishWith(LpStatus::NumericalFailure,
                              "interior point: stalled at iteration " + std::to_string(iter) +
                                  " (primal residual " + sci(lastPres) + ", dual residual " +
                                  sci(lastDres) + ", gap " + sci(lastGap) + ")");
        }
        xPrev = x, yPrev = y, zlPrev = zl, zuPrev = zu;
        lastPres = pres, lastDres = dres, lastGap = gap, lastComp = comp;
        // At the iteration cap, as when stalled: a nearly converged iterate is the answer
        // (its gap within 100x the tolerance), else the caller falls back to the simplex.
        if (iter >= maxIter && pres < 1e-6 && dres < 100 * dualTol && gap < 100 * gapTol &&
            correctPrimal() < tol)
            break;
        if (iter >= maxIter)
            return finishWith(LpStatus::Failed,
                              "interior point: no convergence in " + std::to_string(maxIter) +
                                  " iterations (primal residual " + sci(pres) + ", dual residual " +
                                  sci(dres) + ", gap " + sci(gap) + ")");
        // Diverging iterates: the LP is infeasible or unbounded; the simplex tells which.
        if (infNorm(x) > 1e14 || infNorm(y) > 1e14)
            return finishWith(LpStatus::Failed,
                              "interior point: the iterates diverge (the LP is probably "
                              "infeasible or unbounded)");

        for (int j = 0; j < n; ++j) theta(j) = 0.0;
        for (int j : hasLo) theta(j) += zl(j) / sl(j);
        for (int j : hasUp) theta(j) += zu(j) / su(j);
        // (a stronger regularization's bias the refinement removes)
        if (factorizeRegularized() == 0.0)
            return finishWith(LpStatus::NumericalFailure,
                              "interior point: the augmented system cannot be factorized "
                              "(iteration " +
                                  std::to_string(iter) + ")");

        // Predictor (affine scaling).
        for (int j : hasLo) rl(j) = -sl(j) * zl(j);
        for (int j : hasUp) ru(j) = -su(j) * zu(j);
        newton(rd, rp, rl, ru, kPredictorRefine);
        double ap = std::min(maxStep(hasLo, sl, dx), maxStep(hasUp, su, -dx));
        double ad = std::min(maxStep(hasLo, zl, dzl), maxStep(hasUp, zu, dzu));
        double muAff = 0.0;
        for (int j : hasLo) muAff += (sl(j) + ap * dx(j)) * (zl(j) + ad * dzl(j));
        for (int j : hasUp) muAff += (su(j) - ap * dx(j)) * (zu(j) + ad * dzu(j));
        muAff = nComp > 0 ? muAff / nComp : 0.0;
        const double sigma = mu > 0 ? std::pow(std::clamp(muAff / mu, 0.0, 1.0), 3) : 0.0;

        // Corrector: centring plus Mehrotra's second-order term.
        for (int j : hasLo) rl(j) = sigma * mu - sl(j) * zl(j) - dx(j) * dzl(j);
        for (int j : hasUp) ru(j) = sigma * mu - su(j) * zu(j) + dx(j) * dzu(j);
        newton(rd, rp, rl, ru, maxRefine);
        ap = std::min(maxStep(hasLo, sl, dx), maxStep(hasUp, su, -dx));
        ad = std::min(maxStep(hasLo, zl, dzl), maxStep(hasUp, zu, dzu));
        const double eta = 0.995; // fraction of the way to the boundary
        ap = std::min(1.0, eta * ap);
        ad = std::min(1.0, eta * ad);
        x += ap * dx;
        y += ad * dy;
        for (int j : hasLo) zl(j) += ad * dzl(j);
        for (int j : hasUp) zu(j) += ad * dzu(j);
    }

    out.iterations = iter;
    // An iterate accepted at a stall or at the iteration cap, or one the loop could not certify,
    // gets the dual correction here, kept only while it brings the certificate nearer passing.
    bool certified = extracted ? out.certificate.passed : extractAnswer();
    for (int round = 0; !certified && round < 3; ++round) {
        const Vec keepY = y;
        const LpSolution before = out;
        correctDual();
        certified = extractAnswer();
        if (!certified && certificateShortfall(out.certificate, options) >=
                              certificateShortfall(before.certificate, options)) {
            y = keepY, out = before;
            break;
        }
    }
    out.reducedCosts = reducedCostsOf(lp, out.rowDuals);
    if (!certified)
        return finishWith(LpStatus::Uncertified,
                          "interior point: converged by its own measures, but " +
                              out.certificate.describe());
    return finishWith(LpStatus::Optimal, "");
}

} // namespace maxload
