#include "constraints/StabilityRows.h"

#include "kinematics/Kinematics.h"
#include "support/Format.h"

#include <cmath>

namespace maxload {

StabilityReport stabilityAlong(const Scenario& sc, const Trajectory& t, int refine, bool fine) {
    StabilityReport r;
    r.known = !basePolygon(sc).empty() && t.points > 0;
    if (!r.known) return r;
    for (int j = 0; j <= t.points; ++j) {
        const StabilityMargin s =
            stabilityMargin(sc, t.q.col(j), t.qd.col(j), t.qdd.col(j), t.loadMass);
        r.zmp.push_back(s.lifts ? Eigen::Vector2d::Constant(std::nan("")) : s.zmp);
        r.margin.push_back(s.margin);
        if (s.margin < r.minMargin) r.minMargin = s.margin, r.time = t.time(j), r.edge = s.edge;
    }
    if (!fine) return r;
    // the transcription's interpolant (the motion the plan stands for between its nodes, as the
    // no-slip check takes it): the wrench is affine in qdd, which it interpolates linearly
    for (int j = 0; j < t.points; ++j)
        for (int k = 0; k <= refine; ++k) {
            const double s = double(k) / refine;
            const TrajectorySample x = sampleTrajectory(t, j, s);
            const StabilityMargin m = stabilityMargin(sc, x.q, x.qd, x.qdd, t.loadMass);
            if (m.margin < r.minMarginFine)
                r.minMarginFine = m.margin, r.fineTime = t.time(j) + s * t.h(), r.fineEdge = m.edge;
        }
    return r;
}

StabilityRows::StabilityRows(const Scenario& sc, const StateSpaceDynamics& dyn,
                             const TranscribedDynamics& tr)
    : ConstraintFamily(
          formatted("tip-over: ZMP inside the support polygon less %g m", sc.stability.margin),
          "stability (enabled, margin, polygon, floor_height); base.casters"),
      sc_(sc), dyn_(dyn), tr_(tr) {}

// g_e = n . (z F_x - N_y, N_x + z F_y) - (n . a + delta) F_z for every edge of the polygon.
VecX StabilityRows::edgeValues(const std::vector<Eigen::Vector2d>& poly,
                               const GroundWrench& w) const {
    const double z = sc_.stability.floorHeight, delta = sc_.stability.margin;
    const int ne = static_cast<int>(poly.size());
    VecX g(ne);
    const Eigen::Vector2d pf(z * w.force.x() - w.moment.y(), w.moment.x() + z * w.force.y());
    for (int e = 0; e < ne; ++e) {
        const auto [nrm, a] = polygonEdge(poly, static_cast<size_t>(e));
        g(e) = nrm.dot(pf) - (nrm.dot(a) + delta) * w.force.z();
    }
    return g;
}

// g is affine in (qdd, m_L) at fixed (q, qd), so its gradients are differences of the
// recursion at unit steps.
StabilityRows::EdgeMoments StabilityRows::edgeMoments(const VecX& q, const VecX& qd,
                                                      const VecX& qdd, double loadMass) const {
    const auto poly = supportPolygonAt(sc_, q);
    const int ne = static_cast<int>(poly.size()), n = static_cast<int>(q.size());
    auto moments = [&](const GroundWrench& w) { return edgeValues(poly, w); };
    const GroundWrench w0 = groundReaction(sc_.model, q, qd, qdd, loadMass);
    EdgeMoments out{moments(w0), MatX(ne, n), VecX(ne)};
    for (int i = 0; i < n; ++i) {
        VecX a = qdd;
        a(i) += 1.0;
        out.dqdd.col(i) = moments(groundReaction(sc_.model, q, qd, a, loadMass)) - out.g;
    }
    out.dm = moments(groundReaction(sc_.model, q, qd, qdd, loadMass + 1.0)) - out.g;
    return out;
}

void StabilityRows::addTo(const LinearizationPoint& at, LinearizedProblem& p) const {
    const int group = static_cast<int>(p.groups.size());
    p.groups.push_back("tip-over stability (stability.margin)");
    const Iterate& z = at.z;
    const int nq = p.nx - p.nu;
    for (int j = 0; j < p.controlNodes; ++j) {
        const auto& L = at.dynamics[static_cast<size_t>(j)];
        const PrescribedSample ps = tr_.sample(j);
        const VecX x = z.X.col(j);
        const VecX q = dyn_.assemble(x.head(nq), ps.q), qd = dyn_.jointRates(x, ps);
        const EdgeMoments g = edgeMoments(q, qd, dyn_.jointAccelerations(x, L.f, ps), z.m);
        // qdd = Q v_f' with v_f' ~ f + df/dX dX + df/du du + df/dm dm
        const MatX GQ = g.dqdd * dyn_.accelerationMap(x, ps);
        const MatX ax = GQ * L.dfdx, au = GQ * L.dfdtau;
        const VecX am = GQ * L.dfdm + g.dm;
        for (int e = 0; e < g.g.size(); ++e) {
            LinearizedProblem::NodeRow row;
            row.node = j;
            row.ax = ax.row(e).transpose();
            row.au = au.row(e).transpose();
            row.am = am(e);
            row.lower = -g.g(e) + row.ax.dot(x) + row.au.dot(z.u.col(j)) + row.am * z.m;
            row.group = group;
            row.elastic = kPenalty;
            p.nodeRows.push_back(std::move(row));
        }
    }
}

double StabilityRows::meritPenalty(const Iterate& z) const {
    double violation = 0.0;
    const int nq = dyn_.freeCount();
    for (int j = 0; j < tr_.controls(); ++j) {
        const PrescribedSample ps = tr_.sample(j);
        const VecX x = z.X.col(j);
        const VecX f = dyn_.acceleration(x, z.u.col(j), z.m, ps);
        const VecX q = dyn_.assemble(x.head(nq), ps.q), qd = dyn_.jointRates(x, ps);
        // the edges' values alone: the merit needs no gradients
        const VecX g =
            edgeValues(supportPolygonAt(sc_, q),
                       groundReaction(sc_.model, q, qd, dyn_.jointAccelerations(x, f, ps), z.m));
        for (int e = 0; e < g.size(); ++e) violation += std::max(0.0, -g(e));
    }
    return kPenalty * violation;
}

FamilyCheck StabilityRows::check(const Trajectory& t, const FamilyCheckOptions& o) const {
    FamilyCheck c;
    c.family = name();
    c.unit = std::string("m"); // (a one-character literal trips GCC 12's -Wrestrict, bug 105651)
    const StabilityReport r =
        o.stability ? *o.stability : stabilityAlong(sc_, t, o.refine, o.simulate);
    const double delta = sc_.stability.margin;
    c.atNodes = std::max(0.0, delta - r.minMargin);
    constexpr double kTolerance = 1e-6; // m: the rows hold at the iterate's linearization
    c.tolerance = kTolerance;
    c.passed = c.atNodes <= kTolerance;
    c.betweenNodes = o.simulate ? std::max(0.0, delta - r.minMarginFine) : std::nan("");
    const bool fineWorse = o.simulate && c.betweenNodes > c.atNodes;
    if (c.atNodes > 0 || (o.simulate && c.betweenNodes > 0))
        c.where = fineWorse ? formatted("edge %d at t = %.4g s", r.fineEdge, r.fineTime)
                            : formatted("edge %d at t = %.4g s", r.edge, r.time);
    return c;
}

} // namespace maxload
