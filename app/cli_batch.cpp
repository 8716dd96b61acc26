#include "cli_batch.h"

#include "report/Export.h"
#include "scene/SceneLoader.h"
#include "support/Format.h"
#include "support/Profile.h"
#include "sweep/ParameterSweep.h"
#include <chrono>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace maxload::cli {

namespace {

/// The scene as it stands, valid; none (its errors printed) if it is not.
std::optional<Json> loadDocument(const std::string& scene) {
    try {
        SceneDocument sd = readSceneDocument(scene); // a URDF robot expanded
        scenarioFromDocument(sd);                    // valid as it stands
        return sd.doc;
    } catch (const ScenarioError& e) {
        std::cerr << "maxload-cli: " << scene << ": invalid scene\n";
        for (const auto& is : e.issues()) std::cerr << "  error: " << is.text() << "\n";
        return std::nullopt;
    }
}

/// A closed-loop deviation in mm with its verdict: "1.31 ok", "25.6 NOT" or "diverged NOT".
std::string fmtDeviation(double metres, bool executable) {
    char buf[40];
    if (std::isfinite(metres))
        std::snprintf(buf, sizeof buf, "%.3g %s", 1e3 * metres, executable ? "ok" : "NOT");
    else
        std::snprintf(buf, sizeof buf, "diverged NOT");
    return buf;
}

void printSweepPoint(const SweepSpec& spec, const SweepPoint& p, int done, int total) {
    std::printf("  [%*d/%d] %s = %-10.6g  %-13s  m_L = %9.6f kg  (initial %8.6f kg)  %3d LPs  "
                "%7.3f s\n",
                static_cast<int>(std::to_string(total).size()), done, total, spec.parameter.c_str(),
                p.value, p.ran ? ilpStatusName(p.status) : "not run", p.loadMass, p.initialCapacity,
                p.lpSolves, p.seconds);
    if (p.ran && p.status != IlpStatus::Converged && !p.message.empty())
        std::printf("           %s\n", p.message.c_str());
    if (!p.ran && !p.message.empty()) std::printf("           %s\n", p.message.c_str());
    std::fflush(stdout);
}
} // namespace

// ---- sweep ------------------------------------------------------------------------------

int sweepCommand(const SweepArgs& args, const std::atomic<bool>& cancel) {
    const SweepSpec& spec = args.spec;
    const std::string &scene = args.scene, &csv = args.csv;
    const bool quiet = args.quiet;
    const std::optional<Json> loaded = loadDocument(scene);
    if (!loaded) return kExitBadInput;
    const Json& doc = *loaded;
    try {
        validateSweep(doc, spec);
    } catch (const ScenarioError& e) {
        std::cerr << "maxload-cli: sweep of " << spec.parameter << ": invalid\n";
        for (const auto& is : e.issues()) std::cerr << "  error: " << is.text() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "maxload-cli: sweep of " << spec.parameter << ": " << e.what() << "\n";
        return kExitBadInput;
    }
    std::printf("MaxLoad %s: sweep of %s from %g to %g in %d steps, %d job(s)\n", MAXLOAD_VERSION,
                spec.parameter.c_str(), spec.from, spec.to, spec.steps, spec.jobs);
    const SweepResult r = runSweep(
        doc, spec,
        [&](const SweepPoint& p, int done, int total) {
            if (!quiet) printSweepPoint(spec, p, done, total);
        },
        &cancel);
    std::printf("\n  %14s  %-13s  %12s  %12s  %5s  %16s\n", spec.parameter.c_str(), "status",
                "m_L [kg]", "initial [kg]", "LPs", "closed loop [mm]");
    int notConverged = 0, violated = 0;
    for (const auto& p : r.points) {
        const std::string loop = !p.ran ? "" : fmtDeviation(p.trackingDeviation, p.executable);
        std::printf("  %14.6g  %-13s  %12.6f  %12.6f  %5d  %16s\n", p.value,
                    p.ran ? ilpStatusName(p.status) : "not run", p.loadMass, p.initialCapacity,
                    p.lpSolves, loop.c_str());
        notConverged += !(p.ran && p.status == IlpStatus::Converged);
        violated += p.ran && p.status == IlpStatus::Converged && !p.constraintsMet;
    }
    std::printf("sweep: %zu points in %.3f s with %d job(s)%s; %d not converged", r.points.size(),
                r.seconds, r.jobs, r.cancelled ? " (cancelled)" : "", notConverged);
    if (violated > 0) std::printf("; %d converged with a constraint violated", violated);
    std::printf("\n");
    if (!csv.empty()) {
        try {
            writeOutput(csv, sweepCsv(spec, r));
        } catch (const std::exception& e) {
            std::cerr << "maxload-cli: " << e.what() << "\n";
            return kExitBadInput;
        }
    }
    return notConverged > 0 ? kExitNotSolved : violated > 0 ? kExitViolated : kExitOk;
}

