#include "constraints/EndState.h"

#include <cmath>

namespace maxload {

void EndState::addTo(const LinearizationPoint&, LinearizedProblem& p) const {
    const int nf = p.nu;
    p.xTarget = target_;
    p.eMax.resize(p.nx);
    p.eMax.head(nf).setConstant(sc_.task.endTolerancePosition);
    p.eMax.tail(nf).setConstant(sc_.task.endToleranceVelocity);
    p.eWeight = VecX::Constant(p.nx, sc_.task.endErrorWeight);
}

FamilyCheck EndState::check(const Trajectory& t, const FamilyCheckOptions&) const {
    FamilyCheck c;
    c.family = name();
    c.unit = "rad, m, /s";
    c.nodesLabel = "at T";
    const int nf = dyn_.freeCount(), m = t.points;
    VecX x(2 * nf);
    x << dyn_.freePart(t.q.col(m)), dyn_.freePart(t.qd.col(m));
    int worst = -1;
    for (int r = 0; r < 2 * nf; ++r) {
        const double tolerance =
            r < nf ? sc_.task.endTolerancePosition : sc_.task.endToleranceVelocity;
        const double v = std::abs(x(r) - target_(r)) - tolerance;
        if (v > c.atNodes) c.atNodes = v, worst = r;
    }
    constexpr double kTolerance = 1e-9; // the LP's bound on e, up to rounding
    c.tolerance = kTolerance;
    c.passed = c.atNodes <= kTolerance;
    c.betweenNodes = std::nan("");
    if (worst >= 0) {
        const auto& name =
            sc_.model.joint(sc_.model.freeJoints()[static_cast<size_t>(worst % nf)]).name;
        c.where = (worst < nf ? "position of " : "velocity of ") + name;
    }
    return c;
}

} // namespace maxload
