#include "ilp/TranscribedNlp.h"

#include "ilp/IlpWorkspace.h"
#include "support/Format.h"

#include <algorithm>
#include <cmath>

namespace maxload {

namespace {
/// The same iterate a little off itself (each state by 1e-3 of its trust scale, torques and
/// m_L by 1e-3 relative): entries that vanish at the start by coincidence do not there.
Iterate nudged(const IlpWorkspace& ws, const Iterate& z) {
    Iterate w = z;
    for (int j = 1; j <= ws.m; ++j)
        for (int r = 0; r < ws.nx; ++r) w.X(r, j) += 1e-3 * ws.scale(r) * std::sin(1.0 + j + r);
    for (int j = 0; j < ws.nc; ++j)
        for (int k = 0; k < ws.nv; ++k) w.u(k, j) *= 1.0 + 1e-3 * std::cos(2.0 + j + k);
    w.m *= 1.0 + 1e-3;
    return w;
}
} // namespace

LinearProgram TranscribedNlp::program(const Iterate& z) const {
    LinearizedProblem p = ws_.linearize(z, -1.0, false, true);
    for (auto& row : p.nodeRows) row.elastic = 0.0; // the clearance is hard in the NLP
    LpColumns c;
    return sparseFormProgram(p, c);
}

TranscribedNlp::TranscribedNlp(const IlpWorkspace& ws, const Iterate& start)
    : ws_(ws), x0_(start.X.col(0)) {
    LinearizedProblem p = ws_.linearize(start, -1.0, false, true);
    for (auto& row : p.nodeRows) row.elastic = 0.0;
    const LinearProgram lp = sparseFormProgram(p, cols_);
    cost_ = lp.objective;
    xLower_ = lp.columnLower, xUpper_ = lp.columnUpper;
    groups_ = lp.groups;
    const LinearProgram other = program(nudged(ws, start));
    const int nr = lp.rowCount();
    gLower_.resize(size_t(nr)), gUpper_.resize(size_t(nr));
    againstLower_.resize(size_t(nr));
    rowPattern_.resize(size_t(nr));
    rowGroupIndex_.resize(size_t(nr));
    for (int i = 0; i < nr; ++i) {
        const auto& row = lp.rows[size_t(i)];
        rowGroupIndex_[size_t(i)] = row.group;
        const bool lower = std::isfinite(row.lower);
        againstLower_[size_t(i)] = lower;
        if (lower)
            gLower_[size_t(i)] = 0.0, gUpper_[size_t(i)] = row.upper - row.lower;
        else
            gLower_[size_t(i)] = -kInf, gUpper_[size_t(i)] = std::isfinite(row.upper) ? 0.0 : kInf;
        std::vector<int> cols = row.index;
        if (size_t(i) < other.rows.size())
            cols.insert(cols.end(), other.rows[size_t(i)].index.begin(),
                        other.rows[size_t(i)].index.end());
        std::sort(cols.begin(), cols.end());
        cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
        for (int col : cols) {
            rowPattern_[size_t(i)].push_back({col, static_cast<int>(jacRow_.size())});
            jacRow_.push_back(i), jacCol_.push_back(col);
        }
    }
}

std::string TranscribedNlp::columnName(int k) const {
    const LpColumns& c = cols_;
    const auto& model = ws_.sc.model;
    const double h = ws_.sc.task.duration / ws_.m;
    auto stateName = [&](int r) {
        return r < ws_.nf ? "q of " + model.joint(model.freeJoints()[size_t(r)]).name
                          : "speed of " +
                                model.actuatorName(ws_.dyn.controlActuators()[size_t(r - ws_.nf)]);
    };
    auto control = [&](int i) { return model.actuatorName(ws_.dyn.controlActuators()[size_t(i)]); };
    if (k == c.mL) return "m_L";
    if (k >= c.x0 && k < c.u0) {
        const int j = (k - c.x0) / ws_.nx + 1, r = (k - c.x0) % ws_.nx;
        return formatted("%s at t = %.4g s", stateName(r).c_str(), j * h);
    }
    if (k >= c.u0 && k < c.e0) {
        const int j = (k - c.u0) / ws_.nv, i = (k - c.u0) % ws_.nv;
        return formatted("tau of %s at t = %.4g s", control(i).c_str(), j * h);
    }
    if (c.v0 >= 0 && k >= c.v0) {
        const int t = (k - c.v0) / 2, j = t / ws_.nv, i = t % ws_.nv;
        return formatted("torque rate of %s at t = %.4g s", control(i).c_str(), j * h);
    }
    return "end error of " + stateName(k - c.e0);
}

std::vector<double> TranscribedNlp::rowsGradient(const Evaluation& ev, const double* lambda) const {
    std::vector<double> g(cost_.size(), 0.0);
    for (size_t e = 0; e < jacRow_.size(); ++e)
        g[size_t(jacCol_[e])] += ev.jacobian[e] * lambda[jacRow_[e]];
    return g;
}

std::vector<std::vector<int>> TranscribedNlp::nodeColumns() const {
    std::vector<std::vector<int>> out(size_t(ws_.m + 1));
    for (int j = 0; j <= ws_.m; ++j) {
        if (j >= 1)
            for (int r = 0; r < ws_.nx; ++r)
                out[size_t(j)].push_back(cols_.stateColumn(j, r, ws_.nx));
        if (j < ws_.nc)
            for (int k = 0; k < ws_.nv; ++k)
                out[size_t(j)].push_back(cols_.controlColumn(j, k, ws_.nv));
    }
    return out;
}

const std::string& TranscribedNlp::rowGroup(int row) const {
    return groups_[size_t(rowGroupIndex_[size_t(row)])];
}

std::vector<double> TranscribedNlp::point(const Iterate& z) const {
    const int m = ws_.m, nx = ws_.nx, nu = ws_.nv, nc = ws_.nc;
    std::vector<double> x(cost_.size(), 0.0);
    x[size_t(cols_.mL)] = z.m;
    for (int j = 1; j <= m; ++j)
        for (int r = 0; r < nx; ++r) x[size_t(cols_.stateColumn(j, r, nx))] = z.X(r, j);
    for (int j = 0; j < nc; ++j)
        for (int k = 0; k < nu; ++k) x[size_t(cols_.controlColumn(j, k, nu))] = z.u(k, j);
    for (int r = 0; r < nx; ++r) x[size_t(cols_.e0 + r)] = std::abs(z.X(r, m) - ws_.xTarget(r));
    if (cols_.v0 >= 0)
        for (int j = 0; j + 1 < nc; ++j)
            for (int k = 0; k < nu; ++k) {
                const double d = z.u(k, j + 1) - z.u(k, j);
                const int v = cols_.v0 + 2 * (j * nu + k);
                x[size_t(v)] = std::max(d, 0.0), x[size_t(v + 1)] = std::max(-d, 0.0);
            }
    return x;
}

Iterate TranscribedNlp::iterate(const double* x) const {
    const int m = ws_.m, nx = ws_.nx, nu = ws_.nv, nc = ws_.nc;
    Iterate z;
    z.X.resize(nx, m + 1);
    z.X.col(0) = x0_;
    for (int j = 1; j <= m; ++j)
        for (int r = 0; r < nx; ++r) z.X(r, j) = x[cols_.stateColumn(j, r, nx)];
    z.u.resize(nu, nc);
    for (int j = 0; j < nc; ++j)
        for (int k = 0; k < nu; ++k) z.u(k, j) = x[cols_.controlColumn(j, k, nu)];
    z.m = x[cols_.mL];
    return z;
}

double TranscribedNlp::objective(const double* x) const {
    double f = 0.0;
    for (size_t k = 0; k < cost_.size(); ++k) f += cost_[k] * x[k];
    return f;
}

TranscribedNlp::Evaluation TranscribedNlp::evaluate(const double* x) const {
    Evaluation ev;
    ev.g.assign(gLower_.size(), 0.0);
    ev.jacobian.assign(jacRow_.size(), 0.0);
    const Iterate z = iterate(x);
    if (!z.X.allFinite() || !z.u.allFinite() || !std::isfinite(z.m)) {
        ev.finite = false;
        return ev;
    }
    const LinearProgram lp = program(z);
    if (lp.rowCount() != constraints()) { // a family wrote other rows: not this NLP
        ev.finite = false;
        return ev;
    }
    for (int i = 0; i < constraints(); ++i) {
        const auto& row = lp.rows[size_t(i)];
        const auto& pattern = rowPattern_[size_t(i)];
        double ax = 0.0;
        for (size_t k = 0; k < row.index.size(); ++k) {
            const int col = row.index[k];
            const double a = row.value[k];
            ax += a * x[col];
            const auto it = std::lower_bound(pattern.begin(), pattern.end(), std::pair{col, -1});
            if (it != pattern.end() && it->first == col)
                ev.jacobian[size_t(it->second)] = a;
            else
                ev.droppedEntry = std::max(ev.droppedEntry, std::abs(a));
        }
        const double bound = againstLower_[size_t(i)]   ? row.lower
                             : std::isfinite(row.upper) ? row.upper
                                                        : 0.0; // a free row: its activity
        ev.g[size_t(i)] = ax - bound;
        if (!std::isfinite(ev.g[size_t(i)])) ev.finite = false;
    }
    return ev;
}

} // namespace maxload
