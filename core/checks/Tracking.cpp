#include "checks/Tracking.h"

#include "dynamics/Dynamics.h"
#include "kinematics/Kinematics.h"
#include "transcription/Transcription.h"

#include <cmath>

namespace maxload {

namespace {

/// The computed-torque PD controller on the free joints, clipped to the motors' full windows.
class Controller {
public:
    Controller(const Scenario& sc, const Trajectory& plan, const StateSpaceDynamics& dyn,
               const TrackingSettings& s)
        : sc_(sc), plan_(plan), dyn_(dyn), kp_(s.naturalFrequency * s.naturalFrequency),
          kd_(2 * s.damping * s.naturalFrequency) {}

    /// The controls' torques at fraction s of interval j in state x = (q_f, v_f); `clipped`
    /// (per control) says which hit their window. Mc: the velocity coordinates' mass matrix
    /// at the current q (M_ff; a differential drive's M_r,ff).
    VecX torque(int j, double s, const VecX& x, const MatX& Mc, std::vector<bool>& clipped) const {
        const int nq = dyn_.freeCount(), nv = dyn_.velocityCount();
        const TrajectorySample ref = sampleTrajectory(plan_, j, s);
        const VecX xRef = dyn_.stateOf(ref.q, ref.qd);
        const VecX ed = xRef.tail(nv) - x.tail(nv);
        const VecX eq = xRef.head(nq) - x.head(nq);
        // a differential drive: the pose error as the velocity coordinates that best make it
        // up (least squares on q_f' = S_f v_f; the lateral error, which no admissible velocity
        // corrects at once, is left to the heading's and the arm's feedback)
        const VecX e = dyn_.wheeled()
                           ? VecX(dyn_.positionRateMap(x, prescribedLaw(sc_, (j + s) * plan_.h()))
                                      .completeOrthogonalDecomposition()
                                      .solve(eq))
                           : eq;
        VecX tau = dyn_.controlPart(ref.tau) + Mc * (kp_ * e + kd_ * ed);
        clipped.assign(static_cast<size_t>(nv), false);
        const auto& actuator = dyn_.controlActuators();
        for (int k = 0; k < nv; ++k) {
            const TorqueWindow w = motorWindow(sc_, actuator[static_cast<size_t>(k)], x(nq + k));
            const double lo = w.lower, hi = w.upper;
            if (tau(k) > hi || tau(k) < lo) {
                tau(k) = std::clamp(tau(k), lo, hi);
                clipped[static_cast<size_t>(k)] = true;
            }
        }
        return tau;
    }

