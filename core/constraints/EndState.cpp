#include "constraints/EndState.h"

#include <cmath>

namespace maxload {

void EndState::addTo(const LinearizationPoint&, LinearizedProblem& p) const {
    const int nq = p.nx - p.nu, nv = p.nu;
    p.xTarget = target_;
    p.eMax.resize(p.nx);
    p.eMax.head(nq).setConstant(sc_.task.endTolerancePosition);
    p.eMax.tail(nv).setConstant(sc_.task.endToleranceVelocity);
    p.eWeight = VecX::Constant(p.nx, sc_.task.endErrorWeight);
}

FamilyCheck EndState::check(const Trajectory& t, const FamilyCheckOptions&) const {
    FamilyCheck c;
    c.family = name();
    c.unit = "rad, m, /s";
    c.nodesLabel = "at T";
    const int nq = dyn_.freeCount(), m = t.points;
    const VecX x = dyn_.stateOf(t.q.col(m), t.qd.col(m));
    int worst = -1;
    for (int r = 0; r < x.size(); ++r) {
        const double tolerance =
            r < nq ? sc_.task.endTolerancePosition : sc_.task.endToleranceVelocity;
        const double v = std::abs(x(r) - target_(r)) - tolerance;
        if (v > c.atNodes) c.atNodes = v, worst = r;
    }
    constexpr double kTolerance = 1e-9; // the LP's bound on e, up to rounding
    c.tolerance = kTolerance;
    c.passed = c.atNodes <= kTolerance;
    c.betweenNodes = std::nan("");
    if (worst >= 0) {
        // a velocity row is a control's speed (a rail's: its free joint's rate)
        const auto& model = sc_.model;
        c.where =
            worst < nq
                ? "position of " + model.joint(model.freeJoints()[static_cast<size_t>(worst)]).name
                : "velocity of " + model.actuatorName(dyn_.controlActuators()[size_t(worst - nq)]);
    }
    return c;
}

} // namespace maxload
