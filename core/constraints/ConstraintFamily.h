#pragma once
// The constraint families of the ILP's LPs, one class each behind one small interface (in the
// spirit of TOPP-RA's constraint classes): what a family adds to the LP of one step, what it
// costs the ascent's merit, and how far a result violates it, at the nodes and between them.
// The ILP (ilp/IlpSolver.cpp) asks the families; it knows none of them. The forms of the LP
// (lp/LinearizedProblem.h) place what a family writes: node rows, state bounds, the end state.
//
// To add a family (tip-over stability, a nonholonomic base): a class here, its scene section
// read by a file of its own in scene/ (scene/SceneSections.h) into Scenario, one line in
// constraintFamilies(); its check then
// appears in the result's report and JSON ("constraints") with no other change.

#include "dynamics/Dynamics.h"
#include "lp/LinearizedProblem.h"
#include "model/Scenario.h"
#include "transcription/Trajectory.h"

#include <memory>
#include <string>
#include <vector>

namespace maxload {

class RobotGeometry;
struct StabilityReport;
class TranscribedDynamics;

/// A discrete trajectory in the LP's variables: X = (q_f, qd_f) at nodes, tau_f, m_L.
struct Iterate {
    MatX X; ///< nx x (m+1)
    MatX u; ///< nu x controls (m or m + 1, by the transcription)
    double m = 0.0;
};

/// What a family sees of one ILP step: the iterate the LP is linearized about and the dynamics'
/// linearization at each control node (StateSpaceDynamics::linearize).
struct LinearizationPoint {
    const Iterate& z;
    const std::vector<StateSpaceDynamics::Linearization>& dynamics;
    /// Every row the family can have, active or not (a clearance pair far from its bound, an
    /// overlap inside an interval): the rows are then the same at every iterate, as the
    /// refinement's NLP needs. false: only the rows an LP step needs.
    bool everyRow = false;
};

/// How far a result violates one family (0: not at all), in the family's own unit.
struct FamilyCheck {
    std::string family; ///< ConstraintFamily::name()
    std::string unit;   ///< of the violations: "N·m or N", "m", "rad or m", "rad, m, /s"
    double atNodes = 0.0;
    /// on the grid FamilyCheckOptions::refine times finer than the nodes (NaN: the family is
    /// checked at the nodes only, or the fine grid was not run)
    double betweenNodes = 0.0;
    std::string nodesLabel = "at the nodes"; ///< where atNodes is measured ("at T": the last)
    std::string where;      ///< the worst place: "theta1 at t = 0.23 s" (empty: no violation)
    double tolerance = 0.0; ///< the violation at the nodes that still passes (rounding)
    /// within the family's tolerance at the nodes, where the LP imposes it (between the nodes
    /// the figure is information: the LP sees the motion at its nodes and sample points only)
    bool passed = true;
};

struct FamilyCheckOptions {
    /// false: the nodes only (a cancelled solve skips the fine grid, so it ends within one LP)
    bool simulate = true;
    NodeRates rates = NodeRates::Exact; ///< how the nodes' qd and qdd relate to q
    int refine = 20;                    ///< the fine grid's points per interval
    /// The trajectory's stability report where the caller has it already, taken with these
    /// options (stabilityAlong(sc, t, refine, simulate)); null: the tip-over family makes it
    const StabilityReport* stability = nullptr;
};

class ConstraintFamily {
public:
    /// `name`: the family with its equations, as reports and the diagnosis show it;
    /// `sceneKeys`: the scene keys that set it (docs/scene-format.md).
    ConstraintFamily(std::string name, std::string sceneKeys)
        : name_(std::move(name)), sceneKeys_(std::move(sceneKeys)) {}
    virtual ~ConstraintFamily() = default;
    const std::string& name() const { return name_; }
    const std::string& sceneKeys() const { return sceneKeys_; }
    /// Its rows and bounds in the LP of one step about `at`; its groups (for the
    /// infeasibility diagnosis) are added to p.groups first.
    virtual void addTo(const LinearizationPoint& at, LinearizedProblem& p) const = 0;
    /// What the family's elastic slacks would cost at iterate z, kg (the ascent's merit is
    /// m_L less every family's penalty); 0 for a family with no slacks.
    virtual double meritPenalty(const Iterate&) const { return 0.0; }
    /// How far a result violates the family, at the nodes and on the fine grid.
    virtual FamilyCheck check(const Trajectory& t, const FamilyCheckOptions& o) const = 0;

private:
    std::string name_, sceneKeys_;
};

using ConstraintFamilies = std::vector<std::unique_ptr<ConstraintFamily>>;

/// The scene's families in the order their rows enter the LP: the torque windows (eqs. 34-37),
/// the clearance (with a "geometry" section that checks a pair), a differential drive's no slip
/// between the nodes (trapezoidal, constraints/NoSlipRows.h), the joint limits (eq. 29) and
/// the end state (eqs. 32-33). `geometry` may be null; `target` is X_f (the goal at rest).
/// The families keep references to their arguments, which must outlive them.
ConstraintFamilies constraintFamilies(const Scenario& sc, const StateSpaceDynamics& dyn,
                                      const TranscribedDynamics& tr, RobotGeometry* geometry,
                                      const VecX& target);

/// Each family's check of a result.
std::vector<FamilyCheck> checkFamilies(const ConstraintFamilies& families, const Trajectory& t,
                                       const FamilyCheckOptions& o);

} // namespace maxload
