#pragma once
// A parameter sweep: one ILP per value of one scene parameter (any dotted path: the duration,
// the end value of beta, the base mass, a motor's K1, ...), run in parallel on a pool of worker
// threads. Each point is an independent run on its own immutable Scenario, so the results do
// not depend on the number of jobs or on the order in which the points finish.

#include "ilp/IlpSolver.h"
#include "scene/SceneLoader.h"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace maxload {

struct SweepSpec {
    std::string parameter; ///< dotted path, e.g. "task.duration"
    double from = 0.0, to = 0.0;
    int steps = 2;                      ///< number of values, from..to inclusive, evenly spaced
    int jobs = 1;                       ///< worker threads (>= 1)
    std::vector<std::string> overrides; ///< "path=value" applied first, to every point
};

/// The values of a sweep: `steps` evenly spaced from `from` to `to` inclusive.
std::vector<double> sweepValues(const SweepSpec& spec);

struct SweepPoint {
    int index = 0;
    double value = 0.0;
    bool ran = false; ///< false: cancelled before it started, or invalid
    IlpStatus status = IlpStatus::Failed;
    std::string message;          ///< the ILP's message, or the scene error for this value
    double initialCapacity = 0.0; ///< kg, fixed-path capacity of the initial trajectory
    double loadMass = 0.0;        ///< kg, m_L of the best consistent trajectory
    int lpSolves = 0;
    double seconds = 0.0; ///< wall time of this point's ILP
    double defect = 0.0;  ///< the transcription's defect of the result
    /// closed-loop execution (checks/Tracking.h): the tool's largest deviation from the plan, m
    double trackingDeviation = 0.0;
    double trackingTolerance = 0.0; ///< m, the verdict's bound
    bool executable = false;
    /// every constraint family within its tolerance (the report's "constraints met")
    bool constraintsMet = false;
};

struct SweepResult {
    std::vector<SweepPoint> points; ///< in parameter order
    double seconds = 0.0;           ///< wall time of the whole sweep
    int jobs = 1;
    bool cancelled = false;
};

/// Called from worker threads (serialized by the sweep) as each point finishes.
using SweepProgress = std::function<void(const SweepPoint& point, int done, int total)>;

/// Validate the spec against the document: the parameter exists and is a number (or a numeric
/// expression), steps and jobs are sane, every value gives a valid scene. Throws ScenarioError
/// naming the problem.
void validateSweep(const Json& doc, const SweepSpec& spec);

/// Run the sweep. `cancel` stops it: running points return within one LP solve, points not yet
/// started are skipped (ran = false).
SweepResult runSweep(const Json& doc, const SweepSpec& spec, const SweepProgress& progress = {},
                     const std::atomic<bool>* cancel = nullptr);

/// The sweep as CSV: value, status, m_L, initial capacity, LP solves, seconds, defect, the
/// closed-loop deviation and verdict.
std::string sweepCsv(const SweepSpec& spec, const SweepResult& r);

} // namespace maxload
