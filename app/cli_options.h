#pragma once
// maxload-cli's command line: one table of options per command (CLI11), read into plain
// structs. Nothing here exits: a bad command line throws UsageError, whose message is one of
// docs/cli.md's ("Usage errors"), and main prints it and exits with status 2.

#include "sweep/ParameterSweep.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace maxload::cli {

/// Exit status of every command: converged (solve: and every constraint family met); bad scene
/// or arguments; infeasible, cancelled or not converged; solve: converged, but the result
/// violates a constraint family beyond its tolerance (IlpResult::constraints).
constexpr int kExitOk = 0, kExitBadInput = 2, kExitNotSolved = 3, kExitViolated = 4;

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Before any work: an output file given with `option` must be writable where it is named (its
/// folder exists, it is not a folder itself, a file can be created there, a device can be
/// written); else a UsageError, so that no computed result is lost to a bad path. "-" is
/// standard output.
void checkOutputPath(const std::string& option, const std::string& path);

/// "-" as an output (option, path): the file goes to standard output, and everything the
/// command prints for a person goes to standard error instead, so that a pipe gets the file
/// alone. At most one output may be "-" (else a UsageError). Call after parsing, before any
/// output.
void routeOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

/// An output file's text: "-" to standard output (as routeOutputs set it), any other path by
/// writeOutputFile (io/OutputFile.h: atomic for a regular file, through symbolic links, in place
/// for a device). Throws std::runtime_error.
void writeOutput(const std::string& path, const std::string& text);

struct SolveArgs {
    std::string scene;
    std::vector<std::pair<std::string, std::string>> sets; ///< dotted path, value, in order
    std::string csv, json;
    double sampleRate = 0.0;      ///< --sample-rate: the CSV at a controller's cycle (0: nodes)
    bool jointTrajectory = false; ///< --format joint-trajectory: the CSV file as ROS YAML
    bool quiet = false, verbose = false, checkLps = false;
    bool profile = false; ///< --profile: where the run's time went (support/Profile.h)
    bool explain = false; ///< --explain: utilization and active constraints after the summary
    int threads = 0;      ///< --threads: the solve's inner threads (0: automatic)
};

struct SweepArgs {
    SweepSpec spec;
    std::string scene, csv;
    bool quiet = false;
};

struct BenchArgs {
    std::string scene, json;
    std::vector<int> points{50, 100, 200, 400, 800};
    std::vector<int> condensed{50, 100}; ///< m = 200: 33 s per LP (measured)
    int condensedIterations = 3;
    int sweepSteps = 25;
    std::vector<int> jobs{1, 2};
    std::vector<std::string> backends; ///< --lp-backends: none by default (lp_solve is O(m^2))
    int refineRuns = 5; ///< --refine-runs: section 6, the refinement end to end (0: skip)
    bool profile =
        false; ///< --profile: only the profile of a solve at each m (50, 800 unless --points)
    bool pointsGiven = false;
};

/// whatif: a change re-solved warm from the optimum, beside the first-order prediction.
struct WhatIfArgs {
    std::string scene, json;
    std::vector<std::pair<std::string, std::string>> sets; ///< the change: dotted path, value
    bool cold = false; ///< --cold: the changed scene solved cold too, for comparison
    int threads = 0;
};

/// import-urdf: a URDF as a scene for editing (scene/UrdfScene.h).
struct ImportArgs {
    std::string urdf, out, scene; ///< the URDF, the scene written, the template scene
    std::string baseLink, toolLink;
    std::vector<double> toolPoint;                     ///< X, Y, Z (empty: origin)
    std::vector<std::pair<std::string, double>> locks; ///< --lock JOINT=VALUE
    std::vector<std::pair<std::string, std::pair<double, double>>> motors; ///< --motor J=K1,K2
    bool collision = false; ///< --collision: the URDF's <collision> shapes as link bodies
};

struct CommandLine {
    enum class Command { Help, Version, Solve, Sweep, Bench, ImportUrdf, WhatIf };
    Command command = Command::Help;
    /// Command::Help: a command's own usage and options (solve --help), or null for the general
    /// help (maxload-cli --help)
    const char* help = nullptr;
    SolveArgs solve;
    SweepArgs sweep;
    BenchArgs bench;
    ImportArgs importUrdf;
    WhatIfArgs whatIf;
};

/// solve's options, one per line with their meaning, as solve --help lists them (the general
/// --help lists them too).
const char* solveOptionsHelp();

/// argv as maxload-cli reads it; throws UsageError.
CommandLine parseCommandLine(int argc, const char* const* argv);

} // namespace maxload::cli