// ---- bench ------------------------------------------------------------------------------

namespace {
struct ChildRun {
    int exitCode = -1;
    double wallSeconds = 0.0;
    double peakMegabytes = 0.0; ///< the child's maximum resident set size
};

/// Run this executable with `args` in a child process; its peak memory comes from wait4.
ChildRun runSelf(const std::vector<std::string>& args) {
    std::vector<std::string> all{"/proc/self/exe"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (auto& a : all) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    ChildRun out;
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = 0;
    const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
    if (posix_spawn(&pid, exe.c_str(), &fa, nullptr, cargv.data(), environ) != 0) {
        posix_spawn_file_actions_destroy(&fa);
        return out;
    }
    posix_spawn_file_actions_destroy(&fa);
    int status = 0;
    struct rusage ru {};
    wait4(pid, &status, 0, &ru);
    out.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    out.peakMegabytes = static_cast<double>(ru.ru_maxrss) / 1024.0; // KiB on Linux
    return out;
}

struct SolveFigures {
    int m = 0;
    std::string form, status;
    double mL = 0.0;
    int lps = 0, rows = 0, cols = 0;
    int fallbacks = 0;   ///< LPs answered by a second backend (lp_fallbacks)
    std::string backend; ///< solver.lp_method of the run
    double solveSeconds = 0.0, meanIteration = 0.0, meanLp = 0.0, meanBuild = 0.0;
    Json profile; ///< the child's "profile" (solve --profile), else null
    ChildRun child;
};

SolveFigures benchSolve(const std::string& scene, int m, bool condensed, int maxIterations,
                        const std::string& tmpJson, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"solve",   scene,    "--points", std::to_string(m),
                                  "--quiet", "--json", tmpJson};
    if (condensed) args.insert(args.end(), {"--lp", "condensed"});
    args.insert(args.end(), extra.begin(), extra.end());
    if (maxIterations > 0)
        args.insert(args.end(), {"--max-iterations", std::to_string(maxIterations)});
    SolveFigures f;
    f.m = m;
    f.form = condensed ? "condensed" : "sparse";
    std::filesystem::remove(tmpJson);
    f.child = runSelf(args);
    std::ifstream in(tmpJson);
    if (!in) {
        f.status = "no result (exit " + std::to_string(f.child.exitCode) + ")";
        return f;
    }
    const Json j = Json::parse(in, nullptr, false);
    if (j.is_discarded()) {
        f.status = "unreadable result";
        return f;
    }
    f.status = j.value("status", std::string("?"));
    f.mL = j.value("m_load", 0.0);
    f.fallbacks = j.value("lp_fallbacks", 0);
    f.solveSeconds = j.value("solve_seconds", 0.0);
    if (j.contains("profile")) f.profile = j["profile"];
    double lp = 0.0, build = 0.0;
    for (const auto& it : j["iteration_log"]) {
        ++f.lps;
        lp += it.value("lp_seconds", 0.0);
        build += it.value("build_seconds", 0.0);
        if (it.value("phase", std::string()) == "ascent" && f.rows == 0)
            f.rows = it.value("lp_rows", 0), f.cols = it.value("lp_cols", 0);
    }
    if (f.lps > 0) {
        f.meanIteration = f.solveSeconds / f.lps;
        f.meanLp = lp / f.lps;
        f.meanBuild = build / f.lps;
    }
    return f;
}

void printSolveTable(const std::vector<SolveFigures>& rows) {
    std::printf("  %5s  %-9s  %-13s  %9s  %4s  %13s  %11s  %9s  %9s  %9s  %9s  %8s  %8s\n", "m",
                "form", "status", "m_L [kg]", "LPs", "rows x cols", "s/iteration", "LP s",
                "build s", "solve s", "process s", "peak MB", "x (m0)");
    const double base = rows.empty() ? 0.0 : rows.front().meanIteration;
    for (const auto& f : rows)
        std::printf("  %5d  %-9s  %-13s  %9.6f  %4d  %6d x %-6d  %11.4f  %9.4f  %9.4f  %9.3f  "
                    "%9.3f  %8.1f  %8.1f\n",
                    f.m, f.form.c_str(), f.status.c_str(), f.mL, f.lps, f.rows, f.cols,
                    f.meanIteration, f.meanLp, f.meanBuild, f.solveSeconds, f.child.wallSeconds,
                    f.child.peakMegabytes, base > 0 ? f.meanIteration / base : 0.0);
    std::fflush(stdout);
}
/// The backends side by side at each m: per LP and per run, and against the interior point's
/// run of the same m (section 1).
void printBackendTable(const std::vector<SolveFigures>& rows,
                       const std::vector<SolveFigures>& interior) {
    std::printf("  %5s  %-14s  %-13s  %9s  %4s  %9s  %9s  %9s  %9s  %9s\n", "m", "backend",
                "status", "m_L [kg]", "LPs", "fallbacks", "LP s", "solve s", "LP x (ip)",
                "run x (ip)");
    for (const auto& f : rows) {
        const auto ip = std::find_if(interior.begin(), interior.end(),
                                     [&](const SolveFigures& g) { return g.m == f.m; });
        const bool base = ip != interior.end() && ip->meanLp > 0 && ip->solveSeconds > 0;
        std::printf("  %5d  %-14s  %-13s  %9.6f  %4d  %9d  %9.4f  %9.3f  %9.2f  %9.2f\n", f.m,
                    f.backend.c_str(), f.status.c_str(), f.mL, f.lps, f.fallbacks, f.meanLp,
                    f.solveSeconds, base ? f.meanLp / ip->meanLp : 0.0,
                    base ? f.solveSeconds / ip->solveSeconds : 0.0);
    }
    std::fflush(stdout);
}

} // namespace

