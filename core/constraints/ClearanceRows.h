#pragma once
// The clearance d(q) >= d_min of every checked pair (geometry.clearance), at nodes 1..m and at
// S - 1 points inside each interval after the first (S = geometry.samples_per_interval),
// linearized, elastic: a violation costs kPenalty kg of load per metre instead of making the
// LP infeasible, and the ascent's merit charges the same.

#include "constraints/ConstraintFamily.h"
#include "transcription/Transcription.h"

namespace maxload {

class ClearanceRows final : public ConstraintFamily {
public:
    /// Elastic cost of a clearance violation, kg of load per m (1 mm costs 1 kg).
    static constexpr double kPenalty = 1e3;
    /// A pair gets rows where it is within d_min + this (m) at the linearization point.
    static constexpr double kActivation = 0.1;

    ClearanceRows(const Scenario& sc, const StateSpaceDynamics& dyn, const TranscribedDynamics& tr,
                  RobotGeometry& geometry)
        : ConstraintFamily("clearance (geometry.clearance)",
                           "geometry (links, obstacles, floor, load, clearance, "
                           "samples_per_interval)"),
          sc_(sc), dyn_(dyn), tr_(tr), geometry_(geometry) {}
    void addTo(const LinearizationPoint& at, LinearizedProblem& p) const override;
    double meritPenalty(const Iterate& z) const override;
    FamilyCheck check(const Trajectory& t, const FamilyCheckOptions& o) const override;

private:
    template <class Fn> void forEachPoint(const Iterate& z, double exactBelow, Fn&& fn) const;
    void addPairRows(const LinearizationPoint& at, int j, const IntervalWeights& w, int group,
                     LinearizedProblem& p) const;

    const Scenario& sc_;
    const StateSpaceDynamics& dyn_;
    const TranscribedDynamics& tr_;
    RobotGeometry& geometry_; ///< posed at each point (mutable state, one per run)
};

} // namespace maxload
