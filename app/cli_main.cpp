#include "dynamics/Dynamics.h"
#include "kinematics/Kinematics.h"
#include "scene/SceneLoader.h"
#include <cstdio>
#include <iostream>
using namespace maxload;
int main(int argc, char** argv) {
    try {
        auto ls = loadScenarioFile(argv[1]);
        const auto& m = ls.scenario.model;
        VecX q(4); q << 4.14221, 0.50828, -2.35619, 0.37176;
        std::cout << toolPosition(m, q).transpose() << "\n det " << augmentedJacobianDeterminant(m, q) << "\n";
        auto& t = ls.scenario.task;
        VecX xz(1); xz << t.redundancyStart[0];
        auto ik = inverseKinematics(m, t.start, xz, t.ikSeed);
        printf("%d %.6f %.6f %.6f %.6f res %g\n", ik.converged, ik.q(0), ik.q(1), ik.q(2), ik.q(3), ik.residual);
        VecX z = VecX::Zero(4);
        std::cout << "grav tau " << inverseDynamics(m, ik.q, z, z, 0).transpose() << "\n";
        std::cout << "M\n" << massMatrix(m, ik.q, 0) << "\n";
    } catch (const std::exception& e) { std::cerr << e.what() << "\n"; return 2; }
}
