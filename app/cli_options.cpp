#include "cli_options.h"

#include "io/OutputFile.h"
#include "model/Scenario.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace maxload::cli {

void checkOutputPath(const std::string& option, const std::string& path) {
    if (path.empty() || path == "-") return;
    const std::string problem = outputPathProblem(path);
    if (!problem.empty()) throw UsageError(option + " " + path + ": " + problem);
}

namespace {
int g_dataFd = -1; ///< the original standard output, once routeOutputs has moved it
} // namespace

void routeOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
    const std::string* toStdout = nullptr;
    for (const auto& [option, path] : outputs) {
        if (path != "-") continue;
        if (toStdout)
            throw UsageError(*toStdout + " and " + option +
                             " cannot both be standard output ('-')");
        toStdout = &option;
    }
    if (!toStdout || g_dataFd >= 0) return;
    std::fflush(stdout);
    std::cout.flush();
    g_dataFd = ::dup(STDOUT_FILENO);
    if (g_dataFd < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
        throw UsageError(*toStdout + " -: cannot use standard output");
}

void writeOutput(const std::string& path, const std::string& text) {
    std::fflush(stdout); // what was printed before goes first, wherever the output lands
    std::cout.flush();
    if (path != "-") {
        writeOutputFile(path, text);
        return;
    }
    const int fd = g_dataFd >= 0 ? g_dataFd : STDOUT_FILENO;
    for (size_t done = 0; done < text.size();) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw std::runtime_error("cannot write to standard output");
        done += static_cast<size_t>(n);
    }
}

namespace {

double parseNumber(const std::string& flag, const std::string& v) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(d))
        throw UsageError(flag + ": '" + v + "' is not a finite number");
    return d;
}