namespace {
/// The bench's sections (docs/benchmarks.md), each printing its table as it goes; a child
/// process per solve writes its JSON summary to `tmp`.
class Bench {
public:
    Bench(const BenchArgs& args, const Json& doc, const std::atomic<bool>& cancel)
        : a_(args), doc_(doc), cancel_(cancel),
          tmp_((std::filesystem::temp_directory_path() /
                ("maxload-bench-" + std::to_string(getpid()) + ".json"))
                   .string()) {}
    ~Bench() { std::filesystem::remove(tmp_); }

    /// 1) the whole ILP of the sparse form per m.
    void sparseForm() {
        std::printf("\n1) Sparse LP (interior point), whole ILP per m, one child process each; "
                    "s/iteration = solve time / LP solves, x (m0) = that against the first m\n");
        for (int m : a_.points) {
            if (cancel_) break;
            std::printf("  m = %d ...\n", m);
            std::fflush(stdout);
            sparse_.push_back(benchSolve(a_.scene, m, false, 0, tmp_));
            sparse_.back().backend = "default";
        }
        printSolveTable(sparse_);
    }
    /// 2) the condensed form's first LP solves, for comparison.
    void condensedForm() {
        if (a_.condensed.empty()) return;
        std::printf(
            "\n2) Condensed LP (eq. 45, simplex), first %d LP solves per m, for comparison\n",
            a_.condensedIterations);
        for (int m : a_.condensed) {
            if (cancel_) break;
            condensed_.push_back(benchSolve(a_.scene, m, true, a_.condensedIterations, tmp_));
        }
        printSolveTable(condensed_);
    }
    /// 4) each LP backend alone. The same problem on each: lp_method "simplex" would drop the
    /// default torque smoothing, so the interior point's weight is passed on as it is.
    void backendsAlone() {
        if (a_.backends.empty() || cancel_) return;
        const double rateWeight = scenarioFromJson(doc_).scenario.solver.torqueRateWeight;
        std::printf("\n4) LP backends alone (solver.lp_method), whole ILP per m, the same "
                    "torque_rate_weight %g; x (ip) = against section 1\n",
                    rateWeight);
        const std::string weight = formatted("solver.torque_rate_weight=%.17g", rateWeight);
        for (int m : a_.points)
            for (const auto& b : a_.backends) {
                if (cancel_) break;
                std::printf("  m = %d, %s ...\n", m, b.c_str());
                std::fflush(stdout);
                byBackend_.push_back(
                    benchSolve(a_.scene, m, false, 0, tmp_,
                               {"--set", "solver.lp_method=" + b, "--set", weight}));
                byBackend_.back().backend = b;
            }
        printBackendTable(byBackend_, sparse_);
    }
    /// 3) a duration sweep on each number of jobs: its speed-up and whether the results agree.
    Json sweep() {
        Json sweeps = Json::array();
        if (a_.sweepSteps <= 0 || cancel_) return sweeps;
        std::printf("\n3) Sweep of task.duration from 1.6 to 4.0 s in %d steps\n", a_.sweepSteps);
        SweepSpec spec;
        spec.parameter = "task.duration";
        spec.from = 1.6, spec.to = 4.0, spec.steps = a_.sweepSteps;
        std::vector<SweepResult> runs;
        const int first = a_.jobs.front();
        for (int jobs : a_.jobs) {
            spec.jobs = jobs;
            runs.push_back(runSweep(doc_, spec, {}, &cancel_));
            const SweepResult& r = runs.back();
            double maxDiff = 0.0;
            for (size_t k = 0; k < r.points.size(); ++k)
                maxDiff = std::max(
                    maxDiff, std::fabs(r.points[k].loadMass - runs.front().points[k].loadMass));
            int converged = 0;
            for (const auto& p : r.points) converged += p.ran && p.status == IlpStatus::Converged;
            const double speedup = runs.front().seconds / r.seconds;
            std::printf("  %d job(s): %8.3f s   speed-up %.2fx against %d job(s)   %d/%zu "
                        "converged   max |m_L - m_L(%d job)| = %.3g kg\n",
                        jobs, r.seconds, speedup, first, converged, r.points.size(), first,
                        maxDiff);
            sweeps.push_back({{"jobs", jobs},
                              {"seconds", r.seconds},
                              {"speedup", speedup},
                              {"converged", converged},
                              {"max_load_difference_kg", maxDiff}});
        }
        return sweeps;
    }
    /// 5) --profile: where a solve's time goes at each m, one child 'solve --profile' each,
    /// side by side; "process (rest)" is the child's wall time less the phases it recorded.
    void profiles() {
        std::printf("\n5) Profile of a whole solve per m (seconds, share of the process's wall "
                    "time), one child process each\n");
        std::vector<SolveFigures> runs;
        for (int m : a_.points) {
            if (cancel_) break;
            runs.push_back(benchSolve(a_.scene, m, false, 0, tmp_, {"--profile"}));
        }
        std::vector<Json> phases;
        for (const auto& f : runs) phases.push_back(f.profile);
        std::printf("  %-26s", "phase");
        for (const auto& f : runs) std::printf("  %9s m = %-5d", "", f.m);
        std::printf("\n");
        auto row = [&](const std::string& name, auto secondsOf) {
            std::printf("  %-26s", name.c_str());
            for (size_t k = 0; k < runs.size(); ++k) {
                const double s = secondsOf(k), wall = runs[k].child.wallSeconds;
                std::printf("  %9.4f s %5.1f %%", s, wall > 0 ? 100 * s / wall : 0.0);
            }
            std::printf("\n");
        };
        for (int p = 0; p < static_cast<int>(ProfilePhase::Count); ++p) {
            const std::string name = profilePhaseName(static_cast<ProfilePhase>(p));
            row(name, [&](size_t k) {
                return phases[k].is_object() && phases[k].contains(name)
                           ? phases[k][name].value("seconds", 0.0)
                           : 0.0;
            });
        }
        auto recorded = [&](size_t k) {
            double s = 0.0;
            if (phases[k].is_object())
                for (const auto& [name, v] : phases[k].items()) s += v.value("seconds", 0.0);
            return s;
        };
        row("process (rest)", [&](size_t k) { return runs[k].child.wallSeconds - recorded(k); });
        row("process (wall)", [&](size_t k) { return runs[k].child.wallSeconds; });
        std::printf("  %-26s", "LP solves, fallbacks");
        for (const auto& f : runs) std::printf("  %10d, %-9d", f.lps, f.fallbacks);
        std::printf("\n");
        for (size_t k = 0; k < runs.size(); ++k)
            profiles_.push_back({{"m", runs[k].m},
                                 {"phases", phases[k]},
                                 {"process_seconds", runs[k].child.wallSeconds},
                                 {"lp_solves", runs[k].lps},
                                 {"lp_fallbacks", runs[k].fallbacks}});
        std::fflush(stdout);
    }
    /// 6) the refinement's cost end to end: the scene's first m solved as whole processes with
    /// solver.refine none and ipopt in turn, --refine-runs times each; medians and their ratio
    /// from the same run (the machines are shared).
    Json refinement() {
        if (a_.refineRuns <= 0 || cancel_) return nullptr;
        const int m = a_.points.front();
        std::printf("\n6) The refinement (solver.refine), m = %d: whole processes, %d runs each, "
                    "alternating\n",
                    m, a_.refineRuns);
        std::vector<double> wall[2], solve[2];
        SolveFigures last[2];
        for (int k = 0; k < a_.refineRuns && !cancel_; ++k)
            for (int on = 0; on < 2; ++on) {
                last[on] = benchSolve(a_.scene, m, false, 0, tmp_,
                                      {"--set", on ? "solver.refine=ipopt" : "solver.refine=none"});
                wall[on].push_back(last[on].child.wallSeconds);
                solve[on].push_back(last[on].solveSeconds);
            }
        auto median = [](std::vector<double> v) {
            if (v.empty()) return 0.0;
            std::sort(v.begin(), v.end());
            return v[v.size() / 2];
        };
        const double w0 = median(wall[0]), w1 = median(wall[1]);
        const double ratio = w0 > 0 ? w1 / w0 : 0.0;
        std::printf("  %-8s  %-11s  %14s  %5s  %12s  %12s\n", "refine", "status", "m_L [kg]", "LPs",
                    "solve [s]", "process [s]");
        for (int on = 0; on < 2; ++on)
            std::printf("  %-8s  %-11s  %14.9f  %5d  %12.4f  %12.4f\n", on ? "ipopt" : "none",
                        last[on].status.c_str(), last[on].mL, last[on].lps, median(solve[on]),
                        median(wall[on]));
        std::printf("  end to end with the refinement: %.2fx the time without (medians)\n", ratio);
        return {{"m", m},
                {"runs", a_.refineRuns},
                {"process_seconds_none", w0},
                {"process_seconds_ipopt", w1},
                {"solve_seconds_none", median(solve[0])},
                {"solve_seconds_ipopt", median(solve[1])},
                {"m_load_none", last[0].mL},
                {"m_load_ipopt", last[1].mL},
                {"ratio", ratio}};
    }

