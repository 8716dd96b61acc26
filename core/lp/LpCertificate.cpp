// The certificate of an LP optimum: primal residual, dual residual and duality gap of a primal
// point and row duals, measured against the LP's own data (LinearProgram.h, certifyOptimum).
//
// With the LP written as  min c'x  s.t.  l <= A x <= u,  lo <= x <= up  (a maximization is
// negated), any row duals y whose signs match the finite row bounds (y_i > 0 needs l_i,
// y_i < 0 needs u_i) give the Lagrangian lower bound
//     D(y) = sum_i (y_i > 0 ? y_i l_i : y_i u_i) + sum_j min over [lo_j, up_j] of d_j x_j,
//     d = c - A'y,
// which is finite where every column with d_j > 0 has a finite lo_j and every column with
// d_j < 0 a finite up_j; the rest of d_j is the dual residual. The gap c'x - D(y) equals, term
// by term, the complementarity
//     sum_i y_i+ (a_i'x - l_i) + y_i- (u_i - a_i'x) + sum_j d_j+ (x_j - lo_j) + d_j- (up_j - x_j),
// which is summed as such (no cancellation between two large objective values). A column with
// an infinite bound takes the bound its rows imply (stepBounds), so that a free column's
// reduced cost counts in the gap; only where no bound exists is it a dual residual. Everything
// is measured in d = x - x_ref (LinearProgram::reference), the step the ILP's LPs are about.

#include "lp/LinearProgram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace maxload {

std::vector<double> reducedCostsOf(const LinearProgram& lp, const std::vector<double>& rowDuals) {
    std::vector<double> d(lp.objective);
    for (size_t i = 0; i < lp.rows.size() && i < rowDuals.size(); ++i) {
        const auto& r = lp.rows[i];
        for (size_t k = 0; k < r.index.size(); ++k)
            d[static_cast<size_t>(r.index[k])] -= r.value[k] * rowDuals[i];
    }
    return d;
}

namespace {
/// Bounds of the step d = x - x_ref: each column's own, and where one is infinite, the bound
/// the rows imply from the other columns' (one pass, as a presolve would: a row
/// l <= a'd <= u with every other column bounded bounds a_j d_j). Every feasible d satisfies
/// them, so they may enter the Lagrangian bound: a free column's reduced cost then costs gap
/// (|d_j| times its implied distance), not an unbounded error.
struct StepBounds {
    std::vector<double> lower, upper;
};
StepBounds stepBounds(const LinearProgram& lp, const std::vector<double>& ref,
                      const std::vector<double>& rowRef) {
    const size_t n = lp.objective.size();
    StepBounds b{std::vector<double>(n), std::vector<double>(n)};
    for (size_t j = 0; j < n; ++j)
        b.lower[j] = lp.columnLower[j] - ref[j], b.upper[j] = lp.columnUpper[j] - ref[j];
    const std::vector<double> ownLower = b.lower, ownUpper = b.upper;
    for (size_t i = 0; i < lp.rows.size(); ++i) {
        const auto& r = lp.rows[i];
        // the row's activity range from the columns' own bounds: finite part and the number
        // of infinite terms
        double minSum = 0.0, maxSum = 0.0;
        int minInf = 0, maxInf = 0;
        auto terms = [&](size_t k, double& lo, double& hi) {
            const auto j = static_cast<size_t>(r.index[k]);
            const double a = r.value[k];
            lo = a > 0 ? a * ownLower[j] : a < 0 ? a * ownUpper[j] : 0.0; // (0 * inf: none)
            hi = a > 0 ? a * ownUpper[j] : a < 0 ? a * ownLower[j] : 0.0;
        };
        for (size_t k = 0; k < r.index.size(); ++k) {
            double lo, hi;
            terms(k, lo, hi);
            if (std::isfinite(lo))
                minSum += lo;
            else
                ++minInf;
            if (std::isfinite(hi))
                maxSum += hi;
            else
                ++maxInf;
        }
        const double rl = r.lower - rowRef[i], ru = r.upper - rowRef[i];
        for (size_t k = 0; k < r.index.size(); ++k) {
            const auto j = static_cast<size_t>(r.index[k]);
            const double a = r.value[k];
            if (a == 0.0 || (std::isfinite(ownLower[j]) && std::isfinite(ownUpper[j]))) continue;
            double lo, hi;
            terms(k, lo, hi);
            // the other columns' activity range
            const int otherMinInf = minInf - (std::isfinite(lo) ? 0 : 1);
            const int otherMaxInf = maxInf - (std::isfinite(hi) ? 0 : 1);
            const double othersMin =
                otherMinInf == 0 ? minSum - (std::isfinite(lo) ? lo : 0.0) : -kInf;
            const double othersMax =
                otherMaxInf == 0 ? maxSum - (std::isfinite(hi) ? hi : 0.0) : kInf;
            const double axUpper = ru - othersMin, axLower = rl - othersMax; // bounds on a d_j
            const double up = a > 0 ? axUpper / a : axLower / a;
            const double low = a > 0 ? axLower / a : axUpper / a;
            if (std::isfinite(up)) b.upper[j] = std::min(b.upper[j], up);
            if (std::isfinite(low)) b.lower[j] = std::max(b.lower[j], low);
        }
    }
    return b;
}
} // namespace

