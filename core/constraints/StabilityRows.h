#pragma once
// Tip-over as a constraint family (docs/method.md, "Tip-over"): the zero-moment point p of the
// ground's reaction (dynamics/GroundReaction.h) stays inside the support polygon shrunk by the
// margin delta. For an edge from a to b of the polygon (counter-clockwise, world coordinates on
// the floor) with inward normal n, p is inside the shrunk edge where n . (p - a) >= delta; with
// F_z > 0 that is
//     g = n . (p F_z) - (n . a + delta) F_z >= 0,   p F_z = (z F_x - N_y, N_x + z F_y),
// the moment about the shrunk edge, N·m, linear in the reaction's wrench. At fixed (q, qd) the
// wrench is affine in qdd and in m_L, and qdd = Q(x) v_f' is linear in the velocity
// coordinates' rates, which the LP's rows on X, u and m_L give through the dynamics'
// linearization (df/dX, df/du, df/dm_L): one row per edge per control node, the dependence on
// (q, qd) taken at the iterate, like the clearance rows' geometry. With F_z >= 0 (the floor
// pushes) the rows are elastic: a violation costs kPenalty kg per N·m in the LP and the merit.

#include "constraints/ConstraintFamily.h"
#include "dynamics/GroundReaction.h"
#include "transcription/Transcription.h"

#include <vector>

namespace maxload {

/// The margin along a trajectory: at the nodes (q, qd, qdd as they are) and on a grid `refine`
/// times finer of the transcription's interpolant (sampleTrajectory, qdd interpolated as the
/// rates are integrated: linear for trapezoidal, held for euler).
struct StabilityReport {
    bool known = false; ///< a polygon is known
    double minMargin = kInf, time = 0.0;
    int edge = -1;
    double minMarginFine = kInf, fineTime = 0.0;
    int fineEdge = -1;
    std::vector<Eigen::Vector2d> zmp; ///< at each node (world, m; NaN where the floor would pull)
    std::vector<double> margin;       ///< at each node: the ZMP's distance inside, m
    /// inside the polygon at every node and on the fine grid (where it was run)
    bool stable() const { return minMargin >= 0 && !(minMarginFine < 0); }
};
StabilityReport stabilityAlong(const Scenario& sc, const Trajectory& t, int refine = 20,
                               bool fine = true);

class StabilityRows final : public ConstraintFamily {
public:
    static constexpr double kPenalty = 100.0; ///< kg of load per N·m of violated edge moment

    StabilityRows(const Scenario& sc, const StateSpaceDynamics& dyn, const TranscribedDynamics& tr);
    void addTo(const LinearizationPoint& at, LinearizedProblem& p) const override;
    double meritPenalty(const Iterate& z) const override;
    FamilyCheck check(const Trajectory& t, const FamilyCheckOptions& o) const override;

private:
    /// g_e, the edge moments of the wrench w about the polygon's shrunk edges, N·m.
    VecX edgeValues(const std::vector<Eigen::Vector2d>& poly, const GroundWrench& w) const;
    /// g_e and its gradients by qdd and m_L at node j of the iterate.
    struct EdgeMoments {
        VecX g;    ///< per edge, N·m
        MatX dqdd; ///< edges x n
        VecX dm;   ///< per edge
    };
    EdgeMoments edgeMoments(const VecX& q, const VecX& qd, const VecX& qdd, double loadMass) const;

    const Scenario& sc_;
    const StateSpaceDynamics& dyn_;
    const TranscribedDynamics& tr_;
};

} // namespace maxload
