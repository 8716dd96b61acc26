#include "support/Versions.h"

#include "support/Format.h"

#include <ClpConfig.h>
#include <Eigen/Core>
#include <LinearMath/btScalar.h>
#include <lpsolve/lp_lib.h>
#include <nlohmann/json.hpp>

namespace maxload {

std::vector<std::pair<std::string, std::string>> engineLibraries() {
    int major = 0, minor = 0, release = 0, build = 0;
    lp_solve_version(&major, &minor, &release, &build);
    const int bullet = btGetVersion(); // e.g. 324: 3.24
    return {{"Eigen",
             formatted("%d.%d.%d", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
            {"lp_solve", formatted("%d.%d.%d.%d", major, minor, release, build)},
            {"COIN-OR Clp", CLP_VERSION},
            {"Bullet", formatted("%d.%02d", bullet / 100, bullet % 100)},
            {"nlohmann-json", formatted("%d.%d.%d", NLOHMANN_JSON_VERSION_MAJOR,
                                        NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)}};
}

} // namespace maxload
