#include "transcription/Trajectory.h"

#include "dynamics/ConstrainedDynamics.h"
#include "kinematics/Kinematics.h"
#include "transcription/Transcription.h"

#include <algorithm>
#include <cmath>
#include <tuple>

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

namespace {
/// The velocity coordinates' defect rows: nu and nu' of every node (a rail's: qd and qdd).
std::pair<MatX, MatX> velocityCoordinates(const RobotModel& model, const Trajectory& t) {
    const int na = model.actuators().count();
    MatX nu(na, t.points + 1), nuDot(na, t.points + 1);
    for (int j = 0; j <= t.points; ++j) {
        nu.col(j) = actuatorSpeeds(model, t.q.col(j), t.qd.col(j));
        nuDot.col(j) = actuatorAccelerations(model, t.q.col(j), t.qd.col(j), t.qdd.col(j));
    }
    return {nu, nuDot};
}
} // namespace

double trajectoryDefect(const RobotModel& model, const Trajectory& t) {
    if (model.base().kind != BaseKind::DifferentialDrive) return trajectoryDefect(t);
    Trajectory v = t; // q against qd, and nu against nu'
    std::tie(v.qd, v.qdd) = velocityCoordinates(model, t);
    const double h = t.h();
    const bool euler = t.transcription == Transcription::Euler;
    double d = 0.0;
    for (int j = 0; j < t.points; ++j) {
        const VecX rates =
            euler ? VecX(h * t.qd.col(j)) : VecX(0.5 * h * (t.qd.col(j) + t.qd.col(j + 1)));
        d = std::max(d, (t.q.col(j + 1) - t.q.col(j) - rates).cwiseAbs().maxCoeff());
        const VecX acc =
            euler ? VecX(h * v.qdd.col(j)) : VecX(0.5 * h * (v.qdd.col(j) + v.qdd.col(j + 1)));
        d = std::max(d, (v.qd.col(j + 1) - v.qd.col(j) - acc).cwiseAbs().maxCoeff());
    }
    return d;
}

BaseMotion baseMotion(const RobotModel& model, const Trajectory& t) {
    if (model.base().kind != BaseKind::DifferentialDrive) return {};
    const DifferentialDrive& w = model.base().drive;
    const int m = t.points;
    return {t.q(w.phi, m) - t.q(w.phi, 0),
            std::hypot(t.q(w.x, m) - t.q(w.x, 0), t.q(w.y, m) - t.q(w.y, 0))};
}

NonholonomicResidual nonholonomicResidual(const RobotModel& model, const Trajectory& t,
                                          int refine) {
    NonholonomicResidual r;
    if (model.base().constraintCount() == 0) return r;
    auto residual = [&](const VecX& q, const VecX& qd) {
        return (nonholonomicJacobian(model, q) * qd).cwiseAbs().maxCoeff();
    };
    for (int j = 0; j <= t.points; ++j)
        r.nodes = std::max(r.nodes, residual(t.q.col(j), t.qd.col(j)));
    // the rates of the interpolated positions: what a base that follows them must roll at
    const bool euler = t.transcription == Transcription::Euler;
    for (int j = 0; j < t.points; ++j)
        for (int k = 0; k <= refine; ++k) {
            const double s = double(k) / refine;
            const VecX qd =
                euler ? VecX(t.qd.col(j)) : VecX((1 - s) * t.qd.col(j) + s * t.qd.col(j + 1));
            const double v = residual(positionAt(t, j, s), qd);
            if (v > r.fine) r.fine = v, r.fineTime = t.time(j) + s * t.h();
        }
    return r;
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

} // namespace maxload
