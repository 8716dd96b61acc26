#include "lp/LinearizedProblem.h"
#include "support/Profile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace maxload {

namespace {
using Clock = std::chrono::steady_clock;

LpColumns addCommonColumns(LinearProgram& lp, const LinearizedProblem& p, bool withStates) {
    LpColumns c;
    c.mL = lp.addColumn(p.mLower, p.mUpper, p.loadWeight);
    if (withStates) {
        c.x0 = lp.columns();
        for (int j = 1; j <= p.m; ++j)
            for (int r = 0; r < p.nx; ++r) lp.addColumn(p.xLower(r, j), p.xUpper(r, j), 0.0);
    }
    c.u0 = lp.columns();
    for (int j = 0; j < p.controlNodes; ++j)
        for (int k = 0; k < p.nu; ++k) lp.addColumn(p.uLower(k, j), p.uUpper(k, j), 0.0);
    c.e0 = lp.columns();
    for (int r = 0; r < p.nx; ++r) lp.addColumn(0.0, p.eMax(r), -p.eWeight(r));
    if (p.elasticWeight > 0) {
        c.s0 = lp.columns();
        for (int j = 0; j < p.m; ++j)
            for (int r = 0; r < 2 * p.nx; ++r) lp.addColumn(0.0, kInf, -p.elasticWeight);
    }
    // |y| in the objective as y = y+ - y-, y+, y- >= 0, each at the weight: one equality row per
    // term (two inequality rows with one magnitude column cost the interior point more)
    if (p.uWeight.size() > 0) {
        c.a0 = lp.columns();
        for (int j = 0; j < p.controlNodes; ++j)
            for (int k = 0; k < 2 * p.nu; ++k) lp.addColumn(0.0, kInf, -p.uWeight(k / 2));
    }
    if (p.rateWeight.size() > 0) {
        c.v0 = lp.columns();
        for (int j = 0; j + 1 < p.controlNodes; ++j)
            for (int k = 0; k < 2 * p.nu; ++k) lp.addColumn(0.0, kInf, -p.rateWeight(k / 2));
    }
    return c;
}

void addPolishRows(LinearProgram& lp, const LinearizedProblem& p, const LpColumns& c) {
    if (c.v0 >= 0) {
        const int g = lp.addGroup("torque-rate regularization");
        for (int j = 0; j + 1 < p.controlNodes; ++j)
            for (int k = 0; k < p.nu; ++k) {
                const int v = c.v0 + 2 * (j * p.nu + k), u0 = c.u0 + j * p.nu + k, u1 = u0 + p.nu;
                lp.rows.push_back({{u1, u0, v, v + 1}, {1.0, -1.0, -1.0, 1.0}, 0.0, 0.0, g});
            }
    }
    if (c.a0 < 0) return;
    const int g = lp.addGroup("polish |dtau|");
    for (int j = 0; j < p.controlNodes; ++j)
        for (int k = 0; k < p.nu; ++k) {
            const int a = c.a0 + 2 * (j * p.nu + k), u = c.u0 + j * p.nu + k;
            lp.rows.push_back({{u, a, a + 1}, {1.0, -1.0, 1.0}, p.uRef(k, j), p.uRef(k, j), g});
        }
}

void unpackCommon(const LinearizedProblem& p, const LpColumns& c, LinearizedSolution& s) {
    const auto& x = s.lp.x;
    s.m = x[static_cast<size_t>(c.mL)];
    s.u.resize(p.nu, p.controlNodes);
    for (int j = 0; j < p.controlNodes; ++j)
        for (int k = 0; k < p.nu; ++k) s.u(k, j) = x[static_cast<size_t>(c.u0 + j * p.nu + k)];
    s.e.resize(p.nx);
    for (int r = 0; r < p.nx; ++r) s.e(r) = x[static_cast<size_t>(c.e0 + r)];
    s.slack = 0.0;
    if (c.s0 >= 0)
        for (int k = 0; k < 2 * p.nx * p.m; ++k)
            s.slack = std::max(s.slack, x[static_cast<size_t>(c.s0 + k)]);
}

// X(j+1) = G X(j) + H u(j) + B m + D - s+ + s- from a solution's controls (the condensed form
// recovers its states this way; it is the same affine map as eqs. 20-26).
void rollOut(const LinearizedProblem& p, const LpColumns& c, LinearizedSolution& s) {
    s.X.resize(p.nx, p.m + 1);
    s.X.col(0) = p.x0;
    for (int j = 0; j < p.m; ++j) {
        VecX next = p.G[static_cast<size_t>(j)] * s.X.col(j) +
                    p.H[static_cast<size_t>(j)] * s.u.col(j) + p.B[static_cast<size_t>(j)] * s.m +
                    p.D[static_cast<size_t>(j)];
        if (c.s0 >= 0)
            for (int r = 0; r < p.nx; ++r)
                next(r) += -s.lp.x[static_cast<size_t>(c.s0 + 2 * j * p.nx + r)] +
                           s.lp.x[static_cast<size_t>(c.s0 + (2 * j + 1) * p.nx + r)];
        s.X.col(j + 1) = next;
    }
}

LinearizedSolution finish(LinearProgram& lp, const LinearizedProblem& p, const LpColumns& c,
                          const LpOptions& o, const std::atomic<bool>* cancel, Clock::time_point t0,
                          bool statesInLp) {
    LinearizedSolution s;
    s.rows = lp.rowCount();
    s.cols = lp.columns();
    s.nonZeros = lp.nonZeros();
    s.buildSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    s.lp = solveLinearProgram(lp, o, cancel);
    if (!s.lp.ok()) return s;
    unpackCommon(p, c, s);
    if (statesInLp) {
        s.X.resize(p.nx, p.m + 1);
        s.X.col(0) = p.x0;
        for (int j = 1; j <= p.m; ++j)
            for (int r = 0; r < p.nx; ++r)
                s.X(r, j) = s.lp.x[static_cast<size_t>(c.x0 + (j - 1) * p.nx + r)];
    } else {
        rollOut(p, c, s);
    }
    return s;
}
} // namespace

