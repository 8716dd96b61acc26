// The "redundancy" and "task" sections: the redundancy functions (eq. 6), the timing,
// the branch, the end tolerances and the load bounds. (docs/scene-format.md)

#include "scene/SceneSections.h"

namespace maxload::scene {

/// One function of /redundancy (eq. 6): g = offset + sum c_i q_i, and the joint it prescribes.
RedundancyFunction readRedundancyFunction(Reader& rd, const Json& rj, const std::string& p,
                                          const std::vector<Joint>& joints) {
    rd.checkKeys(rj, p, {"name", "offset", "coefficients", "prescribes"});
    RedundancyFunction g;
    g.name = rd.string(rj, p, "name").value_or("");
    g.offset = rd.number(rj, p, "offset", 0.0).value_or(0.0);
    rd.within(child(p, "offset"), g.offset, ranges::kRedundancyValue);
    g.coefficients = VecX::Zero(static_cast<int>(joints.size()));
    if (const Json* co = rd.member(rj, p, "coefficients", true);
        co && rd.isObject(*co, child(p, "coefficients"))) {
        for (auto it = co->begin(); it != co->end(); ++it) {
            const std::string cp = child(child(p, "coefficients"), it.key());
            const int ji = jointIndex(joints, it.key());
            if (ji < 0) {
                rd.error(cp, "no joint named '" + it.key() + "'");
                continue;
            }
            if (auto c = rd.number(it.value(), cp); c && rd.within(cp, *c, ranges::kCoefficient))
                g.coefficients(ji) = *c;
        }
        if (!joints.empty() && g.coefficients.cwiseAbs().maxCoeff() == 0.0)
            rd.error(child(p, "coefficients"), "at least one coefficient must be non-zero");
    }
    if (auto pr = rd.string(rj, p, "prescribes", std::string())) {
        if (!pr->empty()) {
            g.prescribed = jointIndex(joints, *pr);
            if (g.prescribed < 0) {
                rd.error(child(p, "prescribes"), "no joint named '" + *pr + "'");
            } else {
                VecX others = g.coefficients;
                others(g.prescribed) = 0.0;
                if (g.coefficients(g.prescribed) == 0.0)
                    rd.error(child(p, "prescribes"),
                             "the function does not depend on joint '" + *pr + "'");
                else if (others.cwiseAbs().maxCoeff() > 0.0)
                    rd.error(child(p, "prescribes"),
                             "a prescribing function must depend on the prescribed "
                             "joint only");
            }
        }
    }
    return g;
}

std::vector<RedundancyFunction>
readRedundancy(Reader& rd, const Json& doc, const std::vector<Joint>& joints, int constraintRows) {
    std::vector<RedundancyFunction> red;
    if (const Json* ra = rd.member(doc, "", "redundancy", false)) {
        if (!ra->is_array())
            rd.error("/redundancy", "must be an array of redundancy functions");
        else
            for (size_t k = 0; k < ra->size(); ++k) {
                const std::string p = child("/redundancy", k);
                if (rd.isObject((*ra)[k], p))
                    red.push_back(readRedundancyFunction(rd, (*ra)[k], p, joints));
            }
    }
    const size_t n = joints.size(), c = static_cast<size_t>(constraintRows);
    if (n > 0 && 3 + red.size() + c != n)
        rd.error("/redundancy",
                 "the robot has " + std::to_string(n) + " joints but the tool point and " +
                     std::to_string(red.size()) + " redundancy function(s) fix " +
                     std::to_string(3 + red.size()) + " coordinates" +
                     (c ? " and the wheels' no-slip row " + std::to_string(c) + " more" : "") +
                     ": J_a (eq. 5) must be square");

    return red;
}

/// /task's duration T and interval count m, and the time law.
void readTiming(Reader& rd, const Json& tj, const std::string& p, Task& T) {
    if (auto d = rd.number(tj, p, "duration")) {
        T.duration = *d;
        if (*d <= 0)
            rd.error("/task/duration", "duration T must be > 0 s (got " + numberText(*d, 10) + ")");
        else if (*d < 1e-2) // h = T/m would reach the rounding of the states (1e-300: nan)
            rd.error("/task/duration",
                     "duration T of " + numberText(*d, 10) + " s is below the supported 0.01 s");
        else if (*d > 1e4)
            rd.error("/task/duration",
                     "duration T of " + numberText(*d, 10) + " s is beyond the supported 10000 s");
    }
    if (auto m = rd.integer(tj, p, "points")) {
        T.points = *m;
        if (*m < 2)
            rd.error("/task/points", "needs at least 2 intervals (got " + std::to_string(*m) + ")");
        else if (*m > kMaxPoints)
            rd.error("/task/points", std::to_string(*m) +
                                         " intervals is beyond the supported maximum of " +
                                         std::to_string(kMaxPoints));
    }
    rd.choice(tj, p, "time_law", T.timeLaw,
              {{"cubic", TimeLaw::Cubic}, {"quintic", TimeLaw::Quintic}});
}

/// The start and end value of each redundancy function (/task/redundancy).
void readTaskRedundancy(Reader& rd, const Json& tj, const std::string& p,
                        const std::vector<RedundancyFunction>& red, Task& T) {
    T.redundancyStart.assign(red.size(), 0.0);
    T.redundancyEnd.assign(red.size(), 0.0);
    const Json* rj = rd.member(tj, p, "redundancy", !red.empty());
    if (rj && rd.isObject(*rj, "/task/redundancy")) {
        std::vector<std::string> names;
        for (const auto& g : red) names.push_back(g.name);
        rd.knownKeys("/task/redundancy", std::move(names));
        for (auto it = rj->begin(); it != rj->end(); ++it) {
            bool found = false;
            for (const auto& g : red) found = found || g.name == it.key();
            if (!found)
                rd.warn(child("/task/redundancy", it.key()),
                        "no redundancy function of that name, ignored");
        }
        for (size_t k = 0; k < red.size(); ++k) {
            const std::string rp = child("/task/redundancy", red[k].name);
            const Json* e = rd.member(*rj, "/task/redundancy", red[k].name.c_str(), true);
            if (!e || !rd.isObject(*e, rp)) continue;
            rd.checkKeys(*e, rp, {"start", "end"});
            T.redundancyStart[k] = rd.number(*e, rp, "start").value_or(0.0);
            T.redundancyEnd[k] = rd.number(*e, rp, "end").value_or(0.0);
            rd.within(child(rp, "start"), T.redundancyStart[k], ranges::kRedundancyValue);
            rd.within(child(rp, "end"), T.redundancyEnd[k], ranges::kRedundancyValue);
        }
    }
}

/// The IK branch (/task/branch): a seed per joint and the sign of det(J_a).
void readBranch(Reader& rd, const Json& bj, const std::vector<Joint>& joints, Task& T) {
    const std::string p = "/task/branch";
    if (!rd.isObject(bj, p)) return;
    rd.checkKeys(bj, p, {"seed", "det_sign"});
    if (const Json* sj = rd.member(bj, p, "seed", false); sj && rd.isObject(*sj, p + "/seed")) {
        for (auto it = sj->begin(); it != sj->end(); ++it) {
            const std::string sp = child(p + "/seed", it.key());
            const int ji = jointIndex(joints, it.key());
            if (ji < 0)
                rd.error(sp, "no joint named '" + it.key() + "'");
            else if (auto v = rd.number(it.value(), sp);
                     v && rd.within(sp, *v, ranges::kJointValue))
                T.ikSeed(ji) = *v;
        }
    }
    if (auto ds = rd.integer(bj, p, "det_sign", 0)) {
        T.detSign = *ds;
        if (*ds < -1 || *ds > 1) rd.error(p + "/det_sign", "must be -1, 0 or +1");
    }
}

/// A tolerance or weight of /task/end_tolerance: >= 0 and in its range.
double endToleranceValue(Reader& rd, const Json& ej, const char* key, double fallback,
                         const char* what, const Range& range) {
    const std::string ep = "/task/end_tolerance";
    const double v = rd.number(ej, ep, key, fallback).value_or(fallback);
    if (v < 0)
        rd.error(child(ep, key), std::string(what) + " must be >= 0");
    else
        rd.within(child(ep, key), v, range);
    return v;
}

/// The end-state tolerances (eqs. 32-33) and the end error's weight W.
void readEndTolerance(Reader& rd, const Json& ej, Task& T) {
    if (!rd.isObject(ej, "/task/end_tolerance")) return;
    rd.checkKeys(ej, "/task/end_tolerance", {"position", "velocity", "weight"});
    T.endTolerancePosition =
        endToleranceValue(rd, ej, "position", 0.0, "tolerance", ranges::kEndTolerance);
    T.endToleranceVelocity =
        endToleranceValue(rd, ej, "velocity", 0.0, "tolerance", ranges::kEndTolerance);
    T.endErrorWeight = endToleranceValue(rd, ej, "weight", 10.0, "weight W", ranges::kEndWeight);
}

/// The bound on m_L and the torque reserve (the share of K1 held back for feedback).
void readLoadBounds(Reader& rd, const Json& tj, const std::string& p, Task& T) {
    T.limitPrescribedTorque = rd.boolean(tj, p, "limit_prescribed_torque", false).value_or(false);
    T.maxLoad = rd.number(tj, p, "max_load", 1000.0).value_or(1000.0);
    if (T.maxLoad <= 0)
        rd.error("/task/max_load", "upper bound on m_L must be > 0 kg");
    else
        rd.within("/task/max_load", T.maxLoad, ranges::kMaxLoad);
    if (auto r = rd.number(tj, p, "torque_reserve", T.torqueReserve)) {
        if (!(*r >= 0 && *r < 0.5))
            rd.error("/task/torque_reserve",
                     "the share of K1 held back for feedback must be in [0, 0.5) (got " +
                         numberText(*r, 10) + ")");
        else
            T.torqueReserve = *r;
    }
}

/// /task: the straight line from start to goal in T with m intervals, the redundancy profile,
/// the IK branch, the end tolerances and the load's bounds.
void readTask(Reader& rd, const Json& doc, const std::vector<Joint>& joints,
              const std::vector<RedundancyFunction>& red, Task& T) {
    const Json* tj = rd.member(doc, "", "task", true);
    const std::string p = "/task";
    if (!tj || !rd.isObject(*tj, p)) return;
    rd.checkKeys(*tj, p,
                 {"start", "goal", "duration", "points", "time_law", "redundancy", "branch",
                  "end_tolerance", "limit_prescribed_torque", "max_load", "torque_reserve"});
    T.start = rd.vec3(*tj, p, "start").value_or(Vec3::Zero());
    T.goal = rd.vec3(*tj, p, "goal").value_or(Vec3::Zero());
    readTiming(rd, *tj, p, T);
    readTaskRedundancy(rd, *tj, p, red, T);
    T.ikSeed = VecX::Zero(static_cast<int>(joints.size()));
    if (const Json* bj = rd.member(*tj, p, "branch", false)) readBranch(rd, *bj, joints, T);
    if (const Json* ej = rd.member(*tj, p, "end_tolerance", false)) readEndTolerance(rd, *ej, T);
    readLoadBounds(rd, *tj, p, T);
}

} // namespace maxload::scene
