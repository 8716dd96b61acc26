// The constraint families (constraints/ConstraintFamily.h): which a scene has, and each one's
// check measuring a violation planted in a trajectory against the figure computed here from
// the model's own data; the result's report and JSON carrying one entry per family.

#include "CoreTest.h"
#include "TestSupport.h"

#include "constraints/ConstraintFamily.h"
#include "geometry/Clearance.h"
#include "ilp/IlpSolver.h"
#include "report/ResultReport.h"
#include "transcription/Transcription.h"

using namespace maxload;
using namespace maxload::test;

namespace {
/// A scene's families over its own dynamics and transcription, as the ILP builds them.
struct Families {
    explicit Families(const Scenario& s)
        : sc(s), dyn(s.model), tr(s, dyn),
          geometry(s.geometry.empty() ? nullptr : std::make_unique<RobotGeometry>(s)),
          target(VecX::Zero(2 * dyn.freeCount())) {
        initial = initialTrajectory(sc, 0.0); // at its capacity, as the ILP starts
        const FixedPathCapacity cap = fixedPathCapacity(sc, initial);
        initial.loadMass = cap.feasible ? cap.capacity : 0.0;
        initial.tau = trajectoryTorques(sc, initial, initial.loadMass);
        target.head(dyn.freeCount()) = dyn.freePart(initial.q.col(initial.points));
        families = constraintFamilies(sc, dyn, tr, geometry.get(), target);
    }
    FamilyCheck check(const std::string& prefix, const Trajectory& t) const {
        for (const auto& f : families)
            if (f->name().rfind(prefix, 0) == 0) return f->check(t, {});
        throw std::runtime_error("no family " + prefix);
    }
    const Scenario& sc;
    StateSpaceDynamics dyn;
    TranscribedDynamics tr;
    std::unique_ptr<RobotGeometry> geometry;
    VecX target;
    Trajectory initial;
    ConstraintFamilies families;
};

std::vector<std::string> namesOf(const ConstraintFamilies& f) {
    std::vector<std::string> names;
    for (const auto& family : f) names.push_back(family->name());
    return names;
}

Scenario obstacleScenario() {
    return loadScenarioFile(scenePath("puma_tracked_obstacle.json")).scenario;
}
} // namespace

MAXLOAD_TEST(scenesHaveTheirFamilies) {
    const Scenario plain = defaultScenario();
    const auto a = namesOf(Families(plain).families);
    COMPARE(a.size(), size_t(3));
    COMPARE(a[0], std::string("torque windows (eqs. 34-37, less the 5 % reserve)"));
    COMPARE(a[1], std::string("joint limits (eq. 29)"));
    COMPARE(a[2], std::string("end state (eqs. 32-33)"));
    const Scenario crate = obstacleScenario();
    const auto b = namesOf(Families(crate).families);
    COMPARE(b.size(), size_t(4));
    COMPARE(b[1], std::string("clearance (geometry.clearance)"));
    for (const auto& f : Families(crate).families) VERIFY(!f->sceneKeys().empty());
}

MAXLOAD_TEST(jointLimitViolationMeasured) {
    const Scenario sc = defaultScenario();
    const Families f(sc);
    Trajectory t = f.initial;
    VERIFY2(f.check("joint limits", t).passed, f.check("joint limits", t).where);
    const int theta1 = sc.model.freeJoints()[1];
    t.q(theta1, 10) = sc.model.joint(theta1).upper + 0.05;
    const FamilyCheck c = f.check("joint limits", t);
    VERIFY(!c.passed);
    VERIFY2(std::fabs(c.atNodes - 0.05) < 1e-12, str(c.atNodes));
    VERIFY2(contains(c.where, sc.model.joint(theta1).name), c.where);
    // the interpolant through the planted node passes above the limit too
    VERIFY2(c.betweenNodes >= c.atNodes - 1e-12, str(c.betweenNodes));
}

MAXLOAD_TEST(torqueWindowViolationMeasured) {
    const Scenario sc = defaultScenario();
    const Families f(sc);
    Trajectory t = f.initial;
    const FamilyCheck before = f.check("torque windows", t);
    VERIFY2(before.atNodes <= 1e-9, str(before.atNodes)); // at capacity: on a window, not past
    const int i = sc.model.freeJoints()[0], j = 7;
    const TorqueSpeedLimits& mo = sc.model.joint(i).motor;
    const double r = sc.task.torqueReserve;
    t.tau(i, j) = (1 - r) * mo.K1 - mo.K2 * t.qd(i, j) + 12.5; // 12.5 past eq. (37)'s bound
    const FamilyCheck c = f.check("torque windows", t);
    VERIFY(!c.passed);
    VERIFY2(std::fabs(c.atNodes - 12.5) < 1e-9, str(c.atNodes));
    VERIFY2(std::isfinite(c.betweenNodes), str(c.betweenNodes));
}

