#include "model/Scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace maxload {

TimeLawValue evaluateTimeLaw(TimeLaw law, double u) {
    switch (law) {
    case TimeLaw::Cubic: // s = 3u^2 - 2u^3
        return {u * u * (3 - 2 * u), 6 * u * (1 - u), 6 - 12 * u};
    case TimeLaw::Quintic: // s = 10u^3 - 15u^4 + 6u^5
        return {u * u * u * (10 + u * (-15 + 6 * u)), 30 * u * u * (1 - u) * (1 - u),
                60 * u * (1 - u) * (1 - 2 * u)};
    }
    return {0, 0, 0};
}

bool accelerationIsLinear(TimeLaw law) {
    return law == TimeLaw::Cubic;
}

const char* timeLawName(TimeLaw law) {
    return law == TimeLaw::Cubic ? "cubic" : "quintic";
}

std::vector<int> limitedActuators(const Scenario& sc) {
    const RobotModel& model = sc.model;
    std::vector<int> out;
    for (int k = 0; k < model.actuators().wheels; ++k) out.push_back(k);
    for (int i : model.freeJoints())
        if (model.actuatorOfJoint(i) >= 0) out.push_back(model.actuatorOfJoint(i));
    if (sc.task.limitPrescribedTorque)
        for (int p : model.prescribedJoints())
            if (model.actuatorOfJoint(p) >= 0) out.push_back(model.actuatorOfJoint(p));
    return out;
}

TorqueWindow planWindow(const Scenario& sc, int actuator, double speed) {
    const TorqueSpeedLimits& mo = sc.model.actuatorMotor(actuator);
    const double r = sc.task.torqueReserve;
    return {mo.lower(speed, r), mo.upper(speed, r)};
}

TorqueWindow motorWindow(const Scenario& sc, int actuator, double speed) {
    const TorqueSpeedLimits& mo = sc.model.actuatorMotor(actuator);
    return {mo.lower(speed), mo.upper(speed)};
}

double SceneGeometry::loadRadiusAt(double loadMass) const {
    if (!(loadDensity > 0)) return loadRadius;
    // at least 1 mm: a load of (almost) nothing is still a sphere for Bullet
    return std::max(
        1e-3, std::cbrt(3.0 * std::max(loadMass, 0.0) / (4.0 * std::numbers::pi * loadDensity)));
}

double SceneGeometry::displayedLoadRadius(double loadMass) const {
    if (hasLoad()) return loadRadiusAt(loadMass);
    constexpr double kAluminium = 2700.0; // kg/m^3
    return std::cbrt(3.0 * std::max(loadMass, 1e-6) / (4.0 * std::numbers::pi * kAluminium));
}

} // namespace maxload
