#include "trajectory/InitialTrajectory.h"

#include "dynamics/ConstrainedDynamics.h"
#include "dynamics/Dynamics.h"
#include "dynamics/GroundReaction.h"
#include "kinematics/Kinematics.h"
#include "support/Format.h"
#include "support/SceneError.h"
#include "transcription/Transcription.h"

#include <cmath>
#include <sstream>

namespace maxload {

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
/// With the tip-over rows on, the robot must stand at the start at rest (its centre of mass over
/// the support polygon shrunk by the margin), or no motion from there can keep it.
void checkStandsAtRest(const Scenario& sc, const VecX& q0) {
    if (!sc.stability.enabled) return;
    const StabilityMargin s = marginAtRest(sc, q0);
    if (keepsMargin(sc, s)) return;
    const bool own = sc.stability.known();
    throw ScenarioError(
        own ? "/stability/polygon" : "/base/casters",
        "the support polygon does not hold the robot at rest at the start: its centre of mass "
        "stands at (" +
            numberText(s.zmp.x(), 4) + ", " + numberText(s.zmp.y(), 4) + ") m, " +
            numberText(sc.stability.margin - s.margin, 4) +
            " m outside the polygon less its margin (edge " + std::to_string(s.edge) + ")");
}

bool wheeled(const RobotModel& model) {
    return model.base().kind == BaseKind::DifferentialDrive;
}

/// Node j of the initial path: on the start's branch of J_a (det(J_a) of det0's sign, away from
/// zero) and inside the joint limits.
void checkPathNode(const Scenario& sc, const VecX& q, double det0, int j, double time) {
    const bool goal = j == sc.task.points;
    const double det = augmentedJacobianDeterminant(sc.model, q);
    if (det * det0 <= 0.0 || std::fabs(det) < kSingularDet)
        throw ScenarioError(
            goal ? "/task/goal" : "/task",
            std::string(goal ? "the goal" : "the initial path") +
                " passes through a singularity of J_a (det(J_a) = " + numberText(det, 4) +
                " at t = " + numberText(time, 4) + " s, " + numberText(det0, 4) + " at the start)");
    checkLimits(sc, q, goal ? "/task/goal" : "/task",
                goal ? "the goal point" : "the initial path at t = " + numberText(time, 4) + " s");
}

/// A rail or a fixed base: the straight line on the time law, each node's IK from the previous
/// node's pose, qd and qdd by eqs. (8)-(9).
NodeMotion nodeWisePath(const Scenario& sc, const IkResult& ik, double det0, const Trajectory& t) {
    const RobotModel& model = sc.model;
    const Task& task = sc.task;
    const int n = model.dof(), m = task.points, r = static_cast<int>(model.redundancy().size());
    NodeMotion mo{MatX(n, m + 1), MatX(n, m + 1), MatX(n, m + 1)};
    VecX prev = ik.q;
    for (int j = 0; j <= m; ++j) {
        const TaskReference ref = taskReference(task, r, double(j) / m);
        IkResult ikj = j == 0 ? ik : inverseKinematics(model, ref.x, ref.xz, prev);
        if (!ikj.converged) {
            if (j == m)
                throw ScenarioError("/task/goal",
                                    "out of reach along the branch of the start: " + ikj.message);
            throw ScenarioError("/task", "the straight path leaves the workspace at t = " +
                                             numberText(t.time(j), 4) + " s: " + ikj.message);
        }
        checkPathNode(sc, ikj.q, det0, j, t.time(j));
        mo.q.col(j) = ikj.q;
        mo.qd.col(j) = resolvedRates(model, ikj.q, ref.xd, ref.xzd);
        mo.qdd.col(j) = resolvedAccelerations(model, ikj.q, mo.qd.col(j), ref.xdd, ref.xzdd);
        prev = ikj.q;
    }
    return mo;
}

/// A differential drive: the resolved rates integrated from the start (the pose the wheels
/// reach; no node-wise IK can respect the no-slip constraint), each node checked as the
/// node-wise path's are, and the tool at the goal at the end.
NodeMotion integratedPath(const Scenario& sc, const VecX& q0, double det0, const Trajectory& t) {
    NodeMotion mo = resolvedRateMotion(sc, q0);
    const int m = sc.task.points;
    for (int j = 0; j <= m; ++j) {
        if (!mo.q.col(j).allFinite())
            throw ScenarioError("/task", "the resolved rates of the wheeled base diverge at t = " +
                                             numberText(t.time(j), 4) + " s");
        checkPathNode(sc, mo.q.col(j), det0, j, t.time(j));
    }
    // the integration feeds the task error back; what is left at the goal is its tolerance
    constexpr double kGoalTolerance = 1e-6; // m
    const double miss = (toolPosition(sc.model, mo.q.col(m)) - sc.task.goal).norm();
    if (!(miss <= kGoalTolerance))
        throw ScenarioError("/task/goal",
                            "the wheeled base's resolved-rate motion ends " + numberText(miss, 4) +
                                " m from the goal: the goal is not reachable along the line");
    return mo;
}
} // namespace

namespace {
Trajectory buildInitialTrajectory(const Scenario& sc, double loadMass, std::optional<VecX>* start);
} // namespace

InitialOutcome tryInitialTrajectory(const Scenario& sc) {
    InitialOutcome out;
    try {
        out.trajectory = buildInitialTrajectory(sc, 0.0, &out.startPose);
    } catch (const ScenarioError& e) {
        out.issues = e.issues();
    } catch (const std::exception& e) { // a last guard: a view must not lose its event loop
        out.issues = {{"/task", e.what()}};
    }
    return out;
}

