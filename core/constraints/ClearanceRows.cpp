#include "constraints/ClearanceRows.h"

#include "geometry/Clearance.h"
#include "support/Format.h"

#include <cmath>

namespace maxload {

/// The clearance points: nodes 1..m and S - 1 points inside intervals 1..m-1; fn(node j,
/// interpolation weights w) with the geometry posed at the transcription's interpolant
/// q_j + w.a0 qd_j + w.a1 qd_j+1. Interval 0 is left out: with euler its points depend on X(0)
/// alone, which is fixed (and at rest, so they are the start pose, which the ILP checks before
/// any LP); with trapezoidal they move with qd(1) by at most h/2 |qd(1)|, and interval 1's
/// rows hold. Pairs whose bounding spheres are exactBelow or more apart are not measured
/// (RobotGeometry::closestAt): fn sees a lower bound for them.
template <class Fn>
void ClearanceRows::forEachPoint(const Iterate& z, double exactBelow, Fn&& fn) const {
    const int S = std::max(1, sc_.geometry.samplesPerInterval);
    const int m = tr_.intervals(), nf = dyn_.freeCount();
    geometry_.setLoadMass(z.m); // a load given by its density grows with m_L
    const PrescribedMotion& pm = tr_.prescribed();
    // q_f' at node j: v_f, or a differential drive's (S nu)_f
    auto rate = [&](int j) {
        return dyn_.wheeled() ? dyn_.positionRate(z.X.col(j), tr_.sample(j))
                              : VecX(z.X.col(j).tail(nf));
    };
    for (int j = 1; j <= m; ++j)
        for (int k = 0; k < S && (j < m || k == 0); ++k) {
            const IntervalWeights w = intervalWeights(tr_.kind(), double(k) / S, tr_.h());
            VecX qf = z.X.col(j).head(nf);
            if (w.a0 != 0.0) qf += w.a0 * rate(j);
            VecX qp = pm.q.col(j) + w.a0 * pm.qd.col(j);
            if (w.a1 != 0.0) {
                qf += w.a1 * rate(j + 1);
                qp += w.a1 * pm.qd.col(j + 1);
            }
            geometry_.closestAt(dyn_.assemble(qf, qp), exactBelow);
            fn(j, w);
        }
}

/// The merit's charge: the clearance violation at the rows' elastic cost, the same trade the
/// LP's objective makes.
double ClearanceRows::meritPenalty(const Iterate& z) const {
    const double dMin = sc_.geometry.clearance;
    double violation = 0.0;
    forEachPoint(z, dMin, [&](int, const IntervalWeights&) { // (only pairs closer than d_min)
        for (double d : geometry_.pairDistances())
            if (d < dMin) violation += dMin - d;
    });
    return kPenalty * violation;
}

/// d + g . dq >= d_min for each pair within d_min + 0.1 m at the posed point, g the distance
/// gradient through the witness points (free joints only: the prescribed ones follow their
/// law). Inside interval j the interpolant is linear in the node states, so a point inside is
/// a row on X(j) and X(j+1): ax = [g_f, a0 g_f], axNext = [0, a1 g_f]. A load sphere sized by
/// its density adds the m_L term (dd/dm_L) (m_L - m_L^k). A differential drive's q_f' =
/// (S nu)_f is not linear in X: inside an interval its linearization at the nodes
/// (StateSpaceDynamics::Linearization::dqdotdx) takes the place of the identity.
void ClearanceRows::addPairRows(const LinearizationPoint& at, int j, const IntervalWeights& w,
                                int group, LinearizedProblem& p) const {
    const Iterate& z = at.z;
    const double dMin = sc_.geometry.clearance;
    const double activation = at.everyRow ? kInf : dMin + kActivation;
    const auto& freeJ = sc_.model.freeJoints();
    const int nf = p.nx - p.nu;
    const bool inside = w.a0 != 0.0;
    const auto& d = geometry_.pairDistances();
    for (int pair = 0; pair < geometry_.pairCount(); ++pair) {
        if (!(d[static_cast<size_t>(pair)] < activation)) continue;
        // Inside an interval only pairs that do not overlap: the gradient of a penetration
        // (EPA's nearest face) jumps from point to point, and rows from neighbouring points
        // then pull the path different ways. The node rows push the trajectory out first; once
        // out, these rows keep it out.
        if (inside && d[static_cast<size_t>(pair)] < 0 && !at.everyRow) continue;
        const VecX g = geometry_.distanceGradient(pair);
        LinearizedProblem::NodeRow row;
        row.node = j;
        row.ax = VecX::Zero(p.nx);
        if (dyn_.wheeled()) {
            VecX gf(nf);
            for (int f = 0; f < nf; ++f) gf(f) = g(freeJ[static_cast<size_t>(f)]);
            row.ax.head(nf) = gf;
            if (w.a0 != 0.0) row.ax += w.a0 * at.dynamics[size_t(j)].dqdotdx.transpose() * gf;
            if (w.a1 != 0.0)
                row.axNext = w.a1 * at.dynamics[size_t(j + 1)].dqdotdx.transpose() * gf;
        } else {
            for (int f = 0; f < nf; ++f) {
                row.ax(f) = g(freeJ[static_cast<size_t>(f)]);
                row.ax(nf + f) = w.a0 * row.ax(f);
            }
            if (w.a1 != 0.0) {
                row.axNext = VecX::Zero(p.nx);
                row.axNext.tail(nf) = w.a1 * row.ax.head(nf);
            }
        }
        row.am = geometry_.distanceLoadDerivative(pair);
        if (row.ax.norm() < 1e-12 && row.am == 0 && !at.everyRow) continue; // nothing changes it
        row.lower = dMin - d[static_cast<size_t>(pair)] + row.ax.dot(z.X.col(j)) + row.am * z.m;
        if (row.axNext.size() > 0) row.lower += row.axNext.dot(z.X.col(j + 1));
        row.group = group;
        row.elastic = kPenalty;
        p.nodeRows.push_back(std::move(row));
    }
}

void ClearanceRows::addTo(const LinearizationPoint& at, LinearizedProblem& p) const {
    const int group = static_cast<int>(p.groups.size());
    p.groups.push_back("clearance to obstacles, floor and links (geometry.clearance)");
    // (rows only for the pairs within their activation distance)
    forEachPoint(at.z, at.everyRow ? kInf : sc_.geometry.clearance + kActivation,
                 [&](int j, const IntervalWeights& w) { addPairRows(at, j, w, group, p); });
}

FamilyCheck ClearanceRows::check(const Trajectory& t, const FamilyCheckOptions& o) const {
    FamilyCheck c;
    c.family = name();
    c.unit = std::string("m"); // (a one-character literal trips GCC 12's -Wrestrict, bug 105651)
    const ClearanceReport r = clearanceAlong(sc_, t);
    const double dMin = sc_.geometry.clearance;
    c.atNodes = std::max(0.0, dMin - r.minimum);
    // the rows hold d_min at their linearization; what the polish's last Newton step moves
    constexpr double kTolerance = 1e-6; // m
    c.tolerance = kTolerance;
    c.passed = c.atNodes <= kTolerance;
    c.betweenNodes = o.simulate ? std::max(0.0, dMin - r.fineMinimum) : std::nan("");
    const bool fineWorse = o.simulate && c.betweenNodes > c.atNodes;
    if (c.atNodes > 0 || (o.simulate && c.betweenNodes > 0))
        c.where = fineWorse ? formatted("%s at t = %.4g s", r.finePair.c_str(), r.fineTime)
                            : formatted("%s at t = %.4g s", r.minPair.c_str(), t.time(r.minNode));
    return c;
}

} // namespace maxload
