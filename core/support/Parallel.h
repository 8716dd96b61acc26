#pragma once
// Work split over a few threads where it is independent and large enough to pay for them (the
// per-node linearization, the result's simulations). Each range or job writes only its own
// outputs, so results do not depend on the number of threads.

#include <algorithm>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace maxload {

/// The threads a solve uses for its inner work: `requested`, or for 0 one per hardware thread
/// up to kMaxInnerThreads (the work is a few milliseconds; more threads cost more to start than
/// they save).
constexpr int kMaxInnerThreads = 4;
inline int innerThreads(int requested) {
    if (requested > 0) return requested;
    const int hw = static_cast<int>(std::thread::hardware_concurrency());
    return std::clamp(hw, 1, kMaxInnerThreads);
}

/// body(begin, end) over [0, count) in up to `threads` contiguous ranges, the first on the
/// calling thread; a range's exception is rethrown once every range has ended.
template <class Body> void parallelRanges(int count, int threads, const Body& body) {
    const int t = std::clamp(threads, 1, std::max(1, count));
    if (t == 1) {
        body(0, count);
        return;
    }
    std::vector<std::exception_ptr> errors(static_cast<size_t>(t));
    auto range = [&](int k) {
        try {
            body(count * k / t, count * (k + 1) / t);
        } catch (...) {
            errors[static_cast<size_t>(k)] = std::current_exception();
        }
    };
    std::vector<std::thread> workers;
    for (int k = 1; k < t; ++k) workers.emplace_back(range, k);
    range(0);
    for (auto& w : workers) w.join();
    for (const auto& e : errors)
        if (e) std::rethrow_exception(e);
}

/// Each job once, up to `threads` of them at a time (in the order given on each thread).
inline void runJobs(const std::vector<std::function<void()>>& jobs, int threads) {
    parallelRanges(static_cast<int>(jobs.size()), threads, [&](int begin, int end) {
        for (int k = begin; k < end; ++k) jobs[static_cast<size_t>(k)]();
    });
}

} // namespace maxload