Trajectory initialTrajectory(const Scenario& sc, double loadMass) {
    return buildInitialTrajectory(sc, loadMass, nullptr);
}

namespace {
Trajectory buildInitialTrajectory(const Scenario& sc, double loadMass, std::optional<VecX>* start) {
    const RobotModel& model = sc.model;
    const Task& task = sc.task;
    const int r = static_cast<int>(model.redundancy().size());

    Trajectory t;
    t.duration = task.duration;
    t.points = task.points;
    t.loadMass = loadMass;
    t.transcription = sc.solver.transcription;

    VecX xz, xzd, xzdd;
    redundancyAt(task, r, 0, xz, xzd, xzdd);
    double det0 = 0.0;
    const IkResult ik = startPose(sc, xz, det0);
    if (start) *start = ik.q;
    if (!wheeled(model)) checkGoalPose(sc, ik.q); // a wheeled goal pose is where the wheels go
    checkFreeJointsMoveMass(model, ik.q);
    checkStandsAtRest(sc, ik.q);

    const NodeMotion mo =
        wheeled(model) ? integratedPath(sc, ik.q, det0, t) : nodeWisePath(sc, ik, det0, t);
    t.q = mo.q, t.qd = mo.qd, t.qdd = mo.qdd;
    t.tau = trajectoryTorques(sc, t, loadMass);
    return t;
}
} // namespace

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
    MatX tau(sc.model.actuators().count(), controlCount(t.transcription, t.points));
    for (int j = 0; j < tau.cols(); ++j)
        tau.col(j) = actuatorTorques(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), loadMass);
    return tau;
}

namespace {
/// The tightest load bound of the windows at the nodes, and the worst violation at m_L = 0.
struct CapacityScan {
    double lo = 0.0, hi = kInf;
    int hiActuator = -1, hiNode = -1;
    bool hiUpper = true;
    double worst = 0.0; ///< at m_L = 0
    int worstActuator = -1, worstNode = -1;
    double worstTorque = 0.0;
    bool locked = false; ///< a window violated at m_L = 0 that the load does not change
};

/// tmin <= tau0 + m_L tauL <= tmax for every limited actuator at every node, the last too (at
/// rest at the goal, still decelerating per eq. 9).
CapacityScan scanWindows(const Scenario& sc, const Trajectory& t) {
    CapacityScan c;
    c.hi = sc.task.maxLoad;
    const auto actuators = limitedActuators(sc);
    for (int j = 0; j <= t.points; ++j) {
        const VecX q = t.q.col(j), qd = t.qd.col(j), qdd = t.qdd.col(j);
        const VecX tau0 = actuatorTorques(sc.model, q, qd, qdd, 0.0);
        const VecX tauL = actuatorLoadTorques(sc.model, q, qd, qdd);
        const VecX speed = actuatorSpeeds(sc.model, q, qd);
        for (int k : actuators) {
            const TorqueWindow w = planWindow(sc, k, speed(k));
            const double viol = w.excess(tau0(k));
            if (viol > c.worst)
                c.worst = viol, c.worstActuator = k, c.worstNode = j, c.worstTorque = tau0(k);
            if (std::fabs(tauL(k)) < 1e-14) {
                c.locked = c.locked || viol > 0.0;
                continue;
            }
            const double a = (w.upper - tau0(k)) / tauL(k), b = (w.lower - tau0(k)) / tauL(k);
            const double up = tauL(k) > 0 ? a : b, low = tauL(k) > 0 ? b : a;
            if (up < c.hi) c.hi = up, c.hiActuator = k, c.hiNode = j, c.hiUpper = tauL(k) > 0;
            c.lo = std::max(c.lo, low);
        }
    }
    return c;
}
} // namespace

FixedPathCapacity fixedPathCapacity(const Scenario& sc, const Trajectory& t) {
    FixedPathCapacity c;
    const RobotModel& model = sc.model;
    const CapacityScan s = scanWindows(sc, t);
    if (s.worst > 0.0 && s.worstActuator >= 0 && (s.hi < s.lo || s.hi < 0 || s.locked)) {
        c.feasible = false;
        c.actuator = s.worstActuator;
        c.node = s.worstNode;
        c.violationAtZero = s.worst;
        const std::string unit = std::string(" ") + model.actuatorUnit(s.worstActuator);
        c.message = "the initial trajectory is infeasible even at m_L = 0: " +
                    model.actuatorName(s.worstActuator) + " needs " +
                    numberText(std::fabs(s.worstTorque), 4) + unit +
                    " at t = " + numberText(t.time(s.worstNode), 4) +
                    " s, beyond its motor's window by " + numberText(s.worst, 4) + unit;
        return c;
    }
    if (s.hi < s.lo) {
        c.feasible = false;
        c.actuator = s.hiActuator;
        c.node = s.hiNode;
        c.message = "no load satisfies every torque window on the initial trajectory";
        return c;
    }
    c.feasible = true;
    c.capacity = s.hi;
    c.actuator = s.hiActuator;
    c.node = s.hiNode;
    c.upperBound = s.hiUpper;
    c.loadCap = s.hiActuator < 0;
    c.message = c.loadCap ? "bounded by the task's max_load"
                          : model.actuatorName(s.hiActuator) + " reaches its " +
                                (s.hiUpper ? "upper" : "lower") +
                                " torque limit at t = " + numberText(t.time(s.hiNode), 4) + " s";
    return c;
}

} // namespace maxload
