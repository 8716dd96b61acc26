#include "checks/ActiveSet.h"

#include "dynamics/ConstrainedDynamics.h"
#include "dynamics/Dynamics.h"

#include <map>

namespace maxload {

namespace {
/// The constraints in the order they are first met, by name.
struct Collector {
    std::vector<ActiveConstraint> list;
    std::map<std::string, size_t> index;
    void add(ActiveConstraint::Kind kind, const std::string& name, int node, double seconds,
             const std::string& subject = "", bool upper = false) {
        auto [it, fresh] = index.try_emplace(name, list.size());
        if (fresh) list.push_back({kind, name, subject, upper, {}, 0.0});
        ActiveConstraint& c = list[it->second];
        c.nodes.push_back(node);
        c.seconds += seconds;
    }
};

void addWindows(const Scenario& sc, const Trajectory& t, Collector& out) {
    const std::vector<int> limited = limitedActuators(sc);
    for (int j = 0; j < t.tau.cols(); ++j) {
        const VecX speed = actuatorSpeeds(sc.model, t.q.col(j), t.qd.col(j));
        for (int k : limited) {
            const TorqueWindow w = planWindow(sc, k, speed(k));
            const double tol = kActiveTolerance * sc.model.actuatorMotor(k).K1, tau = t.tau(k, j);
            const std::string name = sc.model.actuatorName(k) + " torque window";
            if (tau >= w.upper - tol)
                out.add(ActiveConstraint::Kind::Window, name + " (upper)", j,
                        t.nodeSeconds(j, true), sc.model.actuatorName(k), true);
            else if (tau <= w.lower + tol)
                out.add(ActiveConstraint::Kind::Window, name + " (lower)", j,
                        t.nodeSeconds(j, true), sc.model.actuatorName(k), false);
        }
    }
}

void addJointLimits(const Scenario& sc, const Trajectory& t, Collector& out) {
    for (int i : sc.model.freeJoints()) {
        const Joint& J = sc.model.joint(i);
        for (int j = 1; j <= t.points; ++j) { // (eq. 29 holds from node 1: node 0 is the start)
            const double q = t.q(i, j);
            if (std::isfinite(J.upper) && q >= J.upper - kActiveTolerance)
                out.add(ActiveConstraint::Kind::JointLimit, J.name + " joint limit (upper)", j,
                        t.nodeSeconds(j, false), J.name, true);
            else if (std::isfinite(J.lower) && q <= J.lower + kActiveTolerance)
                out.add(ActiveConstraint::Kind::JointLimit, J.name + " joint limit (lower)", j,
                        t.nodeSeconds(j, false), J.name, false);
        }
    }
}

/// At the nodes, the closest pair at d_min; between them, at the points inside each interval
/// where the ILP also keeps d_min (geometry.samples_per_interval), read off the report's fine
/// grid where those points are on it: the interval, by its first node.
void addClearance(const Scenario& sc, const Trajectory& t, const ClearanceReport& c,
                  Collector& out) {
    const double bound = sc.geometry.clearance + kActiveTolerance;
    for (size_t j = 0; j < c.nodes.size(); ++j) {
        const ClearanceSample& s = c.nodes[j];
        if (s.any && s.distance <= bound)
            out.add(ActiveConstraint::Kind::Clearance, "clearance " + s.pair, int(j),
                    t.nodeSeconds(int(j), false), s.pair);
    }
    const int S = sc.geometry.samplesPerInterval;
    if (S < 2 || kFineGrid % S != 0 || c.fine.size() != size_t(t.points) * kFineGrid + 1) return;
    for (int j = 0; j < t.points; ++j)
        for (int k = 1; k < S; ++k)
            if (c.fine[size_t(j * kFineGrid + k * (kFineGrid / S))] <= bound) {
                // (at the ILP's own points inside the interval)
                out.add(ActiveConstraint::Kind::Clearance, "clearance between the nodes", j, t.h());
                break;
            }
}
/// At T, |X(m) - X_f| <= e (eqs. 32-33), X_f the initial trajectory's end at rest: each state
/// at a side of its tolerance, named as EndState's check names it; with e = 0 every end
/// position (velocity) is held, listed once.
void addEndState(const Scenario& sc, const Trajectory& t, const Trajectory& initial,
                 Collector& out) {
    if (initial.q.cols() == 0 || initial.q.rows() != t.q.rows()) return;
    const StateSpaceDynamics dyn(sc.model);
    const int nq = dyn.freeCount(), m = t.points;
    const VecX x = dyn.stateOf(t.q.col(m), t.qd.col(m));
    VecX target = dyn.stateOf(initial.q.col(initial.points), initial.qd.col(initial.points));
    target.tail(x.size() - nq).setZero();
    const double seconds = t.nodeSeconds(m, false);
    for (int r = 0; r < x.size(); ++r) {
        const bool position = r < nq;
        const double e = position ? sc.task.endTolerancePosition : sc.task.endToleranceVelocity;
        if (e <= 0) { // (once for all of them: at their first state)
            if (r == 0 || r == nq)
                out.add(ActiveConstraint::Kind::EndState,
                        position ? "end positions (e = 0)" : "end velocities (e = 0)", m, seconds);
            continue;
        }
        const double d = x(r) - target(r);
        if (std::abs(d) < e - kActiveTolerance) continue;
        const std::string subject =
            position ? sc.model.joint(sc.model.freeJoints()[size_t(r)]).name
                     : sc.model.actuatorName(dyn.controlActuators()[size_t(r - nq)]);
        out.add(ActiveConstraint::Kind::EndState,
                subject + (position ? " end position" : " end velocity") +
                    (d > 0 ? " (upper)" : " (lower)"),
                m, seconds, subject, d > 0);
    }
}
} // namespace

ActiveSet activeSet(const Scenario& sc, const Trajectory& t, const ClearanceReport& clearance,
                    const Trajectory& initial) {
    Collector c;
    addWindows(sc, t, c);
    addJointLimits(sc, t, c);
    addClearance(sc, t, clearance, c);
    addEndState(sc, t, initial, c);
    return {c.list};
}

std::string nodeRuns(const std::vector<int>& nodes) {
    std::string out;
    for (size_t a = 0; a < nodes.size();) {
        size_t b = a;
        while (b + 1 < nodes.size() && nodes[b + 1] == nodes[b] + 1) ++b;
        if (!out.empty()) out += ", ";
        out += std::to_string(nodes[a]);
        if (b > a) {
            out += '-';
            out += std::to_string(nodes[b]);
        }
        a = b + 1;
    }
    return out;
}

} // namespace maxload
