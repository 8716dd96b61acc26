#include "sweep/ParameterSweep.h"
#include "support/Format.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>

namespace maxload {

namespace {
constexpr int kMaxSweepSteps = 100000;
constexpr int kMaxSweepJobs = 256;

Json documentFor(const Json& doc, const SweepSpec& spec, double value) {
    Json d = doc;
    for (const auto& o : spec.overrides) {
        const auto eq = o.find('=');
        if (eq == std::string::npos)
            throw ScenarioError({{"", "override \"" + o + "\" is not of the form path=value"}});
        applyOverride(d, o.substr(0, eq), o.substr(eq + 1));
    }
    applyOverride(d, spec.parameter, numberText(value, 17));
    return d;
}
} // namespace

std::vector<double> sweepValues(const SweepSpec& spec) {
    std::vector<double> v;
    const int n = std::max(spec.steps, 1);
    v.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
        v.push_back(n == 1 ? spec.from : spec.from + (spec.to - spec.from) * i / (n - 1));
    return v;
}

void validateSweep(const Json& doc, const SweepSpec& spec) {
    std::vector<SceneIssue> issues;
    if (spec.parameter.empty()) issues.push_back({"--param", "no parameter given"});
    if (!std::isfinite(spec.from)) issues.push_back({"--from", "must be a finite number"});
    if (!std::isfinite(spec.to)) issues.push_back({"--to", "must be a finite number"});
    if (spec.steps < 1 || spec.steps > kMaxSweepSteps)
        issues.push_back({"--steps", "must be between 1 and " + std::to_string(kMaxSweepSteps) +
                                         " (got " + std::to_string(spec.steps) + ")"});
    if (spec.jobs < 1 || spec.jobs > kMaxSweepJobs)
        issues.push_back({"--jobs", "must be between 1 and " + std::to_string(kMaxSweepJobs) +
                                        " (got " + std::to_string(spec.jobs) + ")"});
    if (!issues.empty()) throw ScenarioError(issues);
    // The parameter must exist and hold a number (or an expression): sweeping a name or an
    // object would only fail at every point.
    const std::string ptr = pointerOfPath(doc, spec.parameter);
    const Json::json_pointer jp(ptr);
    const auto noValue = [&] {
        return ScenarioError({{ptr, "the scene has no value \"" + spec.parameter +
                                        "\" to sweep (see docs/scene-format.md)"}});
    };
    if (ptr.empty()) { // as --set says it: where the path stops and what is missing there
        std::string deepest;
        const std::string why = pathProblem(doc, spec.parameter, deepest);
        throw ScenarioError({{deepest, "--param " + spec.parameter + ": " + why}});
    }
    if (doc.contains(jp)) {
        const Json& at = doc.at(jp);
        if (!at.is_number() && !at.is_string())
            throw ScenarioError({{ptr, "the swept parameter must be a number, not " +
                                           std::string(at.type_name())}});
    } else {
        // A key the file leaves at its default (task.torque_reserve, say) can be swept: the
        // sweep writes it. A key the loader does not know would only be ignored.
        Json probe = doc;
        try {
            applyOverride(probe, spec.parameter, numberText(spec.from, 17));
        } catch (const ScenarioError&) {
            throw noValue();
        }
        for (const auto& w : scenarioFromJson(probe).warnings)
            if (w.pointer == ptr) throw noValue();
    }
    // Both ends must give valid scenes (the values in between are checked as they run).
    scenarioFromJson(documentFor(doc, spec, spec.from));
    scenarioFromJson(documentFor(doc, spec, spec.to));
}

SweepResult runSweep(const Json& doc, const SweepSpec& spec, const SweepProgress& progress,
                     const std::atomic<bool>* cancel) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const std::vector<double> values = sweepValues(spec);
    SweepResult res;
    res.jobs = std::clamp(spec.jobs, 1, std::max(1, static_cast<int>(values.size())));
    res.points.resize(values.size());
    std::atomic<int> next{0};
    std::mutex reportMutex;
    int done = 0;
    const int total = static_cast<int>(values.size());

    auto worker = [&]() {
        for (;;) {
            const int i = next.fetch_add(1);
            if (i >= total) return;
            SweepPoint& pt = res.points[static_cast<size_t>(i)];
            pt.index = i;
            pt.value = values[static_cast<size_t>(i)];
            if (cancel && cancel->load()) {
                pt.message = "cancelled before it started";
                pt.status = IlpStatus::Cancelled;
                continue;
            }
            const auto ts = Clock::now();
            try {
                Scenario sc = scenarioFromJson(documentFor(doc, spec, pt.value)).scenario;
                sc.solver.threads = 1; // the points are the sweep's parallel work
                IlpSolver solver(sc);
                const IlpResult r = solver.solve({}, cancel);
                pt.ran = true;
                pt.status = r.status;
                pt.message = r.message;
                pt.initialCapacity = r.initialCapacity.capacity;
                pt.loadMass = r.loadMass;
                pt.lpSolves = r.lpSolves;
                pt.defect = r.checks.defect;
                // a cancelled point skips the check: no deviation, empty in the CSV
                pt.trackingDeviation = r.tracking.ran ? r.tracking.maxDeviation : std::nan("");
                pt.executable = r.tracking.executable;
                pt.trackingTolerance = r.tracking.tolerance;
                pt.constraintsMet = std::all_of(r.constraints.begin(), r.constraints.end(),
                                                [](const FamilyCheck& c) { return c.passed; });
            } catch (const std::exception& e) { // an invalid scene at this value: report it
                pt.status = IlpStatus::Failed;
                pt.message = e.what();
            }
            pt.seconds = std::chrono::duration<double>(Clock::now() - ts).count();
            std::lock_guard<std::mutex> lock(reportMutex);
            ++done;
            if (progress) progress(pt, done, total);
        }
    };
    std::vector<std::thread> pool;
    for (int k = 1; k < res.jobs; ++k) pool.emplace_back(worker);
    worker(); // the calling thread is one of the jobs
    for (auto& t : pool) t.join();
    res.cancelled = cancel && cancel->load();
    res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return res;
}

std::string sweepCsv(const SweepSpec& spec, const SweepResult& r) {
    std::ostringstream os;
    os << std::setprecision(10);
    os << spec.parameter
       << ",status,m_load_kg,m_load_initial_kg,lp_solves,seconds,defect,tracking_deviation_m,"
          "executable,constraints_met\n";
    for (const auto& p : r.points) {
        os << p.value << ',' << (p.ran ? ilpStatusName(p.status) : "not run") << ',';
        if (p.ran) {
            os << p.loadMass << ',' << p.initialCapacity << ',' << p.lpSolves << ',' << p.seconds
               << ',' << p.defect << ',';
            if (std::isfinite(p.trackingDeviation)) os << p.trackingDeviation; // diverged: empty
            os << ',' << (p.executable ? "true" : "false");
            os << ',' << (p.constraintsMet ? "true" : "false");
        } else {
            os << ",,,,,,,";
        }
        os << '\n';
    }
    return os.str();
}

} // namespace maxload