double linearizedStepResidual(const LinearizedProblem& p, const MatX& X, const MatX& u, double mL) {
    double d = 0.0;
    for (int j = 0; j < p.m; ++j) {
        const auto js = static_cast<size_t>(j);
        VecX r = -(p.G[js] * X.col(j) + p.H[js] * u.col(j) + p.B[js] * mL + p.D[js]);
        r += p.E.empty() ? VecX(X.col(j + 1)) : VecX(p.E[js] * X.col(j + 1));
        if (!p.Hn.empty()) r -= p.Hn[js] * u.col(j + 1);
        d = std::max(d, r.cwiseAbs().maxCoeff());
    }
    return d;
}

namespace {
int stateColumn(const LpColumns& c, const LinearizedProblem& p, int j, int r) {
    return c.stateColumn(j, r, p.nx);
}

/// Linearized dynamics as equalities: E X(j+1) - G X(j) - H tau(j) - Hn tau(j+1) - B m
/// + s+ - s- = D (eq. 14 for Euler; E and Hn for the trapezoidal steps).
void addStepRows(LinearProgram& lp, const LinearizedProblem& p, const LpColumns& c, int gSteps) {
    auto xcol = [&](int j, int r) { return stateColumn(c, p, j, r); };
    for (int j = 0; j < p.m; ++j) {
        const MatX& G = p.G[static_cast<size_t>(j)];
        const MatX& H = p.H[static_cast<size_t>(j)];
        for (int r = 0; r < p.nx; ++r) {
            LinearProgram::Row row;
            row.group = gSteps;
            double rhs = p.D[static_cast<size_t>(j)](r);
            if (p.E.empty()) {
                row.index.push_back(xcol(j + 1, r));
                row.value.push_back(1.0);
            } else {
                const MatX& E = p.E[static_cast<size_t>(j)];
                for (int k = 0; k < p.nx; ++k)
                    if (E(r, k) != 0.0)
                        row.index.push_back(xcol(j + 1, k)), row.value.push_back(E(r, k));
            }
            if (!p.Hn.empty()) {
                const MatX& Hn = p.Hn[static_cast<size_t>(j)];
                for (int k = 0; k < p.nu; ++k)
                    if (Hn(r, k) != 0.0)
                        row.index.push_back(c.u0 + (j + 1) * p.nu + k),
                            row.value.push_back(-Hn(r, k));
            }
            for (int k = 0; k < p.nx; ++k) {
                if (G(r, k) == 0.0) continue;
                if (j == 0)
                    rhs += G(r, k) * p.x0(k);
                else
                    row.index.push_back(xcol(j, k)), row.value.push_back(-G(r, k));
            }
            for (int k = 0; k < p.nu; ++k)
                if (H(r, k) != 0.0)
                    row.index.push_back(c.u0 + j * p.nu + k), row.value.push_back(-H(r, k));
            if (p.B[static_cast<size_t>(j)](r) != 0.0)
                row.index.push_back(c.mL), row.value.push_back(-p.B[static_cast<size_t>(j)](r));
            if (c.s0 >= 0) {
                row.index.push_back(c.s0 + 2 * j * p.nx + r), row.value.push_back(1.0);
                row.index.push_back(c.s0 + (2 * j + 1) * p.nx + r), row.value.push_back(-1.0);
            }
            row.lower = row.upper = rhs;
            lp.rows.push_back(std::move(row));
        }
    }
}

/// Constraints at nodes: torque-speed windows and any other linear row. Returns the columns of
/// the elastic rows' slacks.
std::vector<int> addNodeRows(LinearProgram& lp, const LinearizedProblem& p, const LpColumns& c) {
    auto xcol = [&](int j, int r) { return stateColumn(c, p, j, r); };
    std::vector<int> rowSlacks;
    for (const auto& nr : p.nodeRows) {
        LinearProgram::Row row;
        row.group = nr.group;
        double shift = 0.0;
        for (int k = 0; k < p.nx; ++k) {
            if (nr.ax(k) == 0.0) continue;
            if (nr.node == 0)
                shift += nr.ax(k) * p.x0(k);
            else
                row.index.push_back(xcol(nr.node, k)), row.value.push_back(nr.ax(k));
        }
        if (nr.axNext.size() > 0)
            for (int k = 0; k < p.nx; ++k)
                if (nr.axNext(k) != 0.0)
                    row.index.push_back(xcol(nr.node + 1, k)), row.value.push_back(nr.axNext(k));
        if (nr.au.size() > 0 && nr.node < p.controlNodes)
            for (int k = 0; k < p.nu; ++k)
                if (nr.au(k) != 0.0)
                    row.index.push_back(c.u0 + nr.node * p.nu + k), row.value.push_back(nr.au(k));
        if (nr.am != 0.0) row.index.push_back(c.mL), row.value.push_back(nr.am);
        if (nr.elastic > 0) {
            row.index.push_back(lp.addColumn(0.0, kInf, -nr.elastic));
            row.value.push_back(1.0);
            rowSlacks.push_back(row.index.back());
        }
        row.lower = nr.lower - shift;
        row.upper = nr.upper - shift;
        lp.rows.push_back(std::move(row));
    }
    return rowSlacks;
}

/// The reference point of the step (LinearProgram::reference): the linearization's states,
/// torques and m_L, with the |.| splits at their values.
void setReference(LinearProgram& lp, const LinearizedProblem& p, const LpColumns& c) {
    auto xcol = [&](int j, int r) { return stateColumn(c, p, j, r); };
    lp.reference.assign(static_cast<size_t>(lp.columns()), 0.0);
    auto at = [&](int col) -> double& { return lp.reference[static_cast<size_t>(col)]; };
    at(c.mL) = p.mlin;
    // A polish step (minimum |dtau| at fixed m_L) is about as large as the defect it removes.
    if (p.uWeight.size() > 0) {
        // the defect of the linearized Euler steps at the reference
        lp.referenceStep = std::max(linearizedStepResidual(p, p.Xlin, p.ulin, p.mlin), 1e-300);
    }
    for (int j = 1; j <= p.m; ++j)
        for (int r = 0; r < p.nx; ++r) at(xcol(j, r)) = p.Xlin(r, j);
    for (int j = 0; j < p.controlNodes; ++j)
        for (int k = 0; k < p.nu; ++k) {
            at(c.u0 + j * p.nu + k) = p.ulin(k, j);
            auto split = [&](int col, double y) {
                at(col) = std::max(y, 0.0), at(col + 1) = std::max(-y, 0.0);
            };
            if (c.a0 >= 0) split(c.a0 + 2 * (j * p.nu + k), p.ulin(k, j) - p.uRef(k, j));
            if (c.v0 >= 0 && j + 1 < p.controlNodes)
                split(c.v0 + 2 * (j * p.nu + k), p.ulin(k, j + 1) - p.ulin(k, j));
        }
}
} // namespace