int parseCount(const std::string& flag, const std::string& v, int lo, int hi) {
    const double d = parseNumber(flag, v);
    if (d != std::floor(d) || d < lo || d > hi)
        throw UsageError(flag + " must be a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi) + ", not '" + v + "'");
    return static_cast<int>(d);
}

std::vector<std::string> split(const std::string& v) {
    std::vector<std::string> parts;
    std::stringstream ss(v);
    std::string part;
    while (std::getline(ss, part, ',')) parts.push_back(part);
    return parts;
}

std::vector<int> parseList(const std::string& flag, const std::string& v, int lo, int hi) {
    std::vector<int> out;
    for (const std::string& part : split(v)) out.push_back(parseCount(flag, part, lo, hi));
    if (out.empty()) throw UsageError(flag + " needs a comma-separated list");
    return out;
}

/// X,Y,Z as a JSON array, each number exactly as read ("5." and "+5" are numbers here).
std::string vectorJson(const std::string& flag, const std::string& v) {
    const std::vector<std::string> parts = split(v);
    if (parts.size() != 3)
        throw UsageError(flag + " needs X,Y,Z (three numbers separated by commas), got '" + v +
                         "'");
    std::string out = "[";
    for (size_t i = 0; i < 3; ++i) {
        char* end = nullptr;
        const double d = std::strtod(parts[i].c_str(), &end);
        if (end == parts[i].c_str() || *end != '\0' || !std::isfinite(d))
            throw UsageError(flag + ": '" + parts[i] + "' is not a finite number");
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", d);
        out += (i > 0 ? "," : "") + std::string(buf);
    }
    return out + "]";
}

std::vector<std::string> parseBackends(const std::string& flag, const std::string& v) {
    if (v == "none") return {};
    std::vector<std::string> out;
    for (const std::string& b : split(v))
        if (b == "interior-point" || b == "clp" || b == "simplex")
            out.push_back(b);
        else
            throw UsageError(flag + ": '" + b +
                             "' is not a backend (interior-point, clp, simplex)");
    return out;
}

/// One command's option table: each option's value goes to its handler as it is read (so
/// that --set and the shorthands apply in the order given), the SCENE is the one positional.
class OptionTable {
public:
    OptionTable() {
        app_.set_help_flag();
        app_.allow_extras(); // unknown options and extra files are named in docs/cli.md's words
        app_.add_flag("-h,--help", help_);
    }
    void value(const std::string& names, std::function<void(const std::string&)> handler) {
        app_.add_option_function<std::string>(names, std::move(handler))
            ->trigger_on_parse()
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    }
    void flag(const std::string& names, bool& on) { app_.add_flag(names, on); }

    /// Parses argv[first..]; false: --help was asked for. `scene` gets the positional.
    bool parse(int argc, const char* const* argv, int first, std::string& scene) {
        std::vector<std::string> args(argv + first, argv + argc);
        std::reverse(args.begin(), args.end()); // CLI11 reads a vector from its back
        try {
            app_.parse(args);
        } catch (const CLI::ArgumentMismatch& e) { // "--json: 1 required TEXT missing"
            const std::string what = e.what();
            throw UsageError(what.substr(0, what.find(':')) + " needs a value");
        } catch (const CLI::ParseError& e) {
            throw UsageError(e.what());
        }
        if (help_) return false;
        for (const std::string& extra : app_.remaining()) {
            if (!extra.empty() && extra[0] == '-')
                throw UsageError("unknown option '" + extra + "'");
            if (!scene.empty())
                throw UsageError("more than one scene file given ('" + scene + "', '" + extra +
                                 "')");
            scene = extra;
        }
        return true;
    }

private:
    CLI::App app_;
    bool help_ = false;
};

/// solve's options, as solve --help and the general --help list them.
const char* const kSolveOptions =
    R"(  --points M            number of intervals m                 (task.points)
  --duration T          motion time T in s                    (task.duration)
  --start X,Y,Z         start point of the tool in m          (task.start)
  --goal X,Y,Z          goal point of the tool in m           (task.goal)
  --set KEY=VALUE       override any scene value by its dotted path, e.g.
                        --set joints.theta1.motor.K1=35 --set task.redundancy.beta.end=2*pi/5
                        (array elements by name or index; VALUE is JSON or a bare word);
                        may be repeated, applied in order with the options above
  --lp condensed|sparse LP form: the paper's condensed eq. (45) (with the euler transcription and
                        no torque smoothing, which it needs) or the sparse form (default)
  --max-iterations N    cap on LP solves                      (solver.max_iterations)
  --csv FILE            write the trajectory, one row per node (see docs/cli.md); FILE - is
                        standard output (the report then goes to standard error)
  --sample-rate HZ      the --csv file at a controller's cycle instead: t, q, qd, qdd and tau
                        of every joint at t = k / HZ (and T) on the transcription's own
                        interpolant, 0.001 to 1e6 Hz
  --format csv|joint-trajectory
                        what the --csv file holds: CSV (default), or a ROS
                        trajectory_msgs/JointTrajectory as YAML (joint_names, points with
                        positions, velocities, accelerations, effort, time_from_start)
  --json FILE           write the summary as JSON; FILE - is standard output
  -q, --quiet           print only the summary
  -v, --verbose         under each LP, its certificate (primal and dual residuals, duality gap,
                        each against the LP's own scale) and the backends it went through
  --check-lps           solve every LP again with COIN-OR Clp and print the largest difference
                        of the objectives (an oracle for the LP solvers; the run is unchanged)
  --threads N           threads for the per-node linearization and the result's simulations,
                        1 to 64 (default 0: one per hardware thread, at most 4); the results
                        do not depend on it
  --profile             after the summary, where the run's time went: each phase's seconds
                        (scene read, linearization, LP rows, the interior point's set-up,
                        factorizations, solves and iterations, certificates, simplex LPs,
                        checks, output); the JSON gets "profile" (docs/benchmarks.md)
  --explain             after the summary, why the load is what it is: the sensitivities of a
                        certified optimum (what +1 % of each motor's K1 and K2, of T, the
                        reserve, ... buys; solver.refine = ipopt certifies it), each motor's
                        utilization (peak of |tau + K2 qd| / K1, time at the plan's limit,
                        verdict) and the constraints the optimum holds with equality, node by
                        node (the JSON always has "utilization" and "active_set", and with
                        --json "sensitivity")
)";

