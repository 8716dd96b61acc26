// libFuzzer target: any bytes as a scene file. The reader must answer with a scene or a
// ScenarioError; any other exception, a crash, a leak or undefined behaviour is a finding.
// A scene it accepts must hold only finite numbers in range (the loader's promise).

#include "scene/SceneLoader.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {
void require(bool ok) {
    if (!ok) std::abort(); // libFuzzer keeps the input as a crash
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace maxload;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const Scenario sc = scenarioFromJson(parseSceneText(text)).scenario;
        const RobotModel& m = sc.model;
        for (int i = 0; i < m.dof(); ++i) {
            const Joint& J = m.joint(i);
            require(J.motor.K1 > 0 && std::isfinite(J.motor.K1) && std::isfinite(J.motor.K2));
            require(J.body.mass > 0 && std::isfinite(J.body.mass));
            require(J.origin.allFinite() && J.body.com.allFinite() && J.body.inertia.allFinite());
            require(J.axis.allFinite() && std::fabs(J.axis.norm() - 1) < 1e-9);
        }
        require(sc.task.start.allFinite() && sc.task.goal.allFinite());
        require(sc.task.duration >= 1e-2 && sc.task.duration <= 1e4);
        require(sc.task.points >= 2 && sc.task.points <= kMaxPoints);
        require(std::isfinite(sc.task.maxLoad) && sc.task.maxLoad > 0);
    } catch (const ScenarioError&) {
        // a clear error: the expected answer to most inputs
    }
    return 0;
}
