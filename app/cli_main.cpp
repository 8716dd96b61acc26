// maxload-cli: the headless face of the engine, for batch studies and tests.
//   maxload-cli solve SCENE [options]      see --help, and solve --help (sweep, bench alike)
// Exit codes: 0 converged (and every constraint met); 2 bad scene or arguments; 3 infeasible,
// cancelled or not converged; 4 converged, but the result violates a constraint family beyond
// its tolerance (solve; the best dynamically consistent result is still written, marked).

#include "cli_batch.h"
#include "cli_options.h"
#include "ilp/IlpSolver.h"
#include "kinematics/Kinematics.h"
#include "report/Export.h"
#include "report/ResultReport.h"
#include "scene/SceneLoader.h"
#include "support/Profile.h"

#include <algorithm>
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
using cli::kExitViolated;
using cli::SolveArgs;
using cli::writeOutput;

std::atomic<bool> g_cancel{false};
extern "C" void onSignal(int) {
    g_cancel.store(true);
}

/// maxload-cli --help: the commands, solve's options (cli_options.cpp, as solve --help lists
/// them), what sweep and bench do, the exit statuses.
std::string generalHelp() {
    return std::string(
               R"(maxload-cli: the heaviest load a mobile manipulator can carry between two points.

Usage:
  maxload-cli solve SCENE [options]
  maxload-cli sweep SCENE --param PATH --from A --to B --steps N [--jobs N] [--csv FILE]
                    [--set KEY=VALUE ...] [--quiet]
  maxload-cli bench SCENE [--points 50,100,200,400,800] [--condensed 50,100|none]
                    [--condensed-iterations 3] [--sweep-steps 25] [--jobs 1,2] [--json FILE]
                    [--lp-backends interior-point,clp,simplex|none] [--refine-runs 5]
  maxload-cli bench SCENE --profile [--points 50,800]
  maxload-cli whatif SCENE --set KEY=VALUE [--set KEY=VALUE ...] [--cold] [--json FILE]
  maxload-cli import-urdf FILE.urdf -o SCENE.json [--scene TEMPLATE.json] [--tool-link LINK]
                    [--base-link LINK] [--tool-point X,Y,Z] [--lock JOINT=VALUE ...]
                    [--motor JOINT=K1,K2 ...] [--collision]
  maxload-cli solve|sweep|bench|whatif|import-urdf --help    (that command's own options)
  maxload-cli --help | --version

Runs the Iterative Linear Programming method (maximize m_L under DC-motor torque-speed limits,
joint limits and end-state tolerances) on a scene file, prints one line per LP solve and a
summary, and writes the optimal trajectory and a summary on request.

Options (solve):
)") + cli::solveOptionsHelp() +
           R"(
import-urdf: a URDF's robot (revolute, continuous and prismatic joints; fixed ones merged) as
  a scene file for editing, with a starter task or the task of a template scene (docs/urdf.md).
  A scene may also name its robot by URDF in its "robot" section.

sweep: one ILP per value of PATH (any numeric scene value: task.duration,
  task.redundancy.beta.end, joints.x_b.body.mass, joints.theta1.motor.K1, ...), from A to B
  inclusive in N evenly spaced steps, on --jobs worker threads (default: one per hardware
  thread). Prints each point as it finishes, then the table; --csv writes it (docs/cli.md).

bench: the figures of docs/benchmarks.md. For each m, the whole ILP of the sparse form in a
  child process: time per iteration (solve time / LP solves), LP and assembly times, LP size,
  peak resident memory; the condensed form's first LP solves beside it; a 25-point duration
  sweep with 1 and 2 jobs, its speed-up and whether the results are identical.
  --lp-backends (default none) also runs the whole ILP on each named LP backend alone
  (solver.lp_method) at each m, with the default path's torque smoothing, per LP and per run
  beside the default path. --refine-runs N (default 5) times whole solves with and without the
  refinement (solver.refine). --profile instead: where a solve's time goes at each m, phase by
  phase (docs/benchmarks.md).

whatif: SCENE solved with the refinement (a certified optimum), then again with the change of
  every --set, warm from that optimum; prints the new load beside the first-order prediction
  of the sensitivities; --cold solves the changed scene from scratch too (docs/cli.md).

Exit status: 0 converged (sweep: every point); 2 bad scene or arguments (the message names
the field); 3 infeasible, cancelled (Ctrl-C) or not converged: the best dynamically
consistent result is still written, marked by "status" in the JSON; 4 converged (sweep: every
point), but a result violates a constraint family beyond its tolerance ("constraints
violated").
)";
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

/// `message` without its leading "`backend`: " (the line names the backend already).
std::string withoutPrefix(const std::string& message, const std::string& backend) {
    const std::string prefix = backend + ": ";
    return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

/// --verbose: the LP's certificate and fallbacks under its line.
void printCertificate(const IterationReport& it) {
    for (size_t k = 0; k + 1 < it.lpAttempts.size(); ++k) {
        const LpAttempt& a = it.lpAttempts[k];
        std::printf("%5s  %s%s: %s", "", lpMethodName(a.method), a.slacks ? " (slacks)" : "",
                    lpStatusName(a.status));
        if (a.certificate.computed)
            std::printf(", %s", a.certificate.describe().c_str());
        else if (!a.message.empty())
            std::printf(" (%s)", withoutPrefix(a.message, lpMethodName(a.method)).c_str());
        std::printf("; then\n");
    }
    std::printf("%5s  certificate: %s", "", it.lpCertificate.describe().c_str());
    if (it.oracleStatus)
        std::printf("; Clp: %s %.9g (LP %.9g)", lpStatusName(*it.oracleStatus), it.oracleObjective,
                    it.lpObjective);
    if (oracleWithoutVerdict(it) && it.oracleCertificate.computed)
        std::printf(", Clp's %s", it.oracleCertificate.describe().c_str());
    std::printf("\n");
}

/// --profile: each phase's seconds and share of the recorded time, the largest first.
void printProfile(const PhaseProfile& p) {
    std::vector<int> order;
    for (int k = 0; k < static_cast<int>(ProfilePhase::Count); ++k) order.push_back(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return p.seconds[size_t(a)] > p.seconds[size_t(b)]; });
    const double total = p.total();
    std::printf("profile (%.4f s recorded; each phase exclusive of those inside it):\n", total);
    for (int k : order)
        if (p.entries[size_t(k)] > 0 || p.seconds[size_t(k)] > 0)
            std::printf("  %-26s %9.4f s  %5.1f %%  %8ld entries\n",
                        profilePhaseName(static_cast<ProfilePhase>(k)), p.seconds[size_t(k)],
                        total > 0 ? 100 * p.seconds[size_t(k)] / total : 0.0, p.entries[size_t(k)]);
}

/// --profile in the JSON: {phase name: {"seconds", "entries"}}.
Json profileJson(const PhaseProfile& p) {
    Json j = Json::object();
    for (int k = 0; k < static_cast<int>(ProfilePhase::Count); ++k)
        j[profilePhaseName(static_cast<ProfilePhase>(k))] = {{"seconds", p.seconds[size_t(k)]},
                                                             {"entries", p.entries[size_t(k)]}};
    return j;
}

/// Exit 3 without a result: the JSON (if asked for) says so; there is no trajectory for a CSV.
int writeFailure(const SolveArgs& args, const Scenario& sc, const std::string& message) {
    try {
        if (!args.json.empty())
            writeOutput(args.json, jsonFileText(failureSummaryJson(sc, message)));
    } catch (const std::exception& e) {
        std::cerr << "maxload-cli: " << e.what() << "\n";
    }
    return kExitNotSolved;
}

/// The exit status of a solve's result: 0 converged with every constraint family within its
/// tolerance (the report's "constraints met"), 4 converged but a family's check failed, 3 not
/// converged (infeasible, cancelled, not converged, failed).
int exitCodeFor(const IlpResult& r) {
    if (r.status != IlpStatus::Converged) return kExitNotSolved;
    for (const FamilyCheck& c : r.constraints)
        if (!c.passed) return kExitViolated;
    return kExitOk;
}

/// maxload-cli solve: the scene loaded with the overrides, the ILP with its per-LP table, the
/// report, the files.
int solveCommand(const SolveArgs& args) {
    PhaseProfile profile;
    std::optional<ProfileRecording> recording; // --profile: this thread's phases into `profile`
    if (args.profile) recording.emplace(profile);
    LoadedScenario loaded;
    SceneDocument sd; // as solved: the sensitivities change it a parameter at a time
    try {
        ScopedPhase phase(ProfilePhase::SceneRead);
        // a --set applies to the scene as written where its path is there (robot.*, the
        // scene's own joints: a rail's body before the robot's base link joins it), else to
        // the expanded scene, where the URDF's joints are joints.NAME
        Json doc = readSceneFile(args.scene);
        std::vector<bool> before(args.sets.size(), false);
        const bool urdf = doc.is_object() && doc.contains("robot");
        for (size_t k = 0; k < args.sets.size(); ++k) {
            std::string deepest;
            before[k] = !urdf || pathProblem(doc, args.sets[k].first, deepest).empty();
            if (before[k]) applyOverride(doc, args.sets[k].first, args.sets[k].second);
        }
        sd = expandRobot(doc, sceneDirectory(args.scene));
        for (size_t k = 0; k < args.sets.size(); ++k)
            if (!before[k]) applyOverride(sd.doc, args.sets[k].first, args.sets[k].second);
        loaded = scenarioFromDocument(sd);
    } catch (const ScenarioError& e) {
        std::cerr << "maxload-cli: " << args.scene << ": invalid scene\n";
        for (const auto& is : e.issues()) std::cerr << "  error: " << is.text() << "\n";
        return kExitBadInput;
    }
    for (const auto& w : loaded.warnings) std::cerr << "  warning: " << w.text() << "\n";
    loaded.scenario.solver.checkLps = args.checkLps;
    loaded.scenario.solver.threads = args.threads;
    const Scenario& sc = loaded.scenario;
    if (args.sampleRate > 0) { // before the solve: no result is lost to a file too long
        Trajectory probe;
        probe.duration = sc.task.duration, probe.points = sc.task.points;
        if (controllerSampleCount(probe, args.sampleRate) > kMaxControllerSamples) {
            std::cerr << "maxload-cli: --sample-rate " << args.sampleRate
                      << " over T = " << sc.task.duration << " s gives more than "
                      << kMaxControllerSamples << " rows\n";
            return kExitBadInput;
        }
    }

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

    std::optional<ScopedPhase> output(ProfilePhase::Output);
    ResultReport report = makeResultReport(sc, r);
    std::fputs(reportText(report).c_str(), stdout);
    // the sensitivities re-evaluate the rows a parameter at a time: for --explain and the JSON
    std::optional<SensitivityReport> sens;
    if ((args.explain || !args.json.empty()) && !g_cancel.load())
        sens = sensitivities(sd, sc, r, &g_cancel);
    if (sens) report.json["sensitivity"] = sensitivityJson(sd.doc, *sens);
    if (args.explain)
        std::fputs(reportText(makeExplanationReport(sc, r, sens ? &*sens : nullptr)).c_str(),
                   stdout);

    try {
        if (!args.csv.empty()) {
            std::ostringstream os;
            if (args.sampleRate > 0 || args.jointTrajectory) {
                const ControllerSamples s = controllerSamples(sc, r.optimal, args.sampleRate);
                if (args.jointTrajectory)
                    writeJointTrajectoryYaml(os, sc, s);
                else
                    writeControllerCsv(os, sc, s);
            } else {
                writeTrajectoryCsv(os, sc, r.optimal);
            }
            writeOutput(args.csv, os.str());
        }
        output.reset();
        if (args.profile) { // (the JSON's own writing falls outside: the process's rest)
            recording.reset();
            printProfile(profile);
            report.json["profile"] = profileJson(profile);
        }
        if (!args.json.empty()) writeOutput(args.json, jsonFileText(report.json));
    } catch (const std::exception& e) {
        std::cerr << "maxload-cli: " << e.what() << "\n";
        return kExitBadInput;
    }
    return exitCodeFor(r);
}

/// A usage error as docs/cli.md prints it.
int usageError(const std::string& message) {
    std::cerr << "maxload-cli: " << message << "\nTry 'maxload-cli --help'.\n";
    return kExitBadInput;
}
} // namespace

int main(int argc, char** argv) {
    cli::CommandLine line;
    try {
        line = cli::parseCommandLine(argc, argv);
    } catch (const cli::UsageError& e) {
        return usageError(e.what());
    }
    using Command = cli::CommandLine::Command;
    switch (line.command) {
    case Command::Help:
        std::cout << (line.help ? std::string(line.help) : generalHelp());
        return kExitOk;
    case Command::Version:
        std::cout << "maxload-cli " << MAXLOAD_VERSION << "\n";
        return kExitOk;
    case Command::Solve:
        break;
    case Command::ImportUrdf:
        return cli::importUrdfCommand(line.importUrdf);
    case Command::WhatIf:
        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        return cli::whatIfCommand(line.whatIf, g_cancel);
    case Command::Sweep:
    case Command::Bench:
        std::signal(SIGINT, onSignal);
        std::signal(SIGTERM, onSignal);
        return line.command == Command::Sweep ? cli::sweepCommand(line.sweep, g_cancel)
                                              : cli::benchCommand(line.bench, g_cancel);
    }
    return solveCommand(line.solve);
}
