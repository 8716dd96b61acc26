// maxload-cli: the headless face of the engine, for batch studies and tests.
//   maxload-cli solve SCENE [options]      see --help
// Exit codes: 0 converged; 2 bad scene or arguments; 3 infeasible, cancelled or not converged
// (the best dynamically consistent result is still written, marked).

#include "cli_batch.h"
#include "ilp/IlpSolver.h"
#include "io/Export.h"
#include "io/ResultReport.h"
#include "kinematics/Kinematics.h"
#include "scene/SceneLoader.h"

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

using namespace maxload;

namespace {

using cli::kExitBadInput;
using cli::kExitNotSolved;
using cli::kExitOk;
using cli::usageError;

std::atomic<bool> g_cancel{false};
extern "C" void onSignal(int) {
    g_cancel.store(true);
}

const char* kHelp =
    R"(maxload-cli: the heaviest load a mobile manipulator can carry between two points.

Usage:
  maxload-cli solve SCENE [options]
  maxload-cli sweep SCENE --param PATH --from A --to B --steps N [--jobs N] [--csv FILE]
                    [--set KEY=VALUE ...] [--quiet]
  maxload-cli bench SCENE [--points 50,100,200,400,800] [--condensed 50,100|none]
                    [--condensed-iterations 3] [--sweep-steps 25] [--jobs 1,2] [--json FILE]
                    [--lp-backends interior-point,clp,simplex|none]
  maxload-cli --help | --version

Runs the Iterative Linear Programming method (maximize m_L under DC-motor torque-speed limits,
joint limits and end-state tolerances) on a scene file, prints one line per LP solve and a
summary, and writes the optimal trajectory and a summary on request.

Options:
  --points M            number of intervals m                 (task.points)
  --duration T          motion time T in s                    (task.duration)
  --start X,Y,Z         start point of the tool in m          (task.start)
  --goal X,Y,Z          goal point of the tool in m           (task.goal)
  --set KEY=VALUE       override any scene value by its dotted path, e.g.
                        --set joints.theta1.motor.K1=35 --set task.redundancy.beta.end=2*pi/5
                        (array elements by name or index; VALUE is JSON or a bare word)
  --lp condensed|sparse LP form: the paper's condensed eq. (45) (with the euler transcription and
                        no torque smoothing, which it needs) or the sparse form (default)
  --max-iterations N    cap on LP solves                      (solver.max_iterations)
  --csv FILE            write the trajectory, one row per node (see docs/cli.md)
  --json FILE           write the summary as JSON
  --quiet               print only the summary
  --verbose             under each LP, its certificate (primal and dual residuals, duality gap,
                        each against the LP's own scale) and the backends it went through
  --check-lps           solve every LP again with COIN-OR Clp and print the largest difference
                        of the objectives (an oracle for the LP solvers; the run is unchanged)

sweep: one ILP per value of PATH (any numeric scene value: task.duration,
  task.redundancy.beta.end, base.mass, joints.theta1.motor.K1, ...), from A to B inclusive
  in N evenly spaced steps, on --jobs worker threads (default: one per hardware thread).
  Prints each point as it finishes, then the table; --csv writes it (docs/cli.md).

bench: the figures of docs/benchmarks.md. For each m, the whole ILP of the sparse form in a
  child process: time per iteration (solve time / LP solves), LP and assembly times, LP size,
  peak resident memory; the condensed form's first LP solves beside it; a 25-point duration
  sweep with 1 and 2 jobs, its speed-up and whether the results are identical.
  --lp-backends (default none) also runs the whole ILP on each named LP backend alone
  (solver.lp_method) at each m, with the default path's torque smoothing, per LP and per run
  beside the default path.

Exit status: 0 converged (sweep: every point); 2 bad scene or arguments (the message names
the field); 3 infeasible, cancelled (Ctrl-C) or not converged: the best dynamically
consistent result is still written, marked by "status" in the JSON.
)";

struct Args {
    std::string scene;
    std::vector<std::pair<std::string, std::string>> sets; // dotted path, value
    std::string csv, json;
    bool quiet = false;
    bool verbose = false;
    bool checkLps = false;
};

