#include "trajectory/InitialTrajectory.h"

#include "dynamics/Dynamics.h"
#include "kinematics/Kinematics.h"
#include "support/Format.h"
#include "support/SceneError.h"
#include "transcription/Transcription.h"

#include <cmath>
#include <sstream>

namespace maxload {

namespace {} // namespace

SingularityReport singularityReport(const Scenario& sc, const Trajectory& t) {
    SingularityReport r;
    r.detJa.resize(t.points + 1);
    r.minAbsDet = std::numeric_limits<double>::infinity();
    for (int j = 0; j <= t.points; ++j) {
        r.detJa(j) = augmentedJacobianDeterminant(sc.model, t.q.col(j));
        if (std::fabs(r.detJa(j)) < sc.solver.singularityThreshold) r.nearNodes.push_back(j);
        if (std::fabs(r.detJa(j)) < r.minAbsDet) {
            r.minAbsDet = std::fabs(r.detJa(j));
            r.minNode = j;
        }
    }
    return r;
}

namespace {
void checkLimits(const Scenario& sc, const VecX& q, const std::string& ptr,
                 const std::string& where) {
    for (int i = 0; i < sc.model.dof(); ++i) {
        const Joint& J = sc.model.joint(i);
        const double tol = 1e-9;
        if (q(i) < J.lower - tol || q(i) > J.upper + tol)
            throw ScenarioError(ptr, where + " needs " + J.name + " = " + numberText(q(i), 6) +
                                         ", outside its limits [" + numberText(J.lower, 6) + ", " +
                                         numberText(J.upper, 6) + "]");
    }
}
} // namespace

namespace {
/// X_z at node j of m, on the same rest-to-rest law as the tool point. (The ILP's discrete
/// model uses the transcription's form of the prescribed joints' law, prescribedMotion(); the
/// initial trajectory is the designed continuous motion, sampled.)
/// The task's reference at the fraction u (0..1) of the motion: the tool on the straight line
/// and the redundancy functions on the time law, with their rates and accelerations.
struct TaskReference {
    Vec3 x, xd, xdd;
    VecX xz, xzd, xzdd;
};
TaskReference taskReference(const Task& task, int r, double u) {
    const double T = task.duration;
    const TimeLawValue s = evaluateTimeLaw(task.timeLaw, std::clamp(u, 0.0, 1.0));
    const Vec3 dx = task.goal - task.start;
    TaskReference ref{
        task.start + dx * s.s, dx * s.ds / T, dx * s.dds / (T * T), VecX(r), VecX(r), VecX(r)};
    for (int k = 0; k < r; ++k) {
        const auto ks = static_cast<size_t>(k);
        const double d = task.redundancyEnd[ks] - task.redundancyStart[ks];
        ref.xz(k) = task.redundancyStart[ks] + d * s.s;
        ref.xzd(k) = d * s.ds / T;
        ref.xzdd(k) = d * s.dds / (T * T);
    }
    return ref;
}

/// The redundancy functions' values, rates and accelerations at node j.
void redundancyAt(const Task& task, int r, int j, VecX& xz, VecX& xzd, VecX& xzdd) {
    TaskReference ref = taskReference(task, r, double(j) / task.points);
    xz = std::move(ref.xz), xzd = std::move(ref.xzd), xzdd = std::move(ref.xzdd);
}

/// The start pose: IK from the task's seed (a prescribed joint's start is known), inside the
/// joint limits, away from a singularity and on the branch the task asks for; det0 is its
/// det(J_a).
IkResult startPose(const Scenario& sc, const VecX& xz, double& det0) {
    const RobotModel& model = sc.model;
    const Task& task = sc.task;
    VecX seed = task.ikSeed;
    for (size_t k = 0; k < model.redundancy().size(); ++k) {
        const auto& g = model.redundancy()[k];
        if (g.prescribed >= 0)
            seed(g.prescribed) =
                (xz(static_cast<Eigen::Index>(k)) - g.offset) / g.coefficients(g.prescribed);
    }
    IkResult ik = inverseKinematics(model, task.start, xz, seed);
    if (!ik.converged) throw ScenarioError("/task/start", "out of reach: " + ik.message);
    checkLimits(sc, ik.q, "/task/start", "the start point");
    det0 = augmentedJacobianDeterminant(model, ik.q);
    if (std::fabs(det0) < kSingularDet)
        throw ScenarioError("/task/start",
                            "the start pose is singular: det(J_a) = " + numberText(det0, 4));
    if (task.detSign != 0 && (det0 > 0 ? 1 : -1) != task.detSign)
        throw ScenarioError("/task/branch/det_sign",
                            "the IK solution from the seed has det(J_a) = " + numberText(det0, 4) +
                                ", not of sign " + std::to_string(task.detSign) +
                                ": choose a seed on the other branch");
    return ik;
}

/// The goal first, from the start's branch: an unreachable goal is named as such, not as a path
/// that leaves the workspace somewhere on the way.
void checkGoalPose(const Scenario& sc, const VecX& qStart) {
    const RobotModel& model = sc.model;
    VecX xzg, xzdg, xzddg;
    redundancyAt(sc.task, static_cast<int>(model.redundancy().size()), sc.task.points, xzg, xzdg,
                 xzddg);
    const IkResult g = inverseKinematics(model, sc.task.goal, xzg, qStart);
    if (!g.converged) throw ScenarioError("/task/goal", "out of reach: " + g.message);
    checkLimits(sc, g.q, "/task/goal", "the goal point");
    const double detg = augmentedJacobianDeterminant(model, g.q);
    if (std::fabs(detg) < kSingularDet)
        throw ScenarioError("/task/goal",
                            "the goal pose is singular: det(J_a) = " + numberText(detg, 4));
}

/// Every free joint must move some mass or inertia, or M_ff is singular and eq. (11) has no
/// solution.
void checkFreeJointsMoveMass(const RobotModel& model, const VecX& q) {
    const MatX M = massMatrix(model, q, 0.0);
    for (int i : model.freeJoints())
        if (!(M(i, i) > 1e-12 * std::max(1.0, M.diagonal().maxCoeff())))
            throw ScenarioError("/joints/" + std::to_string(i) + "/body",
                                "joint " + model.joint(i).name +
                                    " moves no mass or inertia along its axis: the mass "
                                    "matrix M is singular (eq. 11)");
}
} // namespace

InitialOutcome tryInitialTrajectory(const Scenario& sc) {
    InitialOutcome out;
    try {
        out.trajectory = initialTrajectory(sc, 0.0);
    } catch (const ScenarioError& e) {
        out.issues = e.issues();
    } catch (const std::exception& e) { // a last guard: a view must not lose its event loop
        out.issues = {{"/task", e.what()}};
    }
    return out;
}

Trajectory initialTrajectory(const Scenario& sc, double loadMass) {
    const RobotModel& model = sc.model;
    const Task& task = sc.task;
    const int n = model.dof(), m = task.points;
    const double T = task.duration;
    const int r = static_cast<int>(model.redundancy().size());

    Trajectory t;
    t.duration = T;
    t.points = m;
    t.loadMass = loadMass;
    t.transcription = sc.solver.transcription;
    t.q.resize(n, m + 1);
    t.qd.resize(n, m + 1);
    t.qdd.resize(n, m + 1);

    VecX xz, xzd, xzdd;
    redundancyAt(task, r, 0, xz, xzd, xzdd);
    double det0 = 0.0;
    const IkResult ik = startPose(sc, xz, det0);
    checkGoalPose(sc, ik.q);
    checkFreeJointsMoveMass(model, ik.q);

    // The straight line on the time law, each node's IK from the previous node's pose.
    const Vec3 dx = task.goal - task.start;
    VecX prev = ik.q;
    for (int j = 0; j <= m; ++j) {
        const TimeLawValue s = evaluateTimeLaw(task.timeLaw, double(j) / m);
        redundancyAt(task, r, j, xz, xzd, xzdd);
        const Vec3 target = task.start + dx * s.s;
        IkResult ikj = j == 0 ? ik : inverseKinematics(model, target, xz, prev);
        if (!ikj.converged) {
            if (j == m)
                throw ScenarioError("/task/goal",
                                    "out of reach along the branch of the start: " + ikj.message);
            throw ScenarioError("/task", "the straight path leaves the workspace at t = " +
                                             numberText(t.time(j), 4) + " s: " + ikj.message);
        }
        const double det = augmentedJacobianDeterminant(model, ikj.q);
        if (det * det0 <= 0.0 || std::fabs(det) < kSingularDet)
            throw ScenarioError(j == m ? "/task/goal" : "/task",
                                std::string(j == m ? "the goal" : "the initial path") +
                                    " passes through a singularity of J_a (det(J_a) = " +
                                    numberText(det, 4) + " at t = " + numberText(t.time(j), 4) +
                                    " s, " + numberText(det0, 4) + " at the start)");
        checkLimits(sc, ikj.q, j == m ? "/task/goal" : "/task",
                    j == m ? "the goal point"
                           : "the initial path at t = " + numberText(t.time(j), 4) + " s");
        t.q.col(j) = ikj.q;
        t.qd.col(j) = resolvedRates(model, ikj.q, dx * s.ds / T, xzd);
        t.qdd.col(j) = resolvedAccelerations(model, ikj.q, t.qd.col(j), dx * s.dds / (T * T), xzdd);
        prev = ikj.q;
    }
    t.tau = trajectoryTorques(sc, t, loadMass);
    return t;
}

NodeMotion resolvedRateMotion(const Scenario& sc, const VecX& q0, int substeps) {
    const RobotModel& model = sc.model;
    const Task& task = sc.task;
    const int n = model.dof(), m = task.points, r = static_cast<int>(model.redundancy().size());
    const double h = task.duration / m, dt = h / substeps;
    // eq. (8) with the task error fed back at a rate well above the motion's (1 / 50 s), so
    // that the integration's error does not accumulate along the line
    constexpr double kFeedback = 50.0;
    auto rates = [&](double time, const VecX& q) {
        const TaskReference ref = taskReference(task, r, time / task.duration);
        return VecX(resolvedRates(model, q, ref.xd + kFeedback * (ref.x - toolPosition(model, q)),
                                  ref.xzd + kFeedback * (ref.xz - redundancyValues(model, q))));
    };
    NodeMotion mo{MatX(n, m + 1), MatX(n, m + 1), MatX(n, m + 1)};
    VecX q = q0;
    for (int j = 0; j <= m; ++j) {
        const double tj = j * h;
        const TaskReference ref = taskReference(task, r, tj / task.duration);
        mo.q.col(j) = q;
        mo.qd.col(j) = resolvedRates(model, q, ref.xd, ref.xzd); // eq. (8) itself at the nodes
        mo.qdd.col(j) = resolvedAccelerations(model, q, mo.qd.col(j), ref.xdd, ref.xzdd);
        if (j == m) break;
        for (int k = 0; k < substeps; ++k) { // RK4
            const double t = tj + k * dt;
            const VecX k1 = rates(t, q), k2 = rates(t + dt / 2, q + dt / 2 * k1),
                       k3 = rates(t + dt / 2, q + dt / 2 * k2), k4 = rates(t + dt, q + dt * k3);
            q += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
    }
    return mo;
}

MatX trajectoryTorques(const Scenario& sc, const Trajectory& t, double loadMass) {
    MatX tau(sc.model.dof(), controlCount(t.transcription, t.points));
    for (int j = 0; j < tau.cols(); ++j)
        tau.col(j) = inverseDynamics(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), loadMass);
    return tau;
}

FixedPathCapacity fixedPathCapacity(const Scenario& sc, const Trajectory& t) {
    FixedPathCapacity c;
    double lo = 0.0, hi = sc.task.maxLoad;
    int hiJoint = -1, hiNode = -1;
    bool hiUpper = true;
    double worst = 0.0;
    int worstJoint = -1, worstNode = -1;
    const auto joints = limitedJoints(sc);
    bool locked = false; // a window violated at m_L = 0 that the load does not change
    // every node, the last too (at rest at the goal, still decelerating per eq. 9)
    for (int j = 0; j <= t.points; ++j) {
        const VecX tau0 = inverseDynamics(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), 0.0);
        const VecX tauL = loadTorque(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j));
        for (int i : joints) {
            const TorqueWindow w = planWindow(sc, i, t.qd(i, j));
            const double tmin = w.lower, tmax = w.upper;
            const double viol = std::max(tau0(i) - tmax, tmin - tau0(i));
            if (viol > worst) worst = viol, worstJoint = i, worstNode = j;
            // tmin <= tau0 + m tauL <= tmax
            if (std::fabs(tauL(i)) < 1e-14) {
                locked = locked || viol > 0.0;
                continue;
            }
            const double a = (tmax - tau0(i)) / tauL(i), b = (tmin - tau0(i)) / tauL(i);
            const double up = tauL(i) > 0 ? a : b, low = tauL(i) > 0 ? b : a;
            if (up < hi) hi = up, hiJoint = i, hiNode = j, hiUpper = tauL(i) > 0;
            lo = std::max(lo, low);
        }
    }
    if (worst > 0.0 && worstJoint >= 0 && (hi < lo || hi < 0 || locked)) {
        c.feasible = false;
        c.joint = worstJoint;
        c.node = worstNode;
        c.violationAtZero = worst;
        const std::string unit =
            sc.model.joint(worstJoint).type == JointType::Revolute ? " N·m" : " N";
        c.message =
            "the initial trajectory is infeasible even at m_L = 0: " +
            sc.model.joint(worstJoint).name + " needs " +
            numberText(std::fabs(inverseDynamics(sc.model, t.q.col(worstNode), t.qd.col(worstNode),
                                                 t.qdd.col(worstNode), 0.0)(worstJoint)),
                       4) +
            unit + " at t = " + numberText(t.time(worstNode), 4) +
            " s, beyond its motor's window by " + numberText(worst, 4) + unit;
        return c;
    }
    if (hi < lo) {
        c.feasible = false;
        c.joint = hiJoint;
        c.node = hiNode;
        c.message = "no load satisfies every torque window on the initial trajectory";
        return c;
    }
    c.feasible = true;
    c.capacity = hi;
    c.joint = hiJoint;
    c.node = hiNode;
    c.upperBound = hiUpper;
    c.loadCap = hiJoint < 0;
    c.message = c.loadCap ? "bounded by the task's max_load"
                          : sc.model.joint(hiJoint).name + " reaches its " +
                                (hiUpper ? "upper" : "lower") +
                                " torque limit at t = " + numberText(t.time(hiNode), 4) + " s";
    return c;
}

} // namespace maxload