LinearProgram sparseFormProgram(const LinearizedProblem& p, LpColumns& c,
                                std::vector<int>* rowSlacks) {
    LinearProgram lp;
    lp.maximize = true;
    lp.groups = p.groups;
    c = addCommonColumns(lp, p, true);
    const int gSteps = lp.addGroup(p.E.empty() ? "linearized Euler steps (eq. 14)"
                                               : "linearized trapezoidal steps");
    const int gEnd = lp.addGroup("end state (eqs. 32-33)");
    addStepRows(lp, p, c, gSteps);
    std::vector<int> slacks = addNodeRows(lp, p, c);
    if (rowSlacks) *rowSlacks = std::move(slacks);
    // End state: -e <= X(m) - X_f <= e.
    for (int r = 0; r < p.nx; ++r) {
        const int x = stateColumn(c, p, p.m, r);
        lp.rows.push_back({{x, c.e0 + r}, {1.0, -1.0}, -kInf, p.xTarget(r), gEnd});
        lp.rows.push_back({{x, c.e0 + r}, {1.0, 1.0}, p.xTarget(r), kInf, gEnd});
    }
    addPolishRows(lp, p, c);
    if (p.Xlin.cols() == p.m + 1 && p.ulin.cols() == p.controlNodes) setReference(lp, p, c);
    return lp;
}