std::string vectorJson(const std::string& flag, const std::string& v) {
    std::stringstream ss(v);
    std::string part;
    std::vector<std::string> parts;
    while (std::getline(ss, part, ',')) parts.push_back(part);
    if (parts.size() != 3)
        usageError(flag + " needs X,Y,Z (three numbers separated by commas), got '" + v + "'");
    std::string out = "[";
    for (size_t i = 0; i < 3; ++i) {
        char* end = nullptr;
        const double d = std::strtod(parts[i].c_str(), &end);
        if (end == parts[i].c_str() || *end != '\0' || !std::isfinite(d))
            usageError(flag + ": '" + parts[i] + "' is not a finite number");
        // the number as read ("5." and "+5" are numbers here, not JSON), exactly
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", d);
        if (i > 0) out += ',';
        out += buf;
    }
    return out + "]";
}

Args parseArgs(int argc, char** argv) {
    Args a;
    if (argc < 2) usageError("missing command");
    const std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        std::cout << kHelp;
        std::exit(kExitOk);
    }
    if (cmd == "--version") {
        std::cout << "maxload-cli " << MAXLOAD_VERSION << "\n";
        std::exit(kExitOk);
    }
    if (cmd != "solve") usageError("unknown command '" + cmd + "' (solve, sweep or bench)");
    for (int i = 2; i < argc; ++i) {
        const std::string opt = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usageError(opt + " needs a value");
            return argv[++i];
        };
        if (opt == "--help" || opt == "-h") {
            std::cout << kHelp;
            std::exit(kExitOk);
        } else if (opt == "--points")
            a.sets.emplace_back("task.points", value());
        else if (opt == "--duration")
            a.sets.emplace_back("task.duration", value());
        else if (opt == "--start")
            a.sets.emplace_back("task.start", vectorJson(opt, value()));
        else if (opt == "--goal")
            a.sets.emplace_back("task.goal", vectorJson(opt, value()));
        else if (opt == "--max-iterations")
            a.sets.emplace_back("solver.max_iterations", value());
        else if (opt == "--lp") {
            const std::string v = value();
            if (v != "sparse" && v != "condensed")
                usageError("--lp must be 'sparse' or 'condensed', not '" + v + "'");
            a.sets.emplace_back("solver.lp", "\"" + v + "\"");
            if (v == "condensed") { // the paper's eq. (45): euler, and no smoothing (simplex)
                a.sets.emplace_back("solver.transcription", "\"euler\"");
                a.sets.emplace_back("solver.torque_rate_weight", "0");
            }
        } else if (opt == "--set") {
            const std::string kv = value();
            const auto eq = kv.find('=');
            if (eq == std::string::npos || eq == 0)
                usageError("--set needs KEY=VALUE, got '" + kv + "'");
            a.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
        } else if (opt == "--csv")
            a.csv = value();
        else if (opt == "--json")
            a.json = value();
        else if (opt == "--quiet" || opt == "-q")
            a.quiet = true;
        else if (opt == "--check-lps")
            a.checkLps = true;
        else if (opt == "--verbose" || opt == "-v")
            a.verbose = true;
        else if (!opt.empty() && opt[0] == '-')
            usageError("unknown option '" + opt + "'");
        else if (a.scene.empty())
            a.scene = opt;
        else
            usageError("more than one scene file given ('" + a.scene + "', '" + opt + "')");
    }
    if (a.scene.empty()) usageError("solve needs a SCENE file");
    cli::checkOutputPath("--csv", a.csv);
    cli::checkOutputPath("--json", a.json);
    return a;
}

void printIteration(const IterationReport& it) {
    std::printf(
        "%5d  %-6s  %10.6f  %-8s  %8.4g  %9.2e  %9.3g  %9.2e  %5d x %-5d  %7.3f  %s (%lld)\n",
        it.index, ilpPhaseName(it.phase), it.loadMass,
        it.lpStatus != LpStatus::Optimal ? lpStatusName(it.lpStatus)
                                         : (it.accepted ? "accepted" : "rejected"),
        it.radius, it.endError, it.stateChange, it.defect, it.lpRows, it.lpCols, it.lpSeconds,
        it.lpMethod.c_str(), it.lpIterations);
    std::fflush(stdout);
}

