#include "checks/SolutionChecks.h"

#include "constraints/TorqueWindows.h"
#include "dynamics/Dynamics.h"
#include "kinematics/Kinematics.h"
#include "transcription/Transcription.h"

#include <cmath>

namespace maxload {

int torqueReversals(const Eigen::Ref<const VecX>& series, double threshold) {
    int count = 0;
    for (Eigen::Index k = 1; k + 1 < series.size(); ++k) {
        const double before = series(k) - series(k - 1), after = series(k + 1) - series(k);
        if (before * after < 0 && std::fabs(before) > threshold && std::fabs(after) > threshold)
            ++count;
    }
    return count;
}

namespace {
/// The open-loop RK4 of the torques as the transcription interpolates them (held, or linear),
/// the prescribed joints on their interpolant: where the tool ends.
void simulateOpenLoop(const Scenario& sc, const Trajectory& t, const Trajectory& smooth,
                      int rk4Substeps, SolutionChecks& c) {
    const RobotModel& model = sc.model;
    const StateSpaceDynamics dyn(model);
    const int nq = dyn.freeCount();
    const VecX qGoal = t.q.col(t.points);
    VecX q, qd, qdd;
    VecX x = dyn.stateOf(t.q.col(0), t.qd.col(0));
    // (stages name their interval, as in checks/Tracking.cpp: a held torque is tau(j) at the
    // interval's own end too)
    auto rhs = [&](int j, double s, const VecX& xs) {
        interpolateTrajectory(smooth, (j + s) * t.h(), q, qd, qdd);
        PrescribedSample p{dyn.prescribedPart(q), dyn.prescribedPart(qd), dyn.prescribedPart(qdd)};
        const VecX u = dyn.controlPart(sampleTrajectory(t, j, s).tau);
        VecX dx(xs.size());
        dx << dyn.positionRate(xs, p), dyn.acceleration(xs, u, t.loadMass, p);
        return dx;
    };
    const double H = t.h() / rk4Substeps, ds = 1.0 / rk4Substeps;
    for (int j = 0; j < t.points && x.allFinite(); ++j)
        for (int k = 0; k < rk4Substeps && x.allFinite(); ++k) {
            const double s0 = k * ds;
            const VecX k1 = rhs(j, s0, x);
            const VecX k2 = rhs(j, s0 + ds / 2, x + H / 2 * k1);
            const VecX k3 = rhs(j, s0 + ds / 2, x + H / 2 * k2);
            const VecX k4 = rhs(j, s0 + ds, x + H * k3);
            x += H / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
    const VecX qEnd = dyn.assemble(x.head(nq), dyn.prescribedPart(qGoal));
    c.rk4Tip = x.allFinite() ? toolPosition(model, qEnd) : Vec3::Constant(std::nan(""));
    c.rk4TipError =
        x.allFinite() ? (c.rk4Tip - sc.task.goal).norm() : std::numeric_limits<double>::infinity();
}
} // namespace

SolutionChecks checkSolution(const Scenario& sc, const Trajectory& t, NodeRates rates, int refine,
                             int rk4Substeps, bool simulate) {
    SolutionChecks c;
    c.refine = refine;
    c.rk4Substeps = rk4Substeps;
    c.transcription = t.transcription;
    const RobotModel& model = sc.model;
    const auto limited = limitedActuators(sc);
    c.torqueReserve = sc.task.torqueReserve;
    c.defect = trajectoryDefect(model, t);

    c.maxTorqueViolationNodes = windowViolationAtNodes(sc, t).amount;
    c.torqueReversalsPerActuator.assign(static_cast<size_t>(model.actuators().count()), 0);
    for (int k : limited) {
        const int n = torqueReversals(t.tau.row(k).transpose(), 0.05 * model.actuatorMotor(k).K1);
        c.torqueReversalsPerActuator[static_cast<size_t>(k)] = n;
        if (n > c.torqueReversals || c.torqueReversalsActuator < 0)
            c.torqueReversals = n, c.torqueReversalsActuator = k;
    }

    c.noSlip = nonholonomicResidual(model, t, refine);
    c.endToolError = (toolPosition(model, t.q.col(t.points)) - sc.task.goal).norm();
    c.endRate = t.qd.col(t.points).cwiseAbs().maxCoeff();
    if (!simulate) {
        c.simulated = false;
        c.maxTorqueViolationFine = c.rk4TipError = std::nan("");
        c.rk4Tip = Vec3::Constant(std::nan(""));
        return c;
    }
    const Trajectory smooth = rates == NodeRates::EulerForward ? smoothedNodes(t) : t;
    const WindowViolation fine = windowViolationOnGrid(sc, smooth, refine);
    c.maxTorqueViolationFine = fine.amount, c.fineActuator = fine.actuator, c.fineTime = fine.time;
    simulateOpenLoop(sc, t, smooth, rk4Substeps, c);
    return c;
}

} // namespace maxload
