#include "constraints/ConstraintFamily.h"

#include "constraints/ClearanceRows.h"
#include "constraints/EndState.h"
#include "constraints/JointLimits.h"
#include "constraints/NoSlipRows.h"
#include "constraints/StabilityRows.h"
#include "constraints/TorqueWindows.h"
#include "geometry/Clearance.h"

namespace maxload {

ConstraintFamilies constraintFamilies(const Scenario& sc, const StateSpaceDynamics& dyn,
                                      const TranscribedDynamics& tr, RobotGeometry* geometry,
                                      const VecX& target) {
    ConstraintFamilies f;
    f.push_back(std::make_unique<TorqueWindows>(sc, tr));
    if (geometry && !geometry->empty())
        f.push_back(std::make_unique<ClearanceRows>(sc, dyn, tr, *geometry));
    if (sc.stability.enabled) f.push_back(std::make_unique<StabilityRows>(sc, dyn, tr));
    if (NoSlipRows::appliesTo(sc)) f.push_back(std::make_unique<NoSlipRows>(sc, tr));
    f.push_back(std::make_unique<JointLimits>(sc));
    f.push_back(std::make_unique<EndState>(sc, dyn, target));
    return f;
}

std::vector<FamilyCheck> checkFamilies(const ConstraintFamilies& families, const Trajectory& t,
                                       const FamilyCheckOptions& o) {
    std::vector<FamilyCheck> out;
    for (const auto& f : families) out.push_back(f->check(t, o));
    return out;
}

} // namespace maxload