/// --verbose: the LP's certificate and fallbacks under its line.
void printCertificate(const IterationReport& it) {
    for (size_t k = 0; k + 1 < it.lpAttempts.size(); ++k) {
        const LpAttempt& a = it.lpAttempts[k];
        std::printf("%5s  %s%s: %s", "", lpMethodName(a.method), a.slacks ? " (slacks)" : "",
                    lpStatusName(a.status));
        if (a.certificate.computed) std::printf(", %s", a.certificate.describe().c_str());
        std::printf("; then\n");
    }
    std::printf("%5s  certificate: %s", "", it.lpCertificate.describe().c_str());
    if (it.oracleStatus)
        std::printf("; Clp: %s %.9g (LP %.9g)", lpStatusName(*it.oracleStatus), it.oracleObjective,
                    it.lpObjective);
    std::printf("\n");
}

/// Exit 3 without a result: the JSON (if asked for) says so; there is no trajectory for a CSV.
int writeFailure(const Args& args, const Scenario& sc, const std::string& message) {
    try {
        if (!args.json.empty())
            writeFileAtomically(args.json, jsonFileText(failureSummaryJson(sc, message)));
    } catch (const std::exception& e) {
        std::cerr << "maxload-cli: " << e.what() << "\n";
    }
    return kExitNotSolved;
}

} // namespace

int main(int argc, char** argv) {
    if (argc >= 2 && (std::strcmp(argv[1], "sweep") == 0 || std::strcmp(argv[1], "bench") == 0)) {
        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        for (int i = 2; i < argc; ++i)
            if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
                std::cout << kHelp;
                return kExitOk;
            }
        return std::strcmp(argv[1], "sweep") == 0 ? cli::sweepCommand(argc, argv, g_cancel)
                                                  : cli::benchCommand(argc, argv, g_cancel);
    }
    const Args args = parseArgs(argc, argv);
    LoadedScenario loaded;
    try {
        Json doc = readSceneFile(args.scene);
        for (const auto& [path, value] : args.sets) applyOverride(doc, path, value);
        loaded = scenarioFromJson(doc);
    } catch (const ScenarioError& e) {
        std::cerr << "maxload-cli: " << args.scene << ": invalid scene\n";
        for (const auto& is : e.issues()) std::cerr << "  error: " << is.text() << "\n";
        return kExitBadInput;
    }
    for (const auto& w : loaded.warnings) std::cerr << "  warning: " << w.text() << "\n";
    loaded.scenario.solver.checkLps = args.checkLps;
    const Scenario& sc = loaded.scenario;

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);

    std::printf("MaxLoad %s: %s\n", MAXLOAD_VERSION, sc.name.c_str());
    std::printf("  %s\n", scenarioSetup(sc).c_str());
    std::fflush(stdout); // the set-up takes seconds at large m: show the header now
    IlpResult r;
    try {
        IlpSolver solver(sc);
        bool headerShown = false;
        r = solver.solve(
            [&](const IterationReport& it) {
                if (args.quiet) return;
                if (!headerShown) {
                    std::printf("%5s  %-6s  %10s  %-8s  %8s  %9s  %9s  %9s  %13s  %7s  %s\n", "LP",
                                "phase", "m_L [kg]", "step", "radius", "end err", "dX max",
                                "defect", "rows x cols", "LP [s]", "solver (iterations)");
                    headerShown = true;
                }
                printIteration(it);
                if (args.verbose) printCertificate(it);
            },
            &g_cancel);
    } catch (const ScenarioError& e) {
        std::cerr << "maxload-cli: " << args.scene << ": the task cannot be set up\n";
        for (const auto& is : e.issues()) std::cerr << "  error: " << is.text() << "\n";
        return kExitBadInput;
    } catch (const std::exception& e) { // e.g. out of memory: report, never abort
        std::cerr << "maxload-cli: the solve failed: " << e.what() << "\n";
        return writeFailure(args, sc, std::string("the solve failed: ") + e.what());
    }

    const ResultReport report = makeResultReport(sc, r);
    std::fputs(reportText(report).c_str(), stdout);

    try {
        if (!args.csv.empty()) {
            std::ostringstream os;
            writeTrajectoryCsv(os, sc, r.optimal);
            writeFileAtomically(args.csv, os.str());
        }
        if (!args.json.empty()) writeFileAtomically(args.json, jsonFileText(report.json));
    } catch (const std::exception& e) {
        std::cerr << "maxload-cli: " << e.what() << "\n";
        return kExitBadInput;
    }
    return r.status == IlpStatus::Converged ? kExitOk : kExitNotSolved;
}
