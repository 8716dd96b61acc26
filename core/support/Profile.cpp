#include "support/Profile.h"

namespace maxload {

namespace {
using Clock = std::chrono::steady_clock;

/// The thread's recording: where its time goes now and since when.
struct ThreadRecording {
    PhaseProfile* profile = nullptr;
    ProfilePhase current = ProfilePhase::Other;
    Clock::time_point since;
};
thread_local ThreadRecording t_recording;

/// The time since the last switch goes to the current phase; `next` runs from now.
void switchTo(ProfilePhase next) {
    const Clock::time_point now = Clock::now();
    auto& r = t_recording;
    r.profile->seconds[static_cast<size_t>(r.current)] +=
        std::chrono::duration<double>(now - r.since).count();
    r.current = next, r.since = now;
}
} // namespace

const char* profilePhaseName(ProfilePhase p) {
    switch (p) {
    case ProfilePhase::Other:
        return "ILP (rest)";
    case ProfilePhase::SceneRead:
        return "scene read";
    case ProfilePhase::Initial:
        return "initial trajectory";
    case ProfilePhase::Linearization:
        return "linearization";
    case ProfilePhase::LpRows:
        return "LP rows and assembly";
    case ProfilePhase::LpSetup:
        return "IP set-up";
    case ProfilePhase::Factorization:
        return "IP factorization";
    case ProfilePhase::LinearSolves:
        return "IP solves";
    case ProfilePhase::IpIterations:
        return "IP iterations (rest)";
    case ProfilePhase::Certificate:
        return "LP certificate";
    case ProfilePhase::Simplex:
        return "simplex LPs (fallbacks)";
    case ProfilePhase::Checks:
        return "checks";
    case ProfilePhase::Optimality:
        return "optimality";
    case ProfilePhase::Output:
        return "output";
    case ProfilePhase::Count:
        break;
    }
    return "?";
}

double PhaseProfile::total() const {
    double s = 0.0;
    for (double v : seconds) s += v;
    return s;
}

ProfileRecording::ProfileRecording(PhaseProfile& profile) {
    t_recording = {&profile, ProfilePhase::Other, Clock::now()};
}
ProfileRecording::~ProfileRecording() {
    switchTo(ProfilePhase::Other);
    t_recording.profile = nullptr;
}

ScopedPhase::ScopedPhase(ProfilePhase p)
    : outer_(t_recording.current), active_(t_recording.profile != nullptr) {
    if (!active_) return;
    ++t_recording.profile->entries[static_cast<size_t>(p)];
    switchTo(p);
}
ScopedPhase::~ScopedPhase() {
    if (active_ && t_recording.profile) switchTo(outer_);
}

} // namespace maxload
