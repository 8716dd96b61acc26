#include "constraints/TorqueWindows.h"

#include "dynamics/ConstrainedDynamics.h"
#include "support/Format.h"
#include "transcription/Transcription.h"

#include <cmath>

namespace maxload {

WindowViolation windowViolationAtNodes(const Scenario& sc, const Trajectory& t) {
    WindowViolation w;
    const auto limited = limitedActuators(sc);
    for (int j = 0; j < t.tau.cols(); ++j) {
        const VecX speed = actuatorSpeeds(sc.model, t.q.col(j), t.qd.col(j));
        for (int k : limited) {
            const double v = planWindow(sc, k, speed(k)).excess(t.tau(k, j));
            if (v > w.amount) w = {v, k, t.time(j)};
        }
    }
    return w;
}

WindowViolation windowViolationOnGrid(const Scenario& sc, const Trajectory& smooth, int refine) {
    WindowViolation w;
    const RobotModel& model = sc.model;
    const auto limited = limitedActuators(sc);
    VecX q, qd, qdd;
    const int N = smooth.points * refine;
    for (int k = 0; k <= N; ++k) {
        const double time = smooth.duration * k / N;
        interpolateTrajectory(smooth, time, q, qd, qdd);
        const VecX tau = actuatorTorques(model, q, qd, qdd, smooth.loadMass);
        const VecX speed = actuatorSpeeds(model, q, qd);
        for (int k : limited) {
            const double v = planWindow(sc, k, speed(k)).excess(tau(k));
            if (v > w.amount) w = {v, k, time};
        }
    }
    return w;
}

TorqueWindows::TorqueWindows(const Scenario& sc, const TranscribedDynamics& tr)
    : ConstraintFamily(formatted("torque windows (eqs. 34-37, less the %g %% reserve)",
                                 100 * sc.task.torqueReserve),
                       "joints.*.motor (K1, K2), task.torque_reserve, "
                       "task.limit_prescribed_torque"),
      sc_(sc), tr_(tr) {}

/// One group per control, then with task.limit_prescribed_torque one per prescribed joint.
TorqueWindows::Groups TorqueWindows::addGroups(LinearizedProblem& p) const {
    Groups g;
    const auto& model = sc_.model;
    for (int k : tr_.dynamics().controlActuators())
        g.free.push_back(static_cast<int>(p.groups.size())),
            p.groups.push_back("torque window of " + model.actuatorName(k) + " (eqs. 34-37)");
    if (sc_.task.limitPrescribedTorque)
        for (int pj : model.prescribedJoints())
            g.prescribed.push_back(static_cast<int>(p.groups.size())),
                p.groups.push_back("torque window of the prescribed joint " + model.joint(pj).name);
    return g;
}

/// -(1 - r) K1 <= u_k + K2 v_k <= (1 - r) K1 (eqs. 36-37), exact in the LP's variables: control
/// k's speed is the state's velocity coordinate v_k.
void TorqueWindows::addFreeRows(int j, const Groups& g, LinearizedProblem& p) const {
    const auto& actuator = tr_.dynamics().controlActuators();
    const int nv = p.nu, nq = p.nx - p.nu;
    for (int k = 0; k < nv; ++k) {
        const int a = actuator[static_cast<size_t>(k)];
        // the window at zero speed; its slope -K2 v goes to the row's left side
        const TorqueWindow w = planWindow(sc_, a, 0.0);
        LinearizedProblem::NodeRow row;
        row.node = j;
        row.ax = VecX::Zero(p.nx);
        row.ax(nq + k) = sc_.model.actuatorMotor(a).K2;
        row.au = VecX::Unit(nv, k);
        row.lower = w.lower, row.upper = w.upper;
        row.group = g.free[static_cast<size_t>(k)];
        p.nodeRows.push_back(std::move(row));
    }
}

/// The prescribed joints' needed torque, linearized about the iterate, within their window.
void TorqueWindows::addPrescribedRows(int j, const LinearizationPoint& at, const Groups& g,
                                      LinearizedProblem& p) const {
    const auto& prescJ = sc_.model.prescribedJoints();
    const PrescribedSample ps = tr_.sample(j);
    const auto& L = at.dynamics[static_cast<size_t>(j)];
    for (size_t k = 0; k < prescJ.size(); ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        LinearizedProblem::NodeRow row;
        row.node = j;
        row.ax = L.dtauPdx.row(kk).transpose();
        row.au = L.dtauPdtau.row(kk).transpose();
        row.am = L.dtauPdm(kk);
        const double constant =
            L.tauP(kk) - row.ax.dot(at.z.X.col(j)) - row.au.dot(at.z.u.col(j)) - row.am * at.z.m;
        const TorqueWindow w = planWindow(sc_, sc_.model.actuatorOfJoint(prescJ[k]), ps.qd(kk));
        row.lower = w.lower - constant;
        row.upper = w.upper - constant;
        row.group = g.prescribed[k];
        p.nodeRows.push_back(std::move(row));
    }
}

void TorqueWindows::addTo(const LinearizationPoint& at, LinearizedProblem& p) const {
    const Groups g = addGroups(p);
    for (int j = 0; j < p.controlNodes; ++j) {
        addFreeRows(j, g, p);
        if (sc_.task.limitPrescribedTorque) addPrescribedRows(j, at, g, p);
    }
}

namespace {
/// N·m or N: the rows hold exactly in the LP, so a result at the nodes is within rounding
constexpr double kTolerance = 1e-6;

std::string placeOf(const Scenario& sc, const WindowViolation& w) {
    return w.actuator < 0
               ? std::string()
               : formatted("%s at t = %.4g s", sc.model.actuatorName(w.actuator).c_str(), w.time);
}
} // namespace

FamilyCheck TorqueWindows::check(const Trajectory& t, const FamilyCheckOptions& o) const {
    FamilyCheck c;
    c.family = name();
    c.unit = "N·m or N";
    const WindowViolation nodes = windowViolationAtNodes(sc_, t);
    c.atNodes = nodes.amount;
    c.where = placeOf(sc_, nodes);
    c.tolerance = kTolerance;
    c.passed = nodes.amount <= kTolerance;
    c.betweenNodes = std::nan("");
    if (o.simulate) {
        const Trajectory smooth = o.rates == NodeRates::EulerForward ? smoothedNodes(t) : t;
        const WindowViolation fine = windowViolationOnGrid(sc_, smooth, o.refine);
        c.betweenNodes = fine.amount;
        if (fine.amount > nodes.amount) c.where = placeOf(sc_, fine);
    }
    return c;
}

} // namespace maxload
