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
        for (int k = 0; k < m.actuators().count(); ++k) { // a wheeled base's pose joints have none
            const TorqueSpeedLimits& mo = m.actuatorMotor(k);
            require(mo.K1 > 0 && std::isfinite(mo.K1) && std::isfinite(mo.K2) && mo.K2 >= 0);
        }
        if (m.base().kind == BaseKind::DifferentialDrive) {
            const DifferentialDrive& w = m.base().drive;
            require(w.wheelRadius > 0 && std::isfinite(w.wheelRadius));
            require(w.trackWidth > 0 && std::isfinite(w.trackWidth));
            require(std::isfinite(w.axleOffset) && w.wheelInertia >= 0 && !w.casters.empty());
        }
        require(std::isfinite(sc.stability.margin) && sc.stability.margin >= 0);
        for (int i = 0; i < m.dof(); ++i) {
            const Joint& J = m.joint(i);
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