/// solve --help: every option of parseSolve's table.
const std::string kSolveHelp = std::string(R"(Usage: maxload-cli solve SCENE [options]

Runs the Iterative Linear Programming method on the scene file SCENE (maximize m_L under
DC-motor torque-speed limits, joint limits and end-state tolerances), prints one line per LP
solve and a summary, and writes the optimal trajectory and a summary on request (docs/cli.md).

Options:
)") + kSolveOptions + R"(  -h, --help            print this text

Exit status: 0 converged and every constraint met; 2 bad scene or arguments (the message names
the field), or a task that cannot be set up; 3 infeasible, cancelled (Ctrl-C) or not converged;
4 converged, but the result violates a constraint family beyond its tolerance (the verdict
"constraints violated", the JSON's "constraints"). With 3 and 4 the best dynamically
consistent result is still written, marked by "status" in the JSON.
)";

bool parseSolve(int argc, const char* const* argv, SolveArgs& a) {
    OptionTable t;
    auto set = [&](const char* path) {
        return [&a, path](const std::string& v) { a.sets.emplace_back(path, v); };
    };
    t.value("--points", set("task.points"));
    t.value("--duration", set("task.duration"));
    t.value("--max-iterations", set("solver.max_iterations"));
    t.value("--start", [&](const std::string& v) {
        a.sets.emplace_back("task.start", vectorJson("--start", v));
    });
    t.value("--goal", [&](const std::string& v) {
        a.sets.emplace_back("task.goal", vectorJson("--goal", v));
    });
    t.value("--lp", [&](const std::string& v) {
        if (v != "sparse" && v != "condensed")
            throw UsageError("--lp must be 'sparse' or 'condensed', not '" + v + "'");
        a.sets.emplace_back("solver.lp", "\"" + v + "\"");
        if (v == "condensed") { // the paper's eq. (45): euler, and no smoothing (simplex)
            a.sets.emplace_back("solver.transcription", "\"euler\"");
            a.sets.emplace_back("solver.torque_rate_weight", "0");
        }
    });
    t.value("--set", [&](const std::string& kv) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
            throw UsageError("--set needs KEY=VALUE, got '" + kv + "'");
        a.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    });
    t.value("--csv", [&](const std::string& v) { a.csv = v; });
    t.value("--sample-rate", [&](const std::string& v) {
        a.sampleRate = parseNumber("--sample-rate", v);
        if (a.sampleRate < 1e-3 || a.sampleRate > 1e6)
            throw UsageError("--sample-rate must be from 0.001 to 1e6 Hz, not '" + v + "'");
    });
    t.value("--format", [&](const std::string& v) {
        if (v != "csv" && v != "joint-trajectory")
            throw UsageError("--format must be 'csv' or 'joint-trajectory', not '" + v + "'");
        a.jointTrajectory = v == "joint-trajectory";
    });
    t.value("--json", [&](const std::string& v) { a.json = v; });
    t.flag("-q,--quiet", a.quiet);
    t.flag("-v,--verbose", a.verbose);
    t.flag("--check-lps", a.checkLps);
    t.flag("--profile", a.profile);
    t.flag("--explain", a.explain);
    t.value("--threads",
            [&](const std::string& v) { a.threads = parseCount("--threads", v, 0, 64); });
    if (!t.parse(argc, argv, 2, a.scene)) return false;
    if (a.scene.empty()) throw UsageError("solve needs a SCENE file");
    if ((a.sampleRate > 0 || a.jointTrajectory) && a.csv.empty())
        throw UsageError(std::string(a.sampleRate > 0 ? "--sample-rate" : "--format") +
                         " shapes the --csv file: give --csv FILE");
    checkOutputPath("--csv", a.csv);
    checkOutputPath("--json", a.json);
    routeOutputs({{"--csv", a.csv}, {"--json", a.json}});
    return true;
}

/// sweep --help: every option of parseSweep's table.
const char* const kSweepHelp =
    R"(Usage: maxload-cli sweep SCENE --param PATH --from A --to B --steps N [--jobs N] [--csv FILE]
                         [--set KEY=VALUE ...] [--quiet]

One ILP per value of PATH, from A to B inclusive in N evenly spaced steps, each an independent
run on a worker thread. Prints each point as it finishes, then the table in parameter order
and a summary line (docs/cli.md).

Options:
  --param PATH          the scene value to sweep, by its dotted path as for --set
                        (any numeric scene value: task.duration, task.redundancy.beta.end,
                        joints.x_b.body.mass, joints.theta1.motor.K1, ...)
  --from A              the first value
  --to B                the last value
  --steps N             number of values, 1 to 100000 (1: A alone)
  --jobs N              worker threads, 1 to 256 (default: one per hardware thread)
  --set KEY=VALUE       override a scene value at every point, before PATH; may be repeated
  --csv FILE            write the table, one row per value (see docs/cli.md); - is stdout
  -q, --quiet           print only the table and the summary, not each point as it finishes
  -h, --help            print this text

