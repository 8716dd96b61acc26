#include "checks/SolutionChecks.h"

#include "constraints/TorqueWindows.h"
#include "dynamics/Dynamics.h"
#include "kinematics/Kinematics.h"
#include "transcription/Transcription.h"

#include <cmath>

namespace maxload {

void interpolateTrajectory(const Trajectory& t, double time, VecX& q, VecX& qd, VecX& qdd) {
    const double H = t.h();
    int j = static_cast<int>(std::floor(time / H));
    j = std::clamp(j, 0, t.points - 1);
    const double s = std::clamp((time - j * H) / H, 0.0, 1.0);
    const Eigen::Index n = t.q.rows();
    q.resize(n), qd.resize(n), qdd.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const double c0 = t.q(i, j), c1 = H * t.qd(i, j), c2 = 0.5 * H * H * t.qdd(i, j);
        const double P = t.q(i, j + 1) - c0 - c1 - c2;
        const double V = H * t.qd(i, j + 1) - c1 - 2 * c2;
        const double A = H * H * t.qdd(i, j + 1) - 2 * c2;
        const double c3 = 10 * P - 4 * V + 0.5 * A, c4 = -15 * P + 7 * V - A,
                     c5 = 6 * P - 3 * V + 0.5 * A;
        q(i) = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
        qd(i) = (c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / H;
        qdd(i) = (2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))) / (H * H);
    }
}

Trajectory smoothedNodes(const Trajectory& t) {
    Trajectory s = t;
    const int m = t.points;
    const double h = t.h();
    for (int j = 1; j < m; ++j) {
        s.qd.col(j) = (t.q.col(j + 1) - t.q.col(j - 1)) / (2 * h);
        s.qdd.col(j) = (t.q.col(j + 1) - 2 * t.q.col(j) + t.q.col(j - 1)) / (h * h);
    }
    // The ends: ghost nodes at rest beyond them (q(-1) = q(0), q(m+1) = q(m)), so that the same
    // central differences apply there as inside.
    s.qd.col(0) = (t.q.col(1) - t.q.col(0)) / (2 * h);
    s.qdd.col(0) = (t.q.col(1) - t.q.col(0)) / (h * h);
    s.qd.col(m) = (t.q.col(m) - t.q.col(m - 1)) / (2 * h);
    s.qdd.col(m) = (t.q.col(m - 1) - t.q.col(m)) / (h * h);
    return s;
}

double trajectoryDefect(const Trajectory& t) {
    const double h = t.h();
    const bool euler = t.transcription == Transcription::Euler;
    auto step = [&](const MatX& y, const MatX& yd, int j) {
        return euler ? VecX(y.col(j + 1) - y.col(j) - h * yd.col(j))
                     : VecX(y.col(j + 1) - y.col(j) - 0.5 * h * (yd.col(j) + yd.col(j + 1)));
    };
    double d = 0.0;
    for (int j = 0; j < t.points; ++j) {
        d = std::max(d, step(t.q, t.qd, j).cwiseAbs().maxCoeff());
        d = std::max(d, step(t.qd, t.qdd, j).cwiseAbs().maxCoeff());
    }
    return d;
}

int torqueReversals(const Eigen::Ref<const VecX>& series, double threshold) {
    int count = 0;
    for (Eigen::Index k = 1; k + 1 < series.size(); ++k) {
        const double before = series(k) - series(k - 1), after = series(k + 1) - series(k);
        if (before * after < 0 && std::fabs(before) > threshold && std::fabs(after) > threshold)
            ++count;
    }
    return count;
}

