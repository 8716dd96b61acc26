#include "sensitivity/Sensitivity.h"

#include "ilp/IlpWorkspace.h"
#include "ilp/TranscribedNlp.h"
#include "support/Format.h"

#include <Eigen/LU>

#include <chrono>
#include <cmath>

namespace maxload {

namespace {
/// A scene parameter to differentiate: its path, words and current value.
struct Parameter {
    std::string path, label, unit, kind;
    double value = 0.0;
};

/// The parameters of a scene's result: every motor's K1 and K2 (a prescribed joint's only where
/// its window is a constraint), T, the reserve, the clearance (with geometry), the end
/// tolerances, and the limits of the joints the result holds at a limit.
std::vector<Parameter> parametersOf(const Scenario& sc, const IlpResult& r) {
    std::vector<Parameter> out;
    const RobotModel& model = sc.model;
    for (int j = 0; j < model.dof(); ++j) {
        const Joint& joint = model.joint(j);
        const int a = model.actuatorOfJoint(j);
        if (a < 0 || (model.isPrescribed(j) && !sc.task.limitPrescribedTorque)) continue;
        const bool prismatic = joint.type == JointType::Prismatic;
        const std::string torque = prismatic ? "N" : "N·m";
        const std::string base = "joints." + joint.name + ".motor.";
        out.push_back(
            {base + "K1", joint.name + " stall torque K1", torque, "motor", joint.motor.K1});
        out.push_back({base + "K2", joint.name + " speed slope K2",
                       torque + (prismatic ? "·s/m" : "·s/rad"), "motor", joint.motor.K2});
    }
    out.push_back({"task.duration", "motion time T", "s", "duration", sc.task.duration});
    if (sc.task.torqueReserve > 0)
        out.push_back({"task.torque_reserve", "torque reserve", "share of K1", "reserve",
                       sc.task.torqueReserve});
    if (!sc.geometry.empty())
        out.push_back(
            {"geometry.clearance", "clearance d_min", "m", "clearance", sc.geometry.clearance});
    // a tolerance of 0 is differentiated one-sidedly by nature: stated at +delta only below
    out.push_back({"task.end_tolerance.position", "end position tolerance", "rad or m",
                   "end tolerance", sc.task.endTolerancePosition});
    for (int f : model.freeJoints()) {
        const Joint& joint = model.joint(f);
        const std::string unit = joint.type == JointType::Prismatic ? "m" : "rad";
        for (int side = 0; side < 2; ++side) {
            const double limit = side ? joint.upper : joint.lower;
            if (!std::isfinite(limit)) continue;
            bool held = false;
            for (int k = 1; k <= r.optimal.points && !held; ++k)
                held = std::abs(r.optimal.q(f, k) - limit) <= 1e-7 * (1 + std::abs(limit));
            if (held)
                out.push_back({"joints." + joint.name + ".limits." + (side ? "upper" : "lower"),
                               joint.name + (side ? " upper" : " lower") + " limit", unit,
                               "joint limit", limit});
        }
    }
    return out;
}

/// The problem's rows, bounds and costs at x* under a changed scene (the same NLP's shape).
struct Perturbed {
    bool ok = false;
    std::string why;
    std::vector<double> cost, g, gLower, gUpper, xLower, xUpper;
};

Perturbed perturbedAt(const SceneDocument& sd, const IlpWorkspace& base, const Parameter& p,
                      double value, const Iterate& zStar, const std::vector<double>& x) {
    Perturbed out;
    try {
        SceneDocument changed = sd;
        applyOverride(changed.doc, p.path, numberText(value, 17));
        const LoadedScenario ls = scenarioFromDocument(changed);
        IlpWorkspace ws(ls.scenario);
        ws.adopt(base);
        const TranscribedNlp nlp(ws, zStar);
        if (nlp.variables() != static_cast<int>(x.size())) {
            out.why = "the changed scene's problem has other columns";
            return out;
        }
        const TranscribedNlp::Evaluation ev = nlp.evaluate(x.data());
        if (!ev.finite) {
            out.why = "the changed scene's rows are not finite at the optimum";
            return out;
        }
        out.cost = nlp.cost();
        out.g = ev.g;
        out.gLower = nlp.rowLower(), out.gUpper = nlp.rowUpper();
        out.xLower = nlp.columnLower(), out.xUpper = nlp.columnUpper();
        out.ok = true;
    } catch (const std::exception& e) {
        out.why = e.what();
    }
    return out;
}

/// The bound a row holds at x (an equality's, or the nearer of two) for multiplier l.
double heldBound(double l, double g, double lo, double hi) {
    if (l > 0) return hi;
    if (l < 0) return lo;
    return std::abs(g - lo) <= std::abs(hi - g) ? lo : hi;
}

/// The active set at x* and the dependence among its gradients (LICQ): the rows within 1e-7 of
/// a bound, the columns at a bound; a basis of the multiplier directions
/// mu (over the active rows) with J_act' mu = 0 on every column not at a bound.
struct ActiveSet {
    std::vector<int> rows;
    std::vector<char> columnAtBound;
    MatX dependence; ///< active rows x directions
    int bounds = 0;
};

ActiveSet activeSetAt(const TranscribedNlp& nlp, const std::vector<double>& x,
                      const TranscribedNlp::Evaluation& ev) {
    ActiveSet a;
    const int n = nlp.variables(), m = nlp.constraints();
    for (int i = 0; i < m; ++i) {
        const double g = ev.g[size_t(i)], lo = nlp.rowLower()[size_t(i)],
                     hi = nlp.rowUpper()[size_t(i)];
        const bool near = (std::isfinite(lo) && std::abs(g - lo) <= 1e-7 * (1 + std::abs(lo))) ||
                          (std::isfinite(hi) && std::abs(hi - g) <= 1e-7 * (1 + std::abs(hi)));
        // (an interior point's multiplier of an inactive row is ~mu / slack, not 0: the
        // distance decides)
        if (near) a.rows.push_back(i);
    }
    a.columnAtBound.assign(size_t(n), 0);
    std::vector<int> freeIndex(size_t(n), -1);
    int nFree = 0;
    for (int k = 0; k < n; ++k) {
        const double lo = nlp.columnLower()[size_t(k)], hi = nlp.columnUpper()[size_t(k)];
        const double xk = x[size_t(k)];
        const bool at = (std::isfinite(lo) && std::abs(xk - lo) <= 1e-9 * (1 + std::abs(lo))) ||
                        (std::isfinite(hi) && std::abs(hi - xk) <= 1e-9 * (1 + std::abs(hi)));
        a.columnAtBound[size_t(k)] = at;
        a.bounds += at;
        if (!at) freeIndex[size_t(k)] = nFree++;
    }
    std::vector<int> position(size_t(m), -1);
    for (size_t q = 0; q < a.rows.size(); ++q) position[size_t(a.rows[q])] = static_cast<int>(q);
    MatX Jt = MatX::Zero(nFree, static_cast<Eigen::Index>(a.rows.size()));
    const auto& jr = nlp.jacobianRows();
    const auto& jc = nlp.jacobianColumns();
    for (size_t e = 0; e < jr.size(); ++e) {
        const int q = position[size_t(jr[e])], f = freeIndex[size_t(jc[e])];
        if (q >= 0 && f >= 0) Jt(f, q) = ev.jacobian[e];
    }
    VecX norms = Jt.colwise().norm().transpose();
    for (Eigen::Index q = 0; q < Jt.cols(); ++q)
        if (norms(q) > 0) Jt.col(q) /= norms(q);
    Eigen::FullPivLU<MatX> lu(Jt);
    lu.setThreshold(1e-9);
    MatX K = lu.dimensionOfKernel() > 0 ? MatX(lu.kernel()) : MatX(Jt.cols(), 0);
    for (Eigen::Index q = 0; q < K.rows(); ++q)
        K.row(q) /= norms(q) > 0 ? norms(q) : 1.0; // back to the rows' own scale
    a.dependence = K;
    return a;
}
} // namespace

SensitivityReport sensitivities(const SceneDocument& sd, const Scenario& sc, const IlpResult& r,
                                const std::atomic<bool>* cancel) {
    const auto t0 = std::chrono::steady_clock::now();
    SensitivityReport rep;
    const OptimalityReport& o = r.optimality;
    if (!o.computed) {
        rep.why = "the result is not a converged ILP optimum";
        return rep;
    }
    if (!o.certified) {
        rep.why = formatted("the point is not certified a local optimum (KKT residual %.3g): "
                            "the multipliers do not hold its sensitivities (solver.refine = "
                            "\"ipopt\" takes it to a KKT point)",
                            o.kkt.residual());
        return rep;
    }
    IlpWorkspace ws(sc);
    ws.start(r.initial);
    const Iterate zStar = ws.fromTrajectory(r.optimal);
    const TranscribedNlp nlp(ws, zStar);
    const std::vector<double>& x = o.x;
    const std::vector<double>& lambda = o.lambda;
    if (x.size() != size_t(nlp.variables()) || lambda.size() != size_t(nlp.constraints())) {
        rep.why = "the result's multipliers do not match its problem";
        return rep;
    }
    const TranscribedNlp::Evaluation ev = nlp.evaluate(x.data());
    const std::vector<double> jtl = nlp.rowsGradient(ev, lambda.data());
    std::vector<double> d(x.size());
    for (size_t k = 0; k < x.size(); ++k) d[k] = nlp.cost()[k] - jtl[k];
    const ActiveSet active = activeSetAt(nlp, x, ev);
    rep.activeRows = static_cast<int>(active.rows.size());
    rep.activeBounds = active.bounds;
    rep.dependentDirections = static_cast<int>(active.dependence.cols());
    // J' mu on the columns at a bound, per dependence direction (absorbed by their multipliers)
    const auto& jr = nlp.jacobianRows();
    const auto& jc = nlp.jacobianColumns();
    std::vector<int> position(size_t(nlp.constraints()), -1);
    for (size_t q = 0; q < active.rows.size(); ++q)
        position[size_t(active.rows[q])] = static_cast<int>(q);
    MatX boundShare = MatX::Zero(nlp.variables(), active.dependence.cols());
    for (size_t e = 0; e < jr.size(); ++e) {
        const int q = position[size_t(jr[e])];
        if (q >= 0 && active.columnAtBound[size_t(jc[e])])
            boundShare.row(jc[e]) += ev.jacobian[e] * active.dependence.row(q);
    }

    for (const Parameter& p : parametersOf(sc, r)) {
        if (cancel && cancel->load()) break;
        Sensitivity s{p.path, p.label, p.unit, p.kind, p.value};
        // a zero tolerance or reserve can only grow: a forward difference there
        const bool oneSided = p.value == 0.0;
        const double delta =
            1e-4 * std::max(std::abs(p.value), p.kind == "end tolerance" ? 1e-4 : 1e-3);
        const Perturbed up = perturbedAt(sd, ws, p, p.value + delta, zStar, x);
        const Perturbed down =
            oneSided ? Perturbed{} : perturbedAt(sd, ws, p, p.value - delta, zStar, x);
        if (!up.ok || (!oneSided && !down.ok)) continue; // (a change the scene refuses)
        auto phi = [&](const Perturbed& q, std::vector<double>* dr, std::vector<double>* db) {
            double v = 0.0;
            for (size_t k = 0; k < x.size(); ++k) v += q.cost[k] * x[k];
            for (size_t i = 0; i < lambda.size(); ++i) {
                const double b = heldBound(lambda[i], ev.g[i], q.gLower[i], q.gUpper[i]);
                const double ri = q.g[i] - (std::isfinite(b) ? b : 0.0);
                if (dr) (*dr)[i] = ri;
                v -= lambda[i] * ri;
            }
            for (size_t k = 0; k < x.size(); ++k) {
                const double b = d[k] > 0 ? q.xUpper[k] : q.xLower[k];
                // a column fixed in the problem (e with a zero tolerance) holds both bounds:
                // either one moving moves what it holds
                const bool fixed = nlp.columnLower()[k] == nlp.columnUpper()[k];
                const double held = fixed ? q.xLower[k] + q.xUpper[k]
                                    : std::abs(x[k] - q.xLower[k]) <= std::abs(q.xUpper[k] - x[k])
                                        ? q.xLower[k]
                                        : q.xUpper[k];
                if (db) (*db)[k] = std::isfinite(held) ? held : 0.0;
                if (d[k] != 0.0 && std::isfinite(b)) v += d[k] * b;
            }
            return v;
        };
        std::vector<double> rUp(lambda.size()), rDown(lambda.size()), bUp(x.size()),
            bDown(x.size());
        const double phiUp = phi(up, &rUp, &bUp);
        const Perturbed& lowSide = oneSided ? Perturbed{} : down;
        double phiDown = 0.0;
        if (oneSided) {
            // the unperturbed value of the same expression, from the base problem's own data
            Perturbed here;
            here.cost = nlp.cost(), here.g = ev.g, here.gLower = nlp.rowLower();
            here.gUpper = nlp.rowUpper(), here.xLower = nlp.columnLower();
            here.xUpper = nlp.columnUpper();
            phiDown = phi(here, &rDown, &bDown);
        } else {
            phiDown = phi(lowSide, &rDown, &bDown);
        }
        const double span = oneSided ? delta : 2 * delta;
        s.derivative = (phiUp - phiDown) / span;
        // along each dependence direction mu the multipliers may move: the derivative moves by
        // -(mu . dr/dp) - sum over columns at a bound of (J' mu)_k db_k/dp
        for (Eigen::Index c = 0; c < active.dependence.cols(); ++c) {
            double change = 0.0, size = 0.0;
            for (size_t q = 0; q < active.rows.size(); ++q) {
                const size_t i = size_t(active.rows[q]);
                const double t = active.dependence(Eigen::Index(q), c) * (rUp[i] - rDown[i]) / span;
                change -= t, size += std::abs(t);
            }
            for (int k = 0; k < nlp.variables(); ++k) {
                if (!active.columnAtBound[size_t(k)] || boundShare(k, c) == 0.0) continue;
                const double t = boundShare(k, c) * (bUp[size_t(k)] - bDown[size_t(k)]) / span;
                change -= t, size += std::abs(t);
            }
            if (std::abs(change) > 1e-6 * size && std::abs(change) > 1e-12) s.degenerate = true;
        }
        if (s.degenerate) s.derivative = std::nan("");
        rep.items.push_back(s);
    }
    rep.computed = true;
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
}

} // namespace maxload
