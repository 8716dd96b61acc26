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

    /// The free joints' torques at fraction s of interval j in state x = (q_f, qd_f) with the
    /// prescribed joints at p; `clipped` (per free joint) says which hit their window.
    /// M: the mass matrix at the current q.
    VecX torque(int j, double s, const VecX& x, const MatX& M, std::vector<bool>& clipped) const {
        const int nf = dyn_.freeCount();
        const TrajectorySample ref = sampleTrajectory(plan_, j, s);
        const VecX e = dyn_.freePart(ref.q) - x.head(nf);
        const VecX ed = dyn_.freePart(ref.qd) - x.tail(nf);
        const auto& freeJ = sc_.model.freeJoints();
        VecX tau = dyn_.freePart(ref.tau) + dyn_.freeBlock(M) * (kp_ * e + kd_ * ed);
        clipped.assign(static_cast<size_t>(nf), false);
        for (int k = 0; k < nf; ++k) {
            const TorqueWindow w = motorWindow(sc_, freeJ[static_cast<size_t>(k)], x(nf + k));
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
        const int nf = dyn_.freeCount();
        const PrescribedSample p = prescribedLaw(sc_, (j + s) * plan_.h());
        const MatX M = massMatrix(sc_.model, dyn_.assemble(x.head(nf), p.q), plan_.loadMass);
        VecX dx(2 * nf);
        dx << x.tail(nf), dyn_.acceleration(x, torque(j, s, x, M, clipped), plan_.loadMass, p, M);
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
    const int nf = dyn.freeCount();
    const Controller controller(sc, plan, dyn, settings);
    const auto& freeJ = model.freeJoints();

    const int steps = plan.points * r.substeps;
    const double H = plan.duration / steps;
    std::vector<int> clippedSteps(static_cast<size_t>(nf), 0);
    r.clipped.assign(static_cast<size_t>(model.dof()), std::vector<bool>(steps, false));
    VecX x(2 * nf);
    x << dyn.freePart(plan.q.col(0)), dyn.freePart(plan.qd.col(0));
    std::vector<bool> clipped;
    bool diverged = false;
    for (int k = 0; k < steps && !diverged; ++k) {
        const double time = plan.duration * k / steps;
        const double dev = record(sc, plan, dyn, time, x, r);
        if (dev > r.maxDeviation) r.maxDeviation = dev, r.maxDeviationTime = time;
        const int j = k / r.substeps;
        const double ds = 1.0 / r.substeps;
        x = rk4Step(controller, j, (k % r.substeps) * ds, ds, H, x, clipped);
        for (int f = 0; f < nf; ++f)
            if (clipped[static_cast<size_t>(f)]) {
                ++clippedSteps[static_cast<size_t>(f)];
                r.clipped[static_cast<size_t>(freeJ[static_cast<size_t>(f)])]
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
    r.saturatedFractionPerJoint.assign(static_cast<size_t>(model.dof()), 0.0);
    for (int f = 0; f < nf; ++f) {
        const double share = double(clippedSteps[static_cast<size_t>(f)]) / steps;
        r.saturatedFractionPerJoint[static_cast<size_t>(freeJ[static_cast<size_t>(f)])] = share;
        if (share > r.saturatedFraction || r.saturatedJoint < 0)
            r.saturatedFraction = share, r.saturatedJoint = freeJ[static_cast<size_t>(f)];
    }
    r.executable = !diverged && r.maxDeviation <= r.tolerance;
    return r;
}

} // namespace maxload
