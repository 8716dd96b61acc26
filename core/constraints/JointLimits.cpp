#include "constraints/JointLimits.h"

#include "support/Format.h"

#include <cmath>

namespace maxload {

void JointLimits::addTo(const LinearizationPoint&, LinearizedProblem& p) const {
    const auto& freeJ = sc_.model.freeJoints();
    const int nq = p.nx - p.nu;
    p.xLower.resize(p.nx, p.m + 1), p.xUpper.resize(p.nx, p.m + 1);
    for (int j = 1; j <= p.m; ++j)
        for (int r = 0; r < p.nx; ++r) {
            double lo = -kInf, hi = kInf;
            if (r < nq) {
                const Joint& J = sc_.model.joint(freeJ[static_cast<size_t>(r)]);
                lo = J.lower, hi = J.upper;
            }
            p.xLower(r, j) = lo, p.xUpper(r, j) = hi;
        }
    p.uLower = MatX::Constant(p.nu, p.controlNodes, -kInf);
    p.uUpper = MatX::Constant(p.nu, p.controlNodes, kInf);
}

namespace {
struct LimitViolation {
    double amount = 0.0; ///< rad or m
    int joint = -1;
    double time = 0.0;
};
void worstAt(const RobotModel& model, const VecX& q, double time, LimitViolation& w) {
    for (int i = 0; i < model.dof(); ++i) {
        const Joint& J = model.joint(i);
        const double v = std::max(q(i) - J.upper, J.lower - q(i));
        if (v > w.amount) w = {v, i, time};
    }
}
} // namespace

FamilyCheck JointLimits::check(const Trajectory& t, const FamilyCheckOptions& o) const {
    FamilyCheck c;
    c.family = name();
    c.unit = "rad or m";
    LimitViolation nodes, fine;
    for (int j = 0; j <= t.points; ++j) worstAt(sc_.model, t.q.col(j), t.time(j), nodes);
    c.atNodes = nodes.amount;
    constexpr double kTolerance = 1e-9; // rad or m: bounds hold exactly in the LP
    c.tolerance = kTolerance;
    c.passed = nodes.amount <= kTolerance;
    c.betweenNodes = std::nan("");
    if (o.simulate) {
        const Trajectory smooth = o.rates == NodeRates::EulerForward ? smoothedNodes(t) : t;
        VecX q, qd, qdd;
        const int N = t.points * o.refine;
        for (int k = 0; k <= N; ++k) {
            const double time = t.duration * k / N;
            interpolateTrajectory(smooth, time, q, qd, qdd);
            worstAt(sc_.model, q, time, fine);
        }
        c.betweenNodes = fine.amount;
    }
    const LimitViolation& worst = fine.amount > nodes.amount ? fine : nodes;
    if (worst.joint >= 0)
        c.where =
            formatted("%s at t = %.4g s", sc_.model.joint(worst.joint).name.c_str(), worst.time);
    return c;
}

} // namespace maxload
