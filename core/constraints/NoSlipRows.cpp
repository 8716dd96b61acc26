#include "constraints/NoSlipRows.h"

#include "support/Format.h"

#include <algorithm>
#include <cmath>

namespace maxload {

namespace {
int freeIndex(const RobotModel& model, int joint) {
    const auto& f = model.freeJoints();
    return static_cast<int>(std::find(f.begin(), f.end(), joint) - f.begin());
}
} // namespace

NoSlipRows::NoSlipRows(const Scenario& sc, const TranscribedDynamics& tr)
    : ConstraintFamily(formatted("no slip between the nodes (|J_c q'| <= %g m/s, eq. 3)",
                                 sc.model.base().drive.slipTolerance),
                       "base.slip_tolerance"),
      sc_(sc), tr_(tr) {
    const DifferentialDrive& w = sc.model.base().drive;
    fx_ = freeIndex(sc.model, w.x), fy_ = freeIndex(sc.model, w.y);
    fphi_ = freeIndex(sc.model, w.phi);
}

bool NoSlipRows::appliesTo(const Scenario& sc) {
    return sc.model.base().kind == BaseKind::DifferentialDrive &&
           sc.solver.transcription == Transcription::Trapezoidal &&
           sc.model.base().drive.slipTolerance > 0;
}

// r(s) = -sin(phi(s)) v_x + cos(phi(s)) v_y - d v_phi with phi(s) = phi_j + a0 phi'_j +
// a1 phi'_j+1 and v(s) = (1 - s) qd_j + s qd_j+1 (the base's rows of q_f' = (S nu)_f).
NoSlipRows::Sample NoSlipRows::lateralSpeed(const LinearizationPoint& at, int j, double s) const {
    const auto& L0 = at.dynamics[static_cast<size_t>(j)];
    const auto& L1 = at.dynamics[static_cast<size_t>(j + 1)];
    const IntervalWeights w = intervalWeights(tr_.kind(), s, tr_.h());
    const double d = sc_.model.base().drive.axleOffset;
    const double phi = at.z.X(fphi_, j) + w.a0 * L0.qdot(fphi_) + w.a1 * L1.qdot(fphi_);
    const double vx = (1 - s) * L0.qdot(fx_) + s * L1.qdot(fx_);
    const double vy = (1 - s) * L0.qdot(fy_) + s * L1.qdot(fy_);
    const double vphi = (1 - s) * L0.qdot(fphi_) + s * L1.qdot(fphi_);
    const double c = std::cos(phi), sn = std::sin(phi);
    Sample out;
    out.value = -sn * vx + c * vy - d * vphi;
    const double drdphi = -c * vx - sn * vy;
    auto gradient = [&](const MatX& dq, double phiWeight, double vWeight) {
        VecX g = drdphi * phiWeight * dq.row(fphi_).transpose();
        g += vWeight * (-sn * dq.row(fx_) + c * dq.row(fy_) - d * dq.row(fphi_)).transpose();
        return g;
    };
    out.dX = gradient(L0.dqdotdx, w.a0, 1 - s);
    out.dX(fphi_) += drdphi; // phi(s) moves with phi_j itself
    out.dXnext = gradient(L1.dqdotdx, w.a1, s);
    return out;
}

void NoSlipRows::addTo(const LinearizationPoint& at, LinearizedProblem& p) const {
    const int group = static_cast<int>(p.groups.size());
    p.groups.push_back("no slip between the nodes (base.slip_tolerance)");
    const double tol = sc_.model.base().drive.slipTolerance;
    for (int j = 0; j < tr_.intervals(); ++j)
        for (int k = 1; k < kSamples; ++k) {
            const Sample r = lateralSpeed(at, j, double(k) / kSamples);
            LinearizedProblem::NodeRow row;
            row.node = j;
            row.ax = r.dX;
            row.axNext = r.dXnext;
            // r + dX . (X_j - X_j^k) + dXnext . (X_j+1 - X_j+1^k) within +-tol
            const double constant =
                r.value - r.dX.dot(at.z.X.col(j)) - r.dXnext.dot(at.z.X.col(j + 1));
            row.lower = -tol - constant, row.upper = tol - constant;
            row.group = group;
            p.nodeRows.push_back(std::move(row));
        }
}

FamilyCheck NoSlipRows::check(const Trajectory& t, const FamilyCheckOptions& o) const {
    FamilyCheck c;
    c.family = name();
    c.unit = "m/s";
    const double tol = sc_.model.base().drive.slipTolerance;
    const NonholonomicResidual rows = nonholonomicResidual(sc_.model, t, kSamples);
    c.nodesLabel = "at the rows' points";
    c.atNodes = std::max(0.0, rows.fine - tol);
    // the rows are linear in the step: what the polish's last Newton step leaves
    constexpr double kTolerance = 1e-8; // m/s
    c.tolerance = kTolerance;
    c.passed = c.atNodes <= kTolerance;
    c.betweenNodes = std::nan("");
    if (o.simulate) {
        const NonholonomicResidual fine = nonholonomicResidual(sc_.model, t, o.refine);
        c.betweenNodes = std::max(0.0, fine.fine - tol);
        if (c.betweenNodes > 0) c.where = formatted("at t = %.4g s", fine.fineTime);
    }
    return c;
}

} // namespace maxload
