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
// which is summed as such (no cancellation between two large objective values). Everything is
// measured in d = x - x_ref (LinearProgram::reference), the step the ILP's LPs are about.

#include "ilp/LinearProgram.h"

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

LpCertificate certifyOptimum(const LinearProgram& lp, const std::vector<double>& x,
                             const std::vector<double>& rowDuals, const LpOptions& options) {
    LpCertificate cert;
    const size_t n = lp.objective.size();
    if (x.size() != n || rowDuals.size() != lp.rows.size()) return cert;
    cert.computed = true;
    const double sign = lp.maximize ? -1.0 : 1.0; // to  min (sign c)'x
    const bool shifted = lp.reference.size() == n;
    auto ref = [&](size_t j) {
        return shifted && std::isfinite(lp.reference[j]) ? lp.reference[j] : 0.0;
    };
    double primalScale = 0.0, costScale = 0.0, violation = 0.0, gap = 0.0, dualInf = 0.0;
    auto bound = [&](double b) {
        if (std::isfinite(b)) primalScale = std::max(primalScale, std::fabs(b));
    };
    // rows: activity of the step, the bounds shifted with it; y projected onto its signs
    std::vector<double> y(lp.rows.size(), 0.0);
    for (size_t i = 0; i < lp.rows.size(); ++i) {
        const auto& r = lp.rows[i];
        double a = 0.0, aref = 0.0;
        for (size_t k = 0; k < r.index.size(); ++k) {
            const auto j = static_cast<size_t>(r.index[k]);
            a += r.value[k] * (x[j] - ref(j));
            aref += r.value[k] * ref(j);
        }
        const double lo = r.lower - aref, up = r.upper - aref;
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
    for (size_t j = 0; j < n; ++j) {
        costScale = std::max(costScale, std::fabs(lp.objective[j]));
        const double xj = x[j] - ref(j);
        const double lo = lp.columnLower[j] - ref(j), up = lp.columnUpper[j] - ref(j);
        bound(lo), bound(up);
        violation = std::max({violation, lo - xj, xj - up});
        if (lp.columnLower[j] == lp.columnUpper[j]) continue; // fixed: any d_j is feasible
        if (d[j] > 0) {
            if (std::isfinite(lo))
                gap += d[j] * (xj - lo);
            else
                dualInf = std::max(dualInf, d[j]);
        } else if (d[j] < 0) {
            if (std::isfinite(up))
                gap += -d[j] * (up - xj);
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