Exit status: 0 every point converged with every constraint met; 2 bad scene, parameter or
arguments (the message names the field); 3 a point did not converge (infeasible, cancelled, not
converged, failed or not run); else 4 a point converged with a constraint family violated.
)";

bool parseSweep(int argc, const char* const* argv, SweepArgs& a) {
    OptionTable t;
    SweepSpec& s = a.spec;
    s.jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    bool haveFrom = false, haveTo = false, haveSteps = false;
    t.value("--param", [&](const std::string& v) { s.parameter = v; });
    t.value("--from",
            [&](const std::string& v) { s.from = parseNumber("--from", v), haveFrom = true; });
    t.value("--to", [&](const std::string& v) { s.to = parseNumber("--to", v), haveTo = true; });
    t.value("--steps", [&](const std::string& v) {
        s.steps = parseCount("--steps", v, 1, 100000), haveSteps = true;
    });
    t.value("--jobs", [&](const std::string& v) { s.jobs = parseCount("--jobs", v, 1, 256); });
    t.value("--set", [&](const std::string& v) { s.overrides.push_back(v); });
    t.value("--csv", [&](const std::string& v) { a.csv = v; });
    t.flag("-q,--quiet", a.quiet);
    if (!t.parse(argc, argv, 2, a.scene)) return false;
    if (a.scene.empty()) throw UsageError("sweep needs a SCENE file");
    if (s.parameter.empty()) throw UsageError("sweep needs --param PATH (e.g. task.duration)");
    if (!haveFrom || !haveTo || !haveSteps)
        throw UsageError("sweep needs --from, --to and --steps");
    checkOutputPath("--csv", a.csv);
    routeOutputs({{"--csv", a.csv}});
    return true;
}

/// bench --help: every option of parseBench's table.
const char* const kBenchHelp =
    R"(Usage: maxload-cli bench SCENE [--points 50,100,200,400,800] [--condensed 50,100|none]
                         [--condensed-iterations 3] [--sweep-steps 25] [--jobs 1,2] [--json FILE]
                         [--lp-backends interior-point,clp,simplex|none] [--refine-runs 5]
       maxload-cli bench SCENE --profile [--points 50,800]

The figures of docs/benchmarks.md. For each m, the whole ILP of the sparse form in a child
process: time per iteration (solve time / LP solves), LP and assembly times, LP size, peak
resident memory; the condensed form's first LP solves beside it; a duration sweep on each job
count, its speed-up and whether the results are identical; the refinement's cost end to end.

Options:
  --points LIST         the m of the sparse form's runs, 2 to 20000 (default 50,100,200,400,800)
  --condensed LIST|none the m of the condensed form's runs, 2 to 400 (default 50,100)
  --condensed-iterations N
                        LP solves of each condensed run, 1 to 1000 (default 3)
  --sweep-steps N       points of the sweep of task.duration from 1.6 to 4.0 s, 0 to 10000
                        (default 25; 0: no sweep)
  --jobs LIST           the sweep's job counts, each 1 to 256 (default 1,2)
  --json FILE           write the figures as JSON; FILE - is standard output
  --lp-backends LIST|none
                        also the whole ILP on each named LP backend alone (interior-point,
                        clp, simplex: solver.lp_method) at each m, with the default path's
                        torque smoothing, beside the default path (default none: lp_solve's
                        simplex is O(m^2) per LP)
  --refine-runs N       whole solves at the first m with solver.refine none and ipopt in
                        turn, 0 to 100 each (default 5; 0: none): their medians and ratio
  --profile             instead of the sections above: where a solve's time goes at each m of
                        --points (default 50,800), one child 'solve --profile' each: every
                        phase's seconds and share, and the process's rest (start, dynamic
                        loading, the JSON, exit)
  -h, --help            print this text

Exit status: 0 done; 2 bad scene or arguments; 3 cancelled (Ctrl-C).
)";

