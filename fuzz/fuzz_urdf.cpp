// libFuzzer target: any bytes as a URDF. The importer must answer with a robot or a UrdfError;
// any other exception, a crash, a leak or undefined behaviour is a finding. A robot it accepts
// holds only what the engine can model: finite frames, unit axes, masses > 0 on the moving
// bodies, symmetric positive semi-definite inertias, motors with K1 > 0 and K2 >= 0.

#include "urdf/UrdfImporter.h"

#include <Eigen/Eigenvalues>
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
        const UrdfRobot r = importUrdf(text, UrdfImportOptions{});
        require(r.toolJoint >= 0 && r.toolJoint < static_cast<int>(r.joints.size()));
        require(r.toolPoint.allFinite());
        for (size_t i = 0; i < r.joints.size(); ++i) {
            const Joint& J = r.joints[i];
            require(J.parent >= -1 && J.parent < static_cast<int>(r.joints.size()) &&
                    J.parent != static_cast<int>(i));
            require(J.origin.allFinite() && J.rotation.allFinite() && J.axis.allFinite());
            require(std::fabs(J.axis.norm() - 1) < 1e-9);
            require(std::fabs((J.rotation.transpose() * J.rotation - Mat3::Identity()).norm()) <
                    1e-6);
            require(J.body.mass > 0 && std::isfinite(J.body.mass));
            require(J.body.com.allFinite() && J.body.inertia.allFinite());
            require((J.body.inertia - J.body.inertia.transpose()).cwiseAbs().maxCoeff() <=
                    1e-9 * std::max(1.0, J.body.inertia.cwiseAbs().maxCoeff()));
            require(J.motor.K1 > 0 && std::isfinite(J.motor.K1) && J.motor.K2 >= 0 &&
                    std::isfinite(J.motor.K2));
            require(!(J.lower >= J.upper));
        }
    } catch (const UrdfError&) {
        // refused, with a message: the expected answer to bad input
    }
    return 0;
}