namespace {
/// The open-loop RK4 of the torques as the transcription interpolates them (held, or linear),
/// the prescribed joints on their interpolant: where the tool ends.
void simulateOpenLoop(const Scenario& sc, const Trajectory& t, const Trajectory& smooth,
                      int rk4Substeps, SolutionChecks& c) {
    const RobotModel& model = sc.model;
    const StateSpaceDynamics dyn(model);
    const int nf = dyn.freeCount();
    const VecX qGoal = t.q.col(t.points);
    VecX q, qd, qdd;
    VecX x(2 * nf);
    x << dyn.freePart(t.q.col(0)), dyn.freePart(t.qd.col(0));
    // (stages name their interval, as in checks/Tracking.cpp: a held torque is tau(j) at the
    // interval's own end too)
    auto rhs = [&](int j, double s, const VecX& xs) {
        interpolateTrajectory(smooth, (j + s) * t.h(), q, qd, qdd);
        PrescribedSample p{dyn.prescribedPart(q), dyn.prescribedPart(qd), dyn.prescribedPart(qdd)};
        const VecX tauF = dyn.freePart(sampleTrajectory(t, j, s).tau);
        VecX dx(2 * nf);
        dx << xs.tail(nf), dyn.acceleration(xs, tauF, t.loadMass, p);
        return dx;
    };
    const double H = t.h() / rk4Substeps, ds = 1.0 / rk4Substeps;
    for (int j = 0; j < t.points && x.allFinite(); ++j)
        for (int k = 0; k < rk4Substeps && x.allFinite(); ++k) {
            const double s0 = k * ds;
            const VecX k1 = rhs(j, s0, x);
            const VecX k2 = rhs(j, s0 + ds / 2, x + H / 2 * k1);
            const VecX k3 = rhs(j, s0 + ds / 2, x + H / 2 * k2);
            const VecX k4 = rhs(j, s0 + ds, x + H * k3);
            x += H / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
    const VecX qEnd = dyn.assemble(x.head(nf), dyn.prescribedPart(qGoal));
    c.rk4Tip = x.allFinite() ? toolPosition(model, qEnd) : Vec3::Constant(std::nan(""));
    c.rk4TipError =
        x.allFinite() ? (c.rk4Tip - sc.task.goal).norm() : std::numeric_limits<double>::infinity();
}
} // namespace

SolutionChecks checkSolution(const Scenario& sc, const Trajectory& t, NodeRates rates, int refine,
                             int rk4Substeps, bool simulate) {
    SolutionChecks c;
    c.refine = refine;
    c.rk4Substeps = rk4Substeps;
    c.transcription = t.transcription;
    const RobotModel& model = sc.model;
    const auto limited = limitedJoints(sc);
    c.torqueReserve = sc.task.torqueReserve;
    c.defect = trajectoryDefect(t);

    c.maxTorqueViolationNodes = windowViolationAtNodes(sc, t).amount;
    c.torqueReversalsPerJoint.assign(static_cast<size_t>(model.dof()), 0);
    for (int i : limited) {
        const int n = torqueReversals(t.tau.row(i).transpose(), 0.05 * model.joint(i).motor.K1);
        c.torqueReversalsPerJoint[static_cast<size_t>(i)] = n;
        if (n > c.torqueReversals || c.torqueReversalsJoint < 0)
            c.torqueReversals = n, c.torqueReversalsJoint = i;
    }

    c.endToolError = (toolPosition(model, t.q.col(t.points)) - sc.task.goal).norm();
    c.endRate = t.qd.col(t.points).cwiseAbs().maxCoeff();
    if (!simulate) {
        c.simulated = false;
        c.maxTorqueViolationFine = c.rk4TipError = std::nan("");
        c.rk4Tip = Vec3::Constant(std::nan(""));
        return c;
    }
    const Trajectory smooth = rates == NodeRates::EulerForward ? smoothedNodes(t) : t;
    const WindowViolation fine = windowViolationOnGrid(sc, smooth, refine);
    c.maxTorqueViolationFine = fine.amount, c.fineJoint = fine.joint, c.fineTime = fine.time;
    simulateOpenLoop(sc, t, smooth, rk4Substeps, c);
    return c;
}

} // namespace maxload