bool parseBench(int argc, const char* const* argv, BenchArgs& a) {
    OptionTable t;
    t.value("--points", [&](const std::string& v) {
        a.points = parseList("--points", v, 2, kMaxPoints), a.pointsGiven = true;
    });
    t.value("--condensed", [&](const std::string& v) {
        a.condensed =
            v == "none" ? std::vector<int>{} : parseList("--condensed", v, 2, kMaxCondensedPoints);
    });
    t.value("--condensed-iterations", [&](const std::string& v) {
        a.condensedIterations = parseCount("--condensed-iterations", v, 1, 1000);
    });
    t.value("--sweep-steps",
            [&](const std::string& v) { a.sweepSteps = parseCount("--sweep-steps", v, 0, 10000); });
    t.value("--jobs", [&](const std::string& v) { a.jobs = parseList("--jobs", v, 1, 256); });
    t.value("--json", [&](const std::string& v) { a.json = v; });
    t.value("--lp-backends",
            [&](const std::string& v) { a.backends = parseBackends("--lp-backends", v); });
    t.value("--refine-runs",
            [&](const std::string& v) { a.refineRuns = parseCount("--refine-runs", v, 0, 100); });
    t.flag("--profile", a.profile);
    if (!t.parse(argc, argv, 2, a.scene)) return false;
    if (a.scene.empty()) throw UsageError("bench needs a SCENE file");
    if (a.profile && !a.pointsGiven) a.points = {50, 800};
    checkOutputPath("--json", a.json);
    routeOutputs({{"--json", a.json}});
    return true;
}
} // namespace

/// import-urdf --help: every option of parseImport's table.
const char* const kImportHelp =
    R"(Usage: maxload-cli import-urdf FILE.urdf -o SCENE.json [--scene TEMPLATE.json]
                               [--base-link LINK] [--tool-link LINK] [--tool-point X,Y,Z]
                               [--lock JOINT=VALUE ...] [--motor JOINT=K1,K2 ...] [--collision]

Writes the robot of a URDF as a scene file for editing (docs/urdf.md): its revolute, continuous
and prismatic joints in the file's order, fixed joints merged, each motor's K1 = <limit effort>
and K2 = effort / velocity. With --scene, the template's task, base, solver and geometry are
kept and its "robot" section takes the URDF; without it, the robot stands on a fixed base with
a starter task (the joints beyond the first three held). What was merged, locked or chosen is
printed.

Options:
  -o, --output FILE     the scene written (- is standard output)
  --scene FILE          a scene with a "robot" section to take everything else from
  --base-link LINK      the link the robot is mounted by (default: the URDF's root)
  --tool-link LINK      the link that carries the tool point (default: the deepest link named
                        as a tool, tcp, flange or ee; else the deepest)
  --tool-point X,Y,Z    the tool point in the tool link's frame, m (default 0,0,0)
  --lock JOINT=VALUE    hold a joint at a value, rad or m (a mimic joint must be); may be
                        repeated
  --motor JOINT=K1,K2   a joint's motor, over the URDF's <limit> (N·m or N, N·m·s/rad or
                        N·s/m); may be repeated
  --collision           the URDF's <collision> shapes as the scene's link bodies: boxes,
                        spheres, cylinders, and meshes as their convex hulls (a mesh not found
                        becomes a capsule along its link, with a note)
  -h, --help            print this text

Exit status: 0 written; 2 a URDF, template or argument that cannot be used (the message names
the element or the field).
)";

bool parseImport(int argc, const char* const* argv, ImportArgs& a) {
    OptionTable t;
    auto named = [](const std::string& flag, const std::string& v) {
        const auto eq = v.find('=');
        if (eq == std::string::npos || eq == 0)
            throw UsageError(flag + " needs JOINT=VALUE, got '" + v + "'");
        return std::pair<std::string, std::string>(v.substr(0, eq), v.substr(eq + 1));
    };
    t.value("-o,--output", [&](const std::string& v) { a.out = v; });
    t.value("--scene", [&](const std::string& v) { a.scene = v; });
    t.value("--base-link", [&](const std::string& v) { a.baseLink = v; });
    t.value("--tool-link", [&](const std::string& v) { a.toolLink = v; });
    t.value("--tool-point", [&](const std::string& v) {
        a.toolPoint.clear();
        for (const std::string& part : split(v))
            a.toolPoint.push_back(parseNumber("--tool-point", part));
        if (a.toolPoint.size() != 3)
            throw UsageError("--tool-point needs X,Y,Z (three numbers separated by commas), got '" +
                             v + "'");
    });
    t.value("--lock", [&](const std::string& v) {
        const auto [joint, value] = named("--lock", v);
        a.locks.emplace_back(joint, parseNumber("--lock " + joint, value));
    });
    t.value("--motor", [&](const std::string& v) {
        const auto [joint, value] = named("--motor", v);
        const std::vector<std::string> k = split(value);
        if (k.size() != 2) throw UsageError("--motor needs JOINT=K1,K2, got '" + v + "'");
        a.motors.push_back({joint,
                            {parseNumber("--motor " + joint + " K1", k[0]),
                             parseNumber("--motor " + joint + " K2", k[1])}});
    });
    t.flag("--collision", a.collision);
    if (!t.parse(argc, argv, 2, a.urdf)) return false;
    if (a.urdf.empty()) throw UsageError("import-urdf needs a URDF file");
    if (a.out.empty()) throw UsageError("import-urdf needs -o SCENE.json");
    checkOutputPath("--output", a.out);
    routeOutputs({{"--output", a.out}});
    return true;
}

