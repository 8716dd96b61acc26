#pragma once
// Where a solve's time goes (maxload-cli solve --profile, bench --profile; docs/benchmarks.md):
// named phases, each timed exclusive of the phases opened inside it, so that the phases of a
// run add up to its time. A thread records only while a ProfileRecording is open on it (the
// CLI's solve); elsewhere (the app, the sweep's workers) a ScopedPhase is a thread-local
// pointer test.

#include <array>
#include <chrono>

namespace maxload {

enum class ProfilePhase {
    Other,         ///< the ILP's own work between the named phases (defects, merit, steps)
    SceneRead,     ///< reading and validating the scene file
    Initial,       ///< the initial trajectory and its fixed-path capacity
    Linearization, ///< the transcription's derivatives about the iterate (eqs. 15-28)
    LpRows,        ///< the constraint families' rows, the trust region, the LP's assembly
    LpSetup,       ///< the interior point's standard form, scaling, ordering, symbolic analysis
    Factorization, ///< the interior point's numeric LDL' factorizations
    LinearSolves,  ///< its triangular solves and GMRES refinement
    IpIterations,  ///< the rest of its iterations (residuals, steps, measures)
    Certificate,   ///< the LP certificate (lp/LpCertificate.cpp)
    Simplex,       ///< LPs solved by Clp or lp_solve: the interior point's fallbacks (or the
                   ///< backend solver.lp_method names, or the --check-lps oracle)
    Checks,        ///< the result's checks: solution, families, closed loop, stability
    Optimality,    ///< the KKT judgement and the refinement (ilp/Optimality.h, ilp/Refinement.h)
    Output,        ///< the report, JSON and CSV written
    Count
};
const char* profilePhaseName(ProfilePhase p);

struct PhaseProfile {
    std::array<double, static_cast<size_t>(ProfilePhase::Count)> seconds{};
    std::array<long, static_cast<size_t>(ProfilePhase::Count)> entries{};
    double total() const;
};

/// While it lives, the thread's phases are recorded into `profile` (from Other).
class ProfileRecording {
public:
    explicit ProfileRecording(PhaseProfile& profile);
    ~ProfileRecording();
    ProfileRecording(const ProfileRecording&) = delete;
    ProfileRecording& operator=(const ProfileRecording&) = delete;
};

/// The thread is in phase `p` while it lives (the enclosing phase paused).
class ScopedPhase {
public:
    explicit ScopedPhase(ProfilePhase p);
    ~ScopedPhase();
    ScopedPhase(const ScopedPhase&) = delete;
    ScopedPhase& operator=(const ScopedPhase&) = delete;

private:
    ProfilePhase outer_;
    bool active_;
};

} // namespace maxload
