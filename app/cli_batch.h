#pragma once
// The batch commands of maxload-cli: sweep (one ILP per parameter value, in parallel) and
// bench (timings, LP sizes and peak memory across m, and the sweep's parallel speed-up).

#include "cli_options.h"

#include <atomic>
#include <string>

namespace maxload::cli {
int sweepCommand(const SweepArgs& args, const std::atomic<bool>& cancel);
int benchCommand(const BenchArgs& args, const std::atomic<bool>& cancel);
/// import-urdf (cli_import.cpp)
int importUrdfCommand(const ImportArgs& args);
/// whatif (cli_whatif.cpp)
int whatIfCommand(const WhatIfArgs& args, const std::atomic<bool>& cancel);
} // namespace maxload::cli