/// whatif --help: every option of parseWhatIf's table.
const char* const kWhatIfHelp =
    R"(Usage: maxload-cli whatif SCENE --set KEY=VALUE [--set KEY=VALUE ...] [--cold]
                          [--json FILE] [--threads N]

Solves SCENE with the refinement (solver.refine = ipopt, so that the optimum is certified and
its multipliers price the parameters), then the scene with the change (every --set together),
warm from that optimum, and prints the new load beside the first-order prediction of the
sensitivities (solve --explain lists them). With --cold the changed scene is solved from its
initial trajectory too, and both LP counts are printed.

Options:
  --set KEY=VALUE       the change: a scene value by its dotted path, e.g.
                        --set joints.theta1.motor.K1=36; may be repeated
  --cold                also solve the changed scene cold and compare
  --json FILE           the figures as JSON (- is standard output)
  --threads N           the solves' inner threads, 1 to 64 (default 0: automatic)
  -h, --help            print this text

Exit status: 0 both solves converged; 2 a bad scene, change or argument; 3 a solve did not
converge.
)";

bool parseWhatIf(int argc, const char* const* argv, WhatIfArgs& a) {
    OptionTable t;
    t.value("--set", [&](const std::string& kv) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0)
            throw UsageError("--set needs KEY=VALUE, got '" + kv + "'");
        a.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    });
    t.flag("--cold", a.cold);
    t.value("--json", [&](const std::string& v) { a.json = v; });
    t.value("--threads",
            [&](const std::string& v) { a.threads = parseCount("--threads", v, 0, 64); });
    if (!t.parse(argc, argv, 2, a.scene)) return false;
    if (a.scene.empty()) throw UsageError("whatif needs a SCENE file");
    if (a.sets.empty()) throw UsageError("whatif needs a change: --set KEY=VALUE");
    checkOutputPath("--json", a.json);
    routeOutputs({{"--json", a.json}});
    return true;
}

const char* solveOptionsHelp() {
    return kSolveOptions;
}

CommandLine parseCommandLine(int argc, const char* const* argv) {
    using Command = CommandLine::Command;
    CommandLine c;
    if (argc < 2) throw UsageError("missing command");
    const std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") return c;
    if (cmd == "--version") {
        c.command = Command::Version;
        return c;
    }
    bool parsed = false;
    const char* help = nullptr; // the command's own, for its --help
    if (cmd == "solve")
        parsed = parseSolve(argc, argv, c.solve), c.command = Command::Solve,
        help = kSolveHelp.c_str();
    else if (cmd == "sweep")
        parsed = parseSweep(argc, argv, c.sweep), c.command = Command::Sweep, help = kSweepHelp;
    else if (cmd == "bench")
        parsed = parseBench(argc, argv, c.bench), c.command = Command::Bench, help = kBenchHelp;
    else if (cmd == "import-urdf")
        parsed = parseImport(argc, argv, c.importUrdf), c.command = Command::ImportUrdf,
        help = kImportHelp;
    else if (cmd == "whatif")
        parsed = parseWhatIf(argc, argv, c.whatIf), c.command = Command::WhatIf, help = kWhatIfHelp;
    else
        throw UsageError("unknown command '" + cmd +
                         "' (solve, sweep, bench, whatif or import-urdf)");
    if (!parsed) c.command = Command::Help, c.help = help;
    return c;
}

} // namespace maxload::cli