MAXLOAD_TEST(endStateViolationMeasured) {
    const Scenario sc = defaultScenario();
    const Families f(sc);
    Trajectory t = f.initial;
    VERIFY(f.check("end state", t).passed);
    const int i = sc.model.freeJoints()[2];
    t.qd(i, t.points) = sc.task.endToleranceVelocity + 2e-3;
    const FamilyCheck c = f.check("end state", t);
    VERIFY(!c.passed);
    VERIFY2(std::fabs(c.atNodes - 2e-3) < 1e-12, str(c.atNodes));
    COMPARE(c.where, "velocity of " + sc.model.joint(i).name);
    VERIFY(std::isnan(c.betweenNodes)); // the last node only
}

MAXLOAD_TEST(clearanceViolationMeasured) {
    const Scenario sc = obstacleScenario();
    const Families f(sc);
    // the straight path runs through the crate: 0.1 m deep at the nodes (docs/benchmarks.md)
    const FamilyCheck c = f.check("clearance", f.initial);
    const ClearanceReport along = clearanceAlong(sc, f.initial);
    VERIFY(!c.passed);
    VERIFY2(std::fabs(c.atNodes - (sc.geometry.clearance - along.minimum)) < 1e-12, str(c.atNodes));
    VERIFY(c.atNodes > 0.1);
    VERIFY2(contains(c.where, "crate"), c.where);
}

MAXLOAD_TEST(resultReportsEveryFamily) {
    const Scenario sc = obstacleScenario();
    const IlpResult r = IlpSolver(sc).solve();
    COMPARE(r.status, IlpStatus::Converged);
    COMPARE(r.constraints.size(), size_t(4));
    for (const FamilyCheck& c : r.constraints) VERIFY2(c.passed, c.family + " " + c.where);
    // the windows' figures are the checks' own (one computation, two views)
    COMPARE(r.constraints[0].atNodes, r.checks.maxTorqueViolationNodes);
    COMPARE(r.constraints[0].betweenNodes, r.checks.maxTorqueViolationFine);
    const ResultReport report = makeResultReport(sc, r);
    COMPARE(report.json["constraints"].size(), size_t(4));
    COMPARE(report.json["constraints"][1]["family"].get<std::string>(),
            std::string("clearance (geometry.clearance)"));
    const std::string text = reportText(report);
    VERIFY2(contains(text, "  verdict: converged; executable; constraints met; "), text);
    // clear at the nodes (the rows' points); between them, on the 20x grid, at most 20 um inside
    // d_min (the chord of the path near the crate), and the verdict says which
    const ClearanceReport& along = r.clearance;
    COMPARE(along.collidingNodes, 0);
    COMPARE(along.closeNodes, 0);
    VERIFY2(along.fineMinimum >= sc.geometry.clearance - 2e-5, str(along.fineMinimum));
    const bool clear = along.fineMinimum >= sc.geometry.clearance - 1e-6;
    VERIFY2(contains(text, clear ? "; clear of obstacles;" : "; closer than d_min;"), text);
    VERIFY2(contains(text, "  constraints (largest violation): torque windows"), text);
    VERIFY2(contains(text, "          clearance (geometry.clearance): 0 at the nodes"), text);
}

MAXLOAD_TEST(verdictsNameWhatFails) {
    // the paper's method: converged, every family met at the nodes, but no controller follows
    // it within 5 mm (docs/paper-comparison.md); a red badge, the others green
    const Scenario sc = paperScenario();
    const IlpResult r = IlpSolver(sc).solve();
    const ResultReport report = makeResultReport(sc, r);
    const std::string text = reportText(report);
    // (the ILP alone: its last LP still wanted to move, the KKT residual says so)
    VERIFY2(contains(text, "  verdict: converged; NOT executable; constraints met; optimum not "
                           "certified; away from singularities\n"),
            text);
    const ReportSection* verdict = nullptr;
    for (const ReportSection& s : report.sections)
        if (s.badges) verdict = &s;
    VERIFY(verdict);
    COMPARE(verdict->lines[1].tone, ReportTone::Bad);
    COMPARE(verdict->lines[0].tone, ReportTone::Good);
}

MAXLOAD_TEST_MAIN("TstConstraints")