    /// The figures for --json (docs/benchmarks.json).
    Json figures() const {
        Json report;
        report["scene"] = a_.scene;
        report["hardware_threads"] = std::thread::hardware_concurrency();
        report["sparse"] = figuresJson(sparse_);
        report["condensed"] = figuresJson(condensed_);
        report["lp_backends"] = figuresJson(byBackend_);
        if (!profiles_.empty()) report["profile"] = profiles_;
        return report;
    }

private:
    static Json figuresJson(const std::vector<SolveFigures>& v) {
        Json a = Json::array();
        for (const auto& f : v)
            a.push_back({{"m", f.m},
                         {"form", f.form},
                         {"status", f.status},
                         {"m_load", f.mL},
                         {"lp_solves", f.lps},
                         {"rows", f.rows},
                         {"cols", f.cols},
                         {"seconds_per_iteration", f.meanIteration},
                         {"lp_seconds_mean", f.meanLp},
                         {"build_seconds_mean", f.meanBuild},
                         {"solve_seconds", f.solveSeconds},
                         {"process_seconds", f.child.wallSeconds},
                         {"peak_rss_mb", f.child.peakMegabytes},
                         {"lp_fallbacks", f.fallbacks},
                         {"backend", f.backend.empty() ? "default" : f.backend}});
        return a;
    }

