#pragma once
// The batch commands of maxload-cli: sweep (one ILP per parameter value, in parallel) and
// bench (timings, LP sizes and peak memory across m, and the sweep's parallel speed-up).

#include <atomic>

namespace maxload::cli {
int sweepCommand(int argc, char** argv, const std::atomic<bool>& cancel);
int benchCommand(int argc, char** argv, const std::atomic<bool>& cancel);
} // namespace maxload::cli
