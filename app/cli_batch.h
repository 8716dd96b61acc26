#pragma once
// The batch commands of maxload-cli: sweep (one ILP per parameter value, in parallel) and
// bench (timings, LP sizes and peak memory across m, and the sweep's parallel speed-up).

#include <atomic>
#include <string>

namespace maxload::cli {
/// Exit status of every command: converged; bad scene or arguments; infeasible, cancelled or
/// not converged.
constexpr int kExitOk = 0, kExitBadInput = 2, kExitNotSolved = 3;
/// Print a usage error (and where to find help) and exit with kExitBadInput.
[[noreturn]] void usageError(const std::string& msg);
/// Before any work: an output file given with `option` must be writable where it is named (its
/// folder exists, it is not a folder itself, a file can be created there); else a usage error,
/// so that no computed result is lost to a bad path.
void checkOutputPath(const std::string& option, const std::string& path);

int sweepCommand(int argc, char** argv, const std::atomic<bool>& cancel);
int benchCommand(int argc, char** argv, const std::atomic<bool>& cancel);
} // namespace maxload::cli
