// The "solver" and "checks" sections: the method's choices and settings, and the
// closed-loop execution check's. (docs/scene-format.md)

#include "scene/SceneSections.h"

namespace maxload::scene {

/// /solver's choices: the LP form and method, and the transcription that goes with them.
void readSolverChoices(Reader& rd, const Json& sj, const std::string& p, SolverSettings& S) {
    rd.choice(sj, p, "lp", S.lp, {{"sparse", LpForm::Sparse}, {"condensed", LpForm::Condensed}});
    rd.choice(sj, p, "lp_method", S.lpMethod,
              {{"interior-point", LpAlgorithm::InteriorPoint},
               {"simplex", LpAlgorithm::Simplex},
               {"clp", LpAlgorithm::Clp}});
    // Defaults that follow the LP: the paper's condensed form is written for euler, and the
    // simplex slows badly on the torque-rate term.
    const bool simplexLps = S.lp == LpForm::Condensed || S.lpMethod == LpAlgorithm::Simplex;
    if (S.lp == LpForm::Condensed) S.transcription = Transcription::Euler;
    if (simplexLps) S.torqueRateWeight = 0.0;
    // (the first is the default: the ILP alone; the refinement costs about as much again)
    rd.choice(sj, p, "refine", S.refine,
              {{"none", RefineMethod::None}, {"ipopt", RefineMethod::Ipopt}});
    if (sj.contains("transcription")) {
        rd.choice(sj, p, "transcription", S.transcription,
                  {{"trapezoidal", Transcription::Trapezoidal}, {"euler", Transcription::Euler}});
        if (S.lp == LpForm::Condensed && S.transcription != Transcription::Euler)
            rd.error("/solver/transcription",
                     "the condensed LP form (the paper's eq. 45) is written for \"euler\"; "
                     "use \"euler\" or the \"sparse\" form");
    }
}

/// /solver: the method's tunables (docs/scene-format.md), each in its range.
void readSolver(Reader& rd, const Json& doc, SolverSettings& S) {
    const Json* sj = rd.member(doc, "", "solver", false);
    const std::string p = "/solver";
    if (!sj || !rd.isObject(*sj, p)) return;
    rd.checkKeys(*sj, p,
                 {"lp", "lp_method", "max_iterations", "initial_radius", "accept_defect",
                  "target_defect", "stop_defect", "stop_load_change", "polish_defect",
                  "elastic_weight", "singularity_threshold", "torque_rate_weight", "lp_time_limit",
                  "transcription", "refine"});
    readSolverChoices(rd, *sj, p, S);
    if (auto it = rd.integer(*sj, p, "max_iterations", S.maxIterations)) {
        S.maxIterations = *it;
        if (*it < 1 || *it > 100000)
            rd.error("/solver/max_iterations", "must be between 1 and 100000");
    }
    auto positive = [&](const char* key, double& target, const Range& range) {
        if (auto v = rd.number(*sj, p, key, target)) {
            if (*v <= 0)
                rd.error(child(p, key), "must be > 0 (got " + numberText(*v, 10) + ")");
            else if (rd.within(child(p, key), *v, range))
                target = *v;
        }
    };
    positive("initial_radius", S.initialRadius, ranges::kTrustRadius);
    positive("accept_defect", S.acceptDefect, ranges::kDefect);
    positive("target_defect", S.targetDefect, ranges::kDefect);
    positive("stop_defect", S.stopDefect, ranges::kDefect);
    positive("stop_load_change", S.stopLoadChange, ranges::kLoadChange);
    positive("polish_defect", S.polishDefect, ranges::kDefect);
    positive("elastic_weight", S.elasticWeight, ranges::kElasticWeight);
    positive("singularity_threshold", S.singularityThreshold, ranges::kSingularity);
    positive("lp_time_limit", S.lpTimeLimit, ranges::kLpTimeLimit);
    if (auto v = rd.number(*sj, p, "torque_rate_weight", S.torqueRateWeight)) {
        if (*v < 0)
            rd.error("/solver/torque_rate_weight", "must be >= 0 (got " + numberText(*v, 10) + ")");
        else if (rd.within("/solver/torque_rate_weight", *v, ranges::kRateWeight))
            S.torqueRateWeight = *v;
    }
}

/// The "checks" section: settings of the closed-loop execution check (checks/Tracking.h).
void readChecks(Reader& rd, const Json& doc, TrackingSettings& t) {
    const Json* cj = rd.member(doc, "", "checks", false);
    if (!cj || !rd.isObject(*cj, "/checks")) return;
    rd.checkKeys(*cj, "/checks", {"tracking"});
    const Json* tj = rd.member(*cj, "/checks", "tracking", false);
    if (!tj || !rd.isObject(*tj, "/checks/tracking")) return;
    const std::string p = "/checks/tracking";
    rd.checkKeys(*tj, p, {"natural_frequency", "damping", "tolerance", "substeps"});
    auto bounded = [&](const char* key, double& target, double lo, double hi, const char* unit) {
        if (auto v = rd.number(*tj, p, key, target)) {
            if (!(*v > lo && *v <= hi))
                rd.error(child(p, key), "must be > " + numberText(lo, 10) +
                                            " and <= " + numberText(hi, 10) + unit + " (got " +
                                            numberText(*v, 10) + ")");
            else
                target = *v;
        }
    };
    bounded("natural_frequency", t.naturalFrequency, 0.0, 1e4, " rad/s");
    bounded("damping", t.damping, 0.0, 100.0, "");
    bounded("tolerance", t.tolerance, 0.0, 100.0, " m");
    if (auto v = rd.integer(*tj, p, "substeps", t.substeps)) {
        if (*v < 20 || *v > 1000)
            rd.error(child(p, "substeps"), "RK4 steps per interval must be 20 to 1000 (h/20 or "
                                           "finer; got " +
                                               std::to_string(*v) + ")");
        else
            t.substeps = *v;
    }
}

} // namespace maxload::scene
