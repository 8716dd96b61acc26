#pragma once
// The end state (eqs. 32-33): |X(m) - X_f| <= e with e within task.end_tolerance, and the end
// errors e in the objective at task.end_error_weight (eq. 46). X_f is the goal at rest.

#include "constraints/ConstraintFamily.h"

namespace maxload {

class EndState final : public ConstraintFamily {
public:
    EndState(const Scenario& sc, const StateSpaceDynamics& dyn, const VecX& target)
        : ConstraintFamily("end state (eqs. 32-33)",
                           "task.goal, task.end_tolerance, task.end_error_weight"),
          sc_(sc), dyn_(dyn), target_(target) {}
    void addTo(const LinearizationPoint& at, LinearizedProblem& p) const override;
    /// At the last node only (there is nothing between the nodes to check).
    FamilyCheck check(const Trajectory& t, const FamilyCheckOptions& o) const override;

private:
    const Scenario& sc_;
    const StateSpaceDynamics& dyn_;
    const VecX& target_; ///< X_f
};

} // namespace maxload