    /// dx/dt of the closed loop at fraction s of interval j.
    VecX rate(int j, double s, const VecX& x, std::vector<bool>& clipped) const {
        const int nq = dyn_.freeCount();
        const PrescribedSample p = prescribedLaw(sc_, (j + s) * plan_.h());
        MatX M, Mc;
        if (dyn_.wheeled()) {
            Mc = dyn_.controlMassMatrix(x, plan_.loadMass, p);
        } else {
            M = massMatrix(sc_.model, dyn_.assemble(x.head(nq), p.q), plan_.loadMass);
            Mc = dyn_.freeBlock(M);
        }
        VecX dx(x.size());
        dx << dyn_.positionRate(x, p),
            dyn_.acceleration(x, torque(j, s, x, Mc, clipped), plan_.loadMass, p, M);
        return dx;
    }

private:
    const Scenario& sc_;
    const Trajectory& plan_;
    const StateSpaceDynamics& dyn_;
    double kp_, kd_;
};

/// One classical RK4 step inside interval j, from fraction s0 to s0 + ds (H = ds h seconds);
/// `clipped` from its first stage. The stages name their interval, so a held euler torque is
/// the interval's own at its end too.
VecX rk4Step(const Controller& c, int j, double s0, double ds, double H, const VecX& x,
             std::vector<bool>& clipped) {
    std::vector<bool> ignored;
    const VecX k1 = c.rate(j, s0, x, clipped);
    const VecX k2 = c.rate(j, s0 + ds / 2, x + H / 2 * k1, ignored);
    const VecX k3 = c.rate(j, s0 + ds / 2, x + H / 2 * k2, ignored);
    const VecX k4 = c.rate(j, s0 + ds, x + H * k3, ignored);
    return x + H / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

/// Records one sample of the executed and planned motion; returns the deviation, m.
double record(const Scenario& sc, const Trajectory& plan, const StateSpaceDynamics& dyn,
              double time, const VecX& x, TrackingReport& r) {
    const int nf = dyn.freeCount();
    const Vec3 planned = toolPosition(sc.model, sampleTrajectory(plan, time).q);
    const Vec3 executed =
        toolPosition(sc.model, dyn.assemble(x.head(nf), prescribedLaw(sc, time).q));
    r.time.push_back(time);
    r.plannedTool.push_back(planned);
    r.executedTool.push_back(executed);
    return (executed - planned).norm();
}

} // namespace

TrackingReport checkTracking(const Scenario& sc, const Trajectory& plan,
                             const TrackingSettings& settings) {
    TrackingReport r;
    r.ran = true;
    r.naturalFrequency = settings.naturalFrequency;
    r.damping = settings.damping;
    r.tolerance = settings.tolerance;
    r.substeps = std::max(1, settings.substeps);
    const RobotModel& model = sc.model;
    const StateSpaceDynamics dyn(model);
    const int nv = dyn.velocityCount();
    const Controller controller(sc, plan, dyn, settings);
    const auto& actuator = dyn.controlActuators();

    const int steps = plan.points * r.substeps;
    const double H = plan.duration / steps;
    std::vector<int> clippedSteps(static_cast<size_t>(nv), 0);
    const auto na = static_cast<size_t>(model.actuators().count());
    r.clipped.assign(na, std::vector<bool>(steps, false));
    VecX x = dyn.stateOf(plan.q.col(0), plan.qd.col(0));
    std::vector<bool> clipped;
    bool diverged = false;
    for (int k = 0; k < steps && !diverged; ++k) {
        const double time = plan.duration * k / steps;
        const double dev = record(sc, plan, dyn, time, x, r);
        if (dev > r.maxDeviation) r.maxDeviation = dev, r.maxDeviationTime = time;
        const int j = k / r.substeps;
        const double ds = 1.0 / r.substeps;
        x = rk4Step(controller, j, (k % r.substeps) * ds, ds, H, x, clipped);
        for (int f = 0; f < nv; ++f)
            if (clipped[static_cast<size_t>(f)]) {
                ++clippedSteps[static_cast<size_t>(f)];
                r.clipped[static_cast<size_t>(actuator[static_cast<size_t>(f)])]
                         [static_cast<size_t>(k)] = true;
            }
        diverged = !x.allFinite();
    }
    if (diverged) {
        r.maxDeviation = r.finalError = kInf;
    } else {
        const double dev = record(sc, plan, dyn, plan.duration, x, r);
        if (dev > r.maxDeviation) r.maxDeviation = dev, r.maxDeviationTime = plan.duration;
        r.finalError = (r.executedTool.back() - sc.task.goal).norm();
    }
    r.saturatedFractionPerActuator.assign(na, 0.0);
    for (int f = 0; f < nv; ++f) {
        const double share = double(clippedSteps[static_cast<size_t>(f)]) / steps;
        const int a = actuator[static_cast<size_t>(f)];
        r.saturatedFractionPerActuator[static_cast<size_t>(a)] = share;
        if (share > r.saturatedFraction || r.saturatedActuator < 0)
            r.saturatedFraction = share, r.saturatedActuator = a;
    }
    r.executable = !diverged && r.maxDeviation <= r.tolerance;
    return r;
}

} // namespace maxload
