#include "ilp/Optimality.h"

#include "support/Format.h"

#include <algorithm>
#include <cmath>

namespace maxload {

double KktResidual::residual() const {
    return std::max({stationarity, dualSign, primal, complementarity});
}

KktResidual kktResidual(const TranscribedNlp& nlp, const double* x,
                        const TranscribedNlp::Evaluation& ev, const std::vector<double>& lambda) {
    KktResidual r;
    const int n = nlp.variables(), m = nlp.constraints();
    std::vector<double> d(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) d[size_t(k)] = -nlp.cost()[size_t(k)];
    const auto& rows = nlp.jacobianRows();
    const auto& cols = nlp.jacobianColumns();
    for (size_t e = 0; e < rows.size(); ++e)
        d[size_t(cols[e])] += ev.jacobian[e] * lambda[size_t(rows[e])];
    for (int i = 0; i < m; ++i) {
        const double g = ev.g[size_t(i)], lo = nlp.rowLower()[size_t(i)],
                     hi = nlp.rowUpper()[size_t(i)], l = lambda[size_t(i)];
        r.primal = std::max({r.primal, lo - g, g - hi});
        const double held = l > 0 ? hi : lo;
        if (l == 0.0) continue;
        if (!std::isfinite(held)) {
            r.dualSign = std::max(r.dualSign, std::abs(l));
        } else if (std::abs(l) * std::abs(g - held) > r.complementarity) {
            r.complementarity = std::abs(l) * std::abs(g - held);
            r.worstComplementarity = nlp.rowGroup(i) + formatted(" (row %d)", i);
        }
    }
    for (int k = 0; k < n; ++k) {
        const double lo = nlp.columnLower()[size_t(k)], hi = nlp.columnUpper()[size_t(k)];
        const double xk = x[k], dk = d[size_t(k)];
        r.primal = std::max({r.primal, lo - xk, xk - hi});
        // d_k = zl - zu: a positive d_k is taken by the lower bound, a negative by the upper
        const double bound = dk > 0 ? lo : hi;
        if (dk == 0.0) continue;
        if (std::isfinite(bound)) {
            if (std::abs(dk) * std::abs(xk - bound) > r.complementarity) {
                r.complementarity = std::abs(dk) * std::abs(xk - bound);
                r.worstComplementarity = nlp.columnName(k);
            }
        } else if (std::abs(dk) > r.stationarity) {
            r.stationarity = std::abs(dk);
            r.worstColumn = nlp.columnName(k);
        }
    }
    return r;
}

} // namespace maxload