LinearizedSolution solveSparseForm(const LinearizedProblem& p, const LpOptions& o,
                                   const std::atomic<bool>* cancel) {
    ScopedPhase phase(ProfilePhase::LpRows);
    const auto t0 = Clock::now();
    LpColumns c;
    std::vector<int> rowSlacks;
    LinearProgram lp = sparseFormProgram(p, c, &rowSlacks);
    LinearizedSolution s = finish(lp, p, c, o, cancel, t0, true);
    if (s.lp.ok())
        for (int col : rowSlacks) s.slack = std::max(s.slack, s.lp.x[static_cast<size_t>(col)]);
    return s;
}

LinearizedSolution solveCondensedForm(const LinearizedProblem& p, const LpOptions& o,
                                      const std::atomic<bool>* cancel) {
    ScopedPhase phase(ProfilePhase::LpRows);
    if (!p.E.empty() || !p.Hn.empty() || p.controlNodes != p.m ||
        std::any_of(p.nodeRows.begin(), p.nodeRows.end(),
                    [](const auto& r) { return r.axNext.size() > 0; }))
        throw std::invalid_argument("the condensed LP form (eq. 45) is written for the euler "
                                    "transcription only");
    const auto t0 = Clock::now();
    LinearProgram lp;
    lp.maximize = true;
    lp.groups = p.groups;
    const LpColumns c = addCommonColumns(lp, p, false);
    const int n = lp.columns();
    const int gBox = lp.addGroup("state bounds: joint limits and trust region (eq. 42)");
    const int gEnd = lp.addGroup("end state (eqs. 32-33)");

    // X(j) = Xh(j) + Phi_j z: Xh by eq. (22), the m_L column of Phi is beta_j (eq. 24), the
    // tau(i) columns are alpha_ji (eqs. 25-26); slacks enter like controls with H = -I / +I.
    std::vector<std::vector<const LinearizedProblem::NodeRow*>> rowsAt(
        static_cast<size_t>(p.m + 1));
    for (const auto& nr : p.nodeRows) rowsAt[static_cast<size_t>(nr.node)].push_back(&nr);

    auto emit = [&](const Eigen::RowVectorXd& coeffs, double lower, double upper, int group,
                    const std::vector<std::pair<int, double>>& extra) {
        LinearProgram::Row row;
        row.group = group;
        for (int k = 0; k < n; ++k)
            if (coeffs(k) != 0.0) row.index.push_back(k), row.value.push_back(coeffs(k));
        for (auto [col, v] : extra) row.index.push_back(col), row.value.push_back(v);
        if (row.index.empty() && lower <= 0.0 && upper >= 0.0) return; // constant and satisfied
        row.lower = lower;
        row.upper = upper;
        lp.rows.push_back(std::move(row));
    };

    VecX xh = p.x0;
    MatX Phi = MatX::Zero(p.nx, n);
    for (int j = 0; j <= p.m; ++j) {
        if (j > 0) {
            // state bounds as rows (eqs. 43-44)
            for (int r = 0; r < p.nx; ++r) {
                const double lo = p.xLower(r, j), hi = p.xUpper(r, j);
                if (std::isinf(lo) && std::isinf(hi)) continue;
                emit(Phi.row(r), lo - xh(r), hi - xh(r), gBox, {});
            }
        }
        for (const auto* nr : rowsAt[static_cast<size_t>(j)]) {
            Eigen::RowVectorXd coeffs = nr->ax.transpose() * Phi;
            std::vector<std::pair<int, double>> extra;
            if (nr->au.size() > 0 && j < p.m)
                for (int k = 0; k < p.nu; ++k)
                    if (nr->au(k) != 0.0) coeffs(c.u0 + j * p.nu + k) += nr->au(k);
            coeffs(c.mL) += nr->am;
            const double shift = nr->ax.dot(xh);
            emit(coeffs, nr->lower - shift, nr->upper - shift, nr->group, extra);
        }
        if (j == p.m) break;
        const auto js = static_cast<size_t>(j);
        xh = p.G[js] * xh + p.D[js];
        Phi = p.G[js] * Phi;
        Phi.col(c.mL) += p.B[js];
        for (int k = 0; k < p.nu; ++k) Phi.col(c.u0 + j * p.nu + k) += p.H[js].col(k);
        if (c.s0 >= 0)
            for (int r = 0; r < p.nx; ++r) {
                Phi(r, c.s0 + 2 * j * p.nx + r) -= 1.0;
                Phi(r, c.s0 + (2 * j + 1) * p.nx + r) += 1.0;
            }
    }
    // End state (eqs. 32-33): beta_m m_L + E tau -/+ e vs X_f - Xh(m).
    for (int r = 0; r < p.nx; ++r) {
        emit(Phi.row(r), -kInf, p.xTarget(r) - xh(r), gEnd, {{c.e0 + r, -1.0}});
        emit(Phi.row(r), p.xTarget(r) - xh(r), kInf, gEnd, {{c.e0 + r, 1.0}});
    }
    addPolishRows(lp, p, c);
    return finish(lp, p, c, o, cancel, t0, false);
}

} // namespace maxload
