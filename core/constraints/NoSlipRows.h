#pragma once
// A differential drive's no-slip constraint between the nodes (docs/method.md, "A wheeled
// base"). At the nodes it holds exactly: the state carries the wheels' speeds, qd = S(q) nu.
// Between them the trapezoidal transcription's interpolant of the positions, q(s) = q_j +
// a0 qd_j + a1 qd_j+1 with its own rates q'(s) = (1 - s) qd_j + s qd_j+1, slips by O(h^2) where
// the base turns and accelerates at once (3e-3 m/s at m = 60 on scenes/puma_diffdrive.json
// without these rows). So at kSamples - 1 points inside each interval the lateral speed
// J_c(q(s)) q'(s) is held within +-base.slip_tolerance, linearized on X(j) and X(j+1) through
// q_f' = (S nu)_f (StateSpaceDynamics::Linearization::dqdotdx), like the clearance rows. Euler's
// interpolant holds the rates over an interval and slips by h v phi', first order: no rows.

#include "constraints/ConstraintFamily.h"
#include "transcription/Transcription.h"

namespace maxload {

class NoSlipRows final : public ConstraintFamily {
public:
    static constexpr int kSamples = 4; ///< s = 1/4, 1/2, 3/4 in each interval

    NoSlipRows(const Scenario& sc, const TranscribedDynamics& tr);
    /// Whether the scene gets these rows: a differential drive, trapezoidal, a tolerance set.
    static bool appliesTo(const Scenario& sc);
    void addTo(const LinearizationPoint& at, LinearizedProblem& p) const override;
    FamilyCheck check(const Trajectory& t, const FamilyCheckOptions& o) const override;

private:
    /// The lateral speed at fraction s of interval j and its gradients by X(j) and X(j+1).
    struct Sample {
        double value = 0.0;
        VecX dX, dXnext;
    };
    Sample lateralSpeed(const LinearizationPoint& at, int j, double s) const;

    const Scenario& sc_;
    const TranscribedDynamics& tr_;
    int fx_ = -1, fy_ = -1, fphi_ = -1; ///< the pose joints' places among the free joints
};

} // namespace maxload
