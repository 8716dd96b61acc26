#include "transcription/Transcription.h"

#include "support/Parallel.h"

#include "lp/LinearizedProblem.h"
#include "transcription/Trajectory.h"

#include <cmath>

namespace maxload {

const char* transcriptionName(Transcription tr) {
    switch (tr) {
    case Transcription::Euler:
        return "euler";
    case Transcription::Trapezoidal:
        return "trapezoidal";
    }
    return "?";
}

int controlCount(Transcription tr, int m) {
    return tr == Transcription::Euler ? m : m + 1;
}

IntervalWeights intervalWeights(Transcription tr, double s, double h) {
    if (tr == Transcription::Euler) return {s * h, 0.0, 1.0, 0.0};
    const double quad = 0.5 * s * s * h;
    return {s * h - quad, quad, 1.0 - s, s};
}

namespace {
/// The interval that holds `time` and the fraction s in it.
std::pair<int, double> intervalOf(const Trajectory& t, double time) {
    const double H = t.h();
    const int j = std::clamp(static_cast<int>(std::floor(time / H)), 0, t.points - 1);
    return {j, std::clamp((time - j * H) / H, 0.0, 1.0)};
}
} // namespace

VecX positionAt(const Trajectory& t, int j, double s) {
    if (s == 0.0) return t.q.col(j);
    if (s == 1.0) return t.q.col(j + 1); // a node exactly (a sampled initial trajectory too)
    const IntervalWeights w = intervalWeights(t.transcription, s, t.h());
    return t.q.col(j) + w.a0 * t.qd.col(j) + w.a1 * t.qd.col(j + 1);
}

TrajectorySample sampleTrajectory(const Trajectory& t, double time) {
    const auto [j, s] = intervalOf(t, time);
    return sampleTrajectory(t, j, s);
}

TrajectorySample sampleTrajectory(const Trajectory& t, int j, double s) {
    const IntervalWeights w = intervalWeights(t.transcription, s, t.h());
    TrajectorySample out;
    out.q = t.q.col(j) + w.a0 * t.qd.col(j) + w.a1 * t.qd.col(j + 1);
    out.qd = t.qd.col(j) + w.a0 * t.qdd.col(j) + w.a1 * t.qdd.col(j + 1);
    out.qdd = t.transcription == Transcription::Euler
                  ? VecX(t.qdd.col(j))
                  : VecX((1 - s) * t.qdd.col(j) + s * t.qdd.col(j + 1));
    out.tau = w.c0 * t.tau.col(j);
    if (w.c1 != 0.0) out.tau += w.c1 * t.tau.col(j + 1);
    return out;
}

namespace {
/// q_p = (X_z - offset) / c at the start and the end of the redundancy function that prescribes
/// prescribed joint k.
std::pair<double, double> prescribedEnds(const Scenario& sc, int k) {
    const RobotModel& model = sc.model;
    const int joint = model.prescribedJoints()[static_cast<size_t>(k)];
    size_t fi = 0;
    while (model.redundancy()[fi].prescribed != joint) ++fi;
    const auto& g = model.redundancy()[fi];
    const double c = g.coefficients(g.prescribed);
    return {(sc.task.redundancyStart[fi] - g.offset) / c,
            (sc.task.redundancyEnd[fi] - g.offset) / c};
}
} // namespace

PrescribedSample prescribedLaw(const Scenario& sc, double time) {
    const int np = static_cast<int>(sc.model.prescribedJoints().size());
    const double T = sc.task.duration;
    const TimeLawValue law = evaluateTimeLaw(sc.task.timeLaw, std::clamp(time / T, 0.0, 1.0));
    PrescribedSample p{VecX(np), VecX(np), VecX(np)};
    for (int k = 0; k < np; ++k) {
        const auto [q0, q1] = prescribedEnds(sc, k);
        p.q(k) = q0 + (q1 - q0) * law.s;
        p.qd(k) = (q1 - q0) * law.ds / T;
        p.qdd(k) = (q1 - q0) * law.dds / (T * T);
    }
    return p;
}

namespace {
/// The law's node velocities, scaled so that euler's rule q(j+1) = q(j) + h qd(j) ends at q1;
/// qdd the velocities' forward differences, so both rules hold exactly.
void eulerMotion(const VecX& v0, double q0, double q1, double h, PrescribedMotion& pm, int k) {
    const int m = static_cast<int>(v0.size()) - 1;
    const double travelled = h * v0.head(m).sum();
    const VecX v = v0 * (travelled != 0.0 ? (q1 - q0) / travelled : 1.0);
    pm.q(k, 0) = q0;
    for (int j = 0; j < m; ++j) pm.q(k, j + 1) = pm.q(k, j) + h * v(j);
    pm.q(k, m) = q1; // exact up to rounding; make it exact
    pm.qd.row(k) = v.transpose();
    for (int j = 0; j < m; ++j) pm.qdd(k, j) = (v(j + 1) - v(j)) / h;
    pm.qdd(k, m) = pm.qdd(k, m - 1);
}

/// trapezoidal, for a law whose acceleration is linear (the cubic): the law's node velocities,
/// the positions the rule integrates from them, and the law's accelerations, all scaled so
/// that q ends at q1. The velocity rule then holds exactly, as it does for the free joints.
void linearAccelerationMotion(const VecX& v0, const VecX& a0, double q0, double q1, double h,
                              PrescribedMotion& pm, int k) {
    const int m = static_cast<int>(v0.size()) - 1;
    const double travelled = 0.5 * h * (v0.head(m).sum() + v0.tail(m).sum());
    const double scale = travelled != 0.0 ? (q1 - q0) / travelled : 1.0;
    const VecX v = v0 * scale, a = a0 * scale;
    pm.q(k, 0) = q0;
    for (int j = 0; j < m; ++j) pm.q(k, j + 1) = pm.q(k, j) + 0.5 * h * (v(j) + v(j + 1));
    pm.q(k, m) = q1; // exact up to rounding; make it exact
    pm.qd.row(k) = v.transpose();
    pm.qdd.row(k) = a.transpose();
}

/// trapezoidal, for any other law (the quintic): the law's node accelerations, and the
/// velocities and positions the rule integrates from them (qd(j+1) = qd(j) + h/2 (qdd(j) +
/// qdd(j+1)), then the same for q), all scaled so that q ends at q1. The law's own velocities
/// would miss the velocity rule where its acceleration is not linear (the quintic law's by
/// 4.6e-5 rad/s on the paper's task). The laws' accelerations are odd about the middle of the
/// motion, so the integrated velocity ends at rest.
void integratedAccelerationMotion(const VecX& a0, double q0, double q1, double h,
                                  PrescribedMotion& pm, int k) {
    const int m = static_cast<int>(a0.size()) - 1;
    VecX v(m + 1), q(m + 1);
    v(0) = 0.0, q(0) = 0.0;
    for (int j = 0; j < m; ++j) {
        v(j + 1) = v(j) + 0.5 * h * (a0(j) + a0(j + 1));
        q(j + 1) = q(j) + 0.5 * h * (v(j) + v(j + 1));
    }
    v(m) = 0.0; // rest at the goal: zero up to rounding, by the law's symmetry
    const double scale = q(m) != 0.0 ? (q1 - q0) / q(m) : 1.0;
    pm.q.row(k) = (q0 + scale * q.array()).transpose();
    pm.q(k, m) = q1; // exact up to rounding; make it exact
    pm.qd.row(k) = scale * v.transpose();
    pm.qdd.row(k) = scale * a0.transpose();
}
} // namespace

PrescribedMotion prescribedMotion(const Scenario& sc) {
    const int m = sc.task.points;
    const double T = sc.task.duration, h = T / m;
    const int np = static_cast<int>(sc.model.prescribedJoints().size());
    PrescribedMotion pm{MatX::Zero(np, m + 1), MatX::Zero(np, m + 1), MatX::Zero(np, m + 1)};
    for (int k = 0; k < np; ++k) {
        const auto [q0, q1] = prescribedEnds(sc, k);
        VecX v(m + 1), a(m + 1);
        for (int j = 0; j <= m; ++j) {
            const TimeLawValue law = evaluateTimeLaw(sc.task.timeLaw, double(j) / m);
            v(j) = (q1 - q0) * law.ds / T;
            a(j) = (q1 - q0) * law.dds / (T * T);
        }
        if (sc.solver.transcription == Transcription::Euler)
            eulerMotion(v, q0, q1, h, pm, k);
        else if (accelerationIsLinear(sc.task.timeLaw))
            linearAccelerationMotion(v, a, q0, q1, h, pm, k);
        else
            integratedAccelerationMotion(a, q0, q1, h, pm, k);
    }
    return pm;
}

TranscribedDynamics::TranscribedDynamics(const Scenario& sc, const StateSpaceDynamics& dyn)
    : dyn_(dyn), kind_(sc.solver.transcription), m_(sc.task.points), nf_(dyn.freeCount()),
      nv_(dyn.velocityCount()), h_(sc.task.duration / sc.task.points), pm_(prescribedMotion(sc)) {}

VecX TranscribedDynamics::derivative(int j, const VecX& x, const VecX& tauFree,
                                     double loadMass) const {
    VecX F(nf_ + nv_);
    F << dyn_.positionRate(x, sample(j)), dyn_.acceleration(x, tauFree, loadMass, sample(j));
    return F;
}

double TranscribedDynamics::defect(const MatX& X, const MatX& u, double loadMass) const {
    double d = 0.0;
    VecX Fj = derivative(0, X.col(0), u.col(0), loadMass);
    for (int j = 0; j < m_; ++j) {
        VecX r;
        if (kind_ == Transcription::Euler) {
            r = X.col(j + 1) - X.col(j) - h_ * Fj; // eq. (13)
            if (j + 1 < m_) Fj = derivative(j + 1, X.col(j + 1), u.col(j + 1), loadMass);
        } else {
            const VecX Fn = derivative(j + 1, X.col(j + 1), u.col(j + 1), loadMass);
            r = X.col(j + 1) - X.col(j) - 0.5 * h_ * (Fj + Fn);
            Fj = Fn;
        }
        if (!r.allFinite()) return kInf;
        d = std::max(d, r.cwiseAbs().maxCoeff());
    }
    return d;
}

std::vector<StateSpaceDynamics::Linearization>
TranscribedDynamics::linearize(const MatX& X, const MatX& u, double loadMass,
                               LinearizedProblem& p) const {
    const int nx = nf_ + nv_, nc = controls();
    // q_f' = v_f (a rail: exact ones and zeros in the rows, kept exact below) or (S nu)_f
    const bool kinematicRows = dyn_.wheeled();
    // the dynamics at every control node, each independent of the others
    std::vector<StateSpaceDynamics::Linearization> L(static_cast<size_t>(nc));
    parallelRanges(nc, threads_, [&](int begin, int end) {
        for (int j = begin; j < end; ++j)
            L[static_cast<size_t>(j)] = dyn_.linearize(X.col(j), u.col(j), loadMass, sample(j));
    });
    // F(X, tau, m_L) ~ F_j + A_j dX + Bt_j dtau + c_j dm_L at every control node (eq. 14)
    std::vector<MatX> A(static_cast<size_t>(nc)), Bt(static_cast<size_t>(nc));
    std::vector<VecX> c(static_cast<size_t>(nc)), d(static_cast<size_t>(nc));
    for (int j = 0; j < nc; ++j) {
        const auto js = static_cast<size_t>(j);
        const auto& Lj = L[js];
        A[js] = MatX::Zero(nx, nx);
        if (kinematicRows)
            A[js].topRows(nf_) = Lj.dqdotdx;
        else
            A[js].topRightCorner(nf_, nf_).setIdentity();
        A[js].bottomRows(nv_) = Lj.dfdx;
        Bt[js] = MatX::Zero(nx, nv_);
        Bt[js].bottomRows(nv_) = Lj.dfdtau;
        c[js] = VecX::Zero(nx);
        c[js].tail(nv_) = Lj.dfdm;
        VecX F(nx);
        F << (kinematicRows ? Lj.qdot : VecX(X.col(j).tail(nf_))), Lj.f;
        // the affine part: F - A X - Bt tau - c m_L (eqs. 18-19 without the h)
        d[js] = F - A[js] * X.col(j) - Bt[js] * u.col(j) - c[js] * loadMass;
    }
    const auto ms = static_cast<size_t>(m_);
    p.G.assign(ms, MatX()), p.H.assign(ms, MatX()), p.B.assign(ms, VecX()), p.D.assign(ms, VecX());
    p.E.clear(), p.Hn.clear();
    const MatX I = MatX::Identity(nx, nx), If = MatX::Identity(nf_, nf_);
    if (kind_ == Transcription::Euler) {
        for (size_t j = 0; j < ms; ++j) {
            p.G[j] = I + h_ * A[j];                                        // eq. (15)
            if (!kinematicRows) p.G[j].topRightCorner(nf_, nf_) = h_ * If; // exact zeros kept
            p.H[j] = h_ * Bt[j];                                           // eq. (16)
            p.B[j] = h_ * c[j];                                            // eq. (17)
            p.D[j] = h_ * d[j];                                            // eqs. (18-19)
        }
        return L;
    }
    // trapezoidal: (I - h/2 A_j+1) X(j+1) = (I + h/2 A_j) X(j) + h/2 (Bt_j tau_j + Bt_j+1 tau_j+1
    //              + (c_j + c_j+1) m_L + d_j + d_j+1)
    p.E.assign(ms, MatX()), p.Hn.assign(ms, MatX());
    const double hh = 0.5 * h_;
    for (size_t j = 0; j < ms; ++j) {
        p.E[j] = I - hh * A[j + 1];
        p.G[j] = I + hh * A[j];
        if (!kinematicRows) {
            p.E[j].topRightCorner(nf_, nf_) = -hh * If;
            p.G[j].topRightCorner(nf_, nf_) = hh * If;
        }
        p.H[j] = hh * Bt[j];
        p.Hn[j] = hh * Bt[j + 1];
        p.B[j] = hh * (c[j] + c[j + 1]);
        p.D[j] = hh * (d[j] + d[j + 1]);
    }
    return L;
}

} // namespace maxload
