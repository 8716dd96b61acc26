#pragma once
// Shared helpers for the test suites: the bundled scenes and small numerical tools (no Qt).

#include "scene/SceneLoader.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

namespace maxload::test {

/// Whether `text` contains `part` (std::string has contains only from C++23).
inline bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

inline std::string scenePath(const std::string& file) {
    return std::string(MAXLOAD_SCENES_DIR) + "/" + file;
}

/// A fresh directory under the system's temporary one (mkdtemp), removed with its contents
/// when the object goes.
class TemporaryDir {
public:
    TemporaryDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "maxload-test-XXXXXX");
        if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
        path_ = pattern;
    }
    ~TemporaryDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TemporaryDir(const TemporaryDir&) = delete;
    TemporaryDir& operator=(const TemporaryDir&) = delete;
    const std::string& path() const { return path_; }
    std::string filePath(const std::string& name) const { return path_ + "/" + name; }

private:
    std::string path_;
};

/// The paper's example solved by the paper's method (euler, no reserve, no smoothing):
/// scenes/puma_tracked_paper.json, whose figures the paper comparison quotes.
inline Scenario paperScenario() {
    return loadScenarioFile(scenePath("puma_tracked_paper.json")).scenario;
}

inline Json paperDocument() {
    return readSceneFile(scenePath("puma_tracked_paper.json"));
}

/// The paper's robot and task with the engineering defaults (trapezoidal, 5 % torque reserve,
/// smoothed torques): scenes/puma_tracked.json.
inline Scenario defaultScenario() {
    return loadScenarioFile(scenePath("puma_tracked.json")).scenario;
}

inline Json defaultDocument() {
    return readSceneFile(scenePath("puma_tracked.json"));
}

/// Relative difference, guarded near zero by `floor`.
inline double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor = 1.0) {
    return (a - b).cwiseAbs().maxCoeff() / std::max(floor, b.cwiseAbs().maxCoeff());
}

/// Seconds since start(), on the steady clock: for a latency a test asserts (a bound with a wide
/// margin, never a speed figure: those are maxload-cli bench's).
class Stopwatch {
public:
    void start() { t0_ = std::chrono::steady_clock::now(); }
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }

private:
    std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

/// A reproducible random state of the paper robot inside its limits.
struct RandomStates {
    std::mt19937 rng;
    explicit RandomStates(unsigned seed) : rng(seed) {}
    double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
    Eigen::VectorXd q(int n) {
        Eigen::VectorXd v(n);
        for (int i = 0; i < n; ++i) v(i) = uniform(-1.0, 1.0);
        return v;
    }
};

} // namespace maxload::test