    const BenchArgs& a_;
    const Json& doc_;
    const std::atomic<bool>& cancel_;
    const std::string tmp_;
    std::vector<SolveFigures> sparse_, condensed_, byBackend_;
    Json profiles_ = Json::array();
};
} // namespace

int benchCommand(const BenchArgs& args, const std::atomic<bool>& cancel) {
    const std::optional<Json> doc = loadDocument(args.scene);
    if (!doc) return kExitBadInput;
    std::printf("MaxLoad %s bench: %s (%u hardware threads)\n", MAXLOAD_VERSION, args.scene.c_str(),
                std::thread::hardware_concurrency());
    Bench bench(args, *doc, cancel);
    Json report;
    if (args.profile) {
        bench.profiles();
        report = bench.figures();
    } else {
        bench.sparseForm();
        bench.condensedForm();
        bench.backendsAlone();
        const Json refinement = bench.refinement();
        report = bench.figures();
        if (!refinement.is_null()) report["refinement"] = refinement;
        if (Json sweeps = bench.sweep(); !sweeps.empty()) report["sweep"] = sweeps;
    }
    if (!args.json.empty()) {
        try {
            writeOutput(args.json, jsonFileText(report));
        } catch (const std::exception& e) {
            std::cerr << "maxload-cli: " << e.what() << "\n";
            return kExitBadInput;
        }
    }
    return cancel ? kExitNotSolved : kExitOk;
}

} // namespace maxload::cli