LpCertificate certifyOptimum(const LinearProgram& lp, const std::vector<double>& x,
                             const std::vector<double>& rowDuals, const LpOptions& options) {
    LpCertificate cert;
    const size_t n = lp.objective.size();
    if (x.size() != n || rowDuals.size() != lp.rows.size()) return cert;
    cert.computed = true;
    const double sign = lp.maximize ? -1.0 : 1.0; // to  min (sign c)'x
    std::vector<double> ref(n, 0.0), rowRef(lp.rows.size(), 0.0);
    if (lp.reference.size() == n)
        for (size_t j = 0; j < n; ++j)
            ref[j] = std::isfinite(lp.reference[j]) ? lp.reference[j] : 0.0;
    for (size_t i = 0; i < lp.rows.size(); ++i)
        for (size_t k = 0; k < lp.rows[i].index.size(); ++k)
            rowRef[i] += lp.rows[i].value[k] * ref[static_cast<size_t>(lp.rows[i].index[k])];
    double primalScale = 0.0, costScale = 0.0, violation = 0.0, gap = 0.0, dualInf = 0.0;
    auto bound = [&](double b) {
        if (std::isfinite(b)) primalScale = std::max(primalScale, std::fabs(b));
    };
    // rows: activity of the step, the bounds shifted with it; y projected onto its signs
    std::vector<double> y(lp.rows.size(), 0.0);
    for (size_t i = 0; i < lp.rows.size(); ++i) {
        const auto& r = lp.rows[i];
        double a = 0.0;
        for (size_t k = 0; k < r.index.size(); ++k) {
            const auto j = static_cast<size_t>(r.index[k]);
            a += r.value[k] * (x[j] - ref[j]);
        }
        const double lo = r.lower - rowRef[i], up = r.upper - rowRef[i];
        bound(lo), bound(up);
        violation = std::max({violation, lo - a, a - up});
        double yi = sign * rowDuals[i];
        if (!std::isfinite(yi) || (yi > 0 && !std::isfinite(lo)) || (yi < 0 && !std::isfinite(up)))
            yi = 0.0; // a sign no bound supports: dropped, which keeps D(y) a valid bound
        y[i] = yi;
        if (yi > 0) gap += yi * (a - lo);
        if (yi < 0) gap += -yi * (up - a);
    }
    std::vector<double> d(n);
    for (size_t j = 0; j < n; ++j) d[j] = sign * lp.objective[j];
    for (size_t i = 0; i < lp.rows.size(); ++i) {
        if (y[i] == 0.0) continue;
        const auto& r = lp.rows[i];
        for (size_t k = 0; k < r.index.size(); ++k)
            d[static_cast<size_t>(r.index[k])] -= r.value[k] * y[i];
    }
    const StepBounds sb = stepBounds(lp, ref, rowRef);
    for (size_t j = 0; j < n; ++j) {
        costScale = std::max(costScale, std::fabs(lp.objective[j]));
        const double xj = x[j] - ref[j];
        const double lo = lp.columnLower[j] - ref[j], up = lp.columnUpper[j] - ref[j];
        bound(lo), bound(up);
        violation = std::max({violation, lo - xj, xj - up});
        if (lp.columnLower[j] == lp.columnUpper[j]) continue; // fixed: any d_j is feasible
        // the term of min over the (implied) bounds of d_j x_j, or the residual where none
        if (d[j] > 0) {
            if (std::isfinite(sb.lower[j]))
                gap += d[j] * (xj - sb.lower[j]);
            else
                dualInf = std::max(dualInf, d[j]);
        } else if (d[j] < 0) {
            if (std::isfinite(sb.upper[j]))
                gap += -d[j] * (sb.upper[j] - xj);
            else
                dualInf = std::max(dualInf, -d[j]);
        }
    }
    double objective = 0.0;
    for (size_t j = 0; j < n; ++j) objective += lp.objective[j] * x[j];
    cert.primalResidual = std::max(0.0, violation) / (1.0 + primalScale);
    cert.dualResidual = dualInf / (1.0 + costScale);
    cert.gap = gap / std::max(1.0, std::fabs(objective));
    const bool finite = std::isfinite(cert.primalResidual) && std::isfinite(cert.dualResidual) &&
                        std::isfinite(cert.gap);
    cert.passed = finite && cert.primalResidual <= options.certificatePrimalTolerance &&
                  cert.dualResidual <= options.certificateDualTolerance &&
                  cert.gap <= options.certificateGapTolerance;
    return cert;
}

std::string LpCertificate::describe() const {
    if (!computed) return "no certificate (the solver gave no duals)";
    char buf[160];
    std::snprintf(buf, sizeof buf, "primal residual %.1e, dual residual %.1e, gap %.1e%s",
                  primalResidual, dualResidual, gap, passed ? "" : " (fails the certificate)");
    return buf;
}

} // namespace maxload
