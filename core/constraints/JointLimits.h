#pragma once
// The joint limits (eq. 29) as bounds on the free joints' positions at nodes 1..m; the
// prescribed joints follow their law, which the scene loader checks against their limits.

#include "constraints/ConstraintFamily.h"

namespace maxload {

class JointLimits final : public ConstraintFamily {
public:
    explicit JointLimits(const Scenario& sc)
        : ConstraintFamily("joint limits (eq. 29)", "joints.*.limits"), sc_(sc) {}
    /// Sets p's state bounds (the ILP intersects them with its trust box) and leaves the
    /// torques unbounded (the windows bound them).
    void addTo(const LinearizationPoint& at, LinearizedProblem& p) const override;
    FamilyCheck check(const Trajectory& t, const FamilyCheckOptions& o) const override;

private:
    const Scenario& sc_;
};

} // namespace maxload
