// A differential-drive base: J_c against the no-slip condition of the wheels' contacts, the
// reduced dynamics against the form with multipliers (two formulations of the constraint), the
// energy of the unforced motion under the reduced form (conserved to the integrator's order)
// and the no-slip residual of that motion.

#include "CoreTest.h"
#include "TestSupport.h"

#include "dynamics/ConstrainedDynamics.h"
#include "dynamics/Dynamics.h"
#include "kinematics/Kinematics.h"

#include <cmath>

using namespace maxload;
using namespace maxload::test;

namespace {
/// The paper's arm (theta0..theta2 of puma_tracked_paper) on a differential-drive base: x_b,
/// y_b (massless slides), phi_b (the chassis: 40 kg, its COM behind and above the reference
/// point), the waist 0.2 m ahead of the reference point and 0.3 m above it.
RobotModel wheeledPuma(double axleOffset) {
    const RobotModel paper = paperScenario().model;
    std::vector<Joint> js;
    Joint x, y, phi;
    x.name = "x_b", x.type = JointType::Prismatic, x.axis = Vec3::UnitX();
    y.name = "y_b", y.type = JointType::Prismatic, y.axis = Vec3::UnitY(), y.parent = 0;
    phi.name = "phi_b", phi.axis = Vec3::UnitZ(), phi.parent = 1;
    phi.body.mass = 40, phi.body.com = Vec3(-0.1, 0.02, 0.15);
    phi.body.inertia = Vec3(1.1, 1.6, 2.2).asDiagonal();
    js = {x, y, phi};
    for (int i = 0; i < 3; ++i) { // theta0, theta1, theta2 with their bodies
        Joint J = paper.joint(paper.jointIndex("theta" + std::to_string(i)));
        J.parent = i == 0 ? 2 : 2 + i;
        if (i == 0) J.origin = Vec3(0.2, 0, 0.3);
        js.push_back(J);
    }
    BaseDescription base;
    base.kind = BaseKind::DifferentialDrive;
    base.joints = {0, 1, 2};
    base.drive = {0, 1, 2, 0.1, 0.5, axleOffset, 0.04, {20, 0.5}, {20, 0.5}};
    return RobotModel(js, 5, paper.toolPoint(), Vec3(0, 0, -9.81), {}, base);
}

VecX randomQ(RandomStates& rs, int n) {
    VecX q = rs.q(n);
    q(2) *= 3.0; // any heading
    return q;
}
} // namespace

// J_c qd = 0 is the wheels' contacts moving along the heading only, and S spans its null space
// with B^T S = I (the wheels' speeds are the quasi-velocities).
MAXLOAD_TEST(noSlipRowsAndAdmissibleBasis) {
    RandomStates rs(7);
    for (double d : {0.0, 0.25}) {
        const RobotModel m = wheeledPuma(d);
        for (int k = 0; k < 5; ++k) {
            const VecX q = randomQ(rs, m.dof());
            const MatX Jc = nonholonomicJacobian(m, q), S = admissibleBasis(m, q),
                       B = actuationMap(m, q);
            COMPARE(Jc.rows(), Eigen::Index(1));
            VERIFY2((Jc * S).cwiseAbs().maxCoeff() < 1e-15, "J_c S = 0");
            VERIFY2(relErr(B.transpose() * S, MatX::Identity(S.cols(), S.cols())) < 1e-15,
                    "B^T S = I");
            // an admissible motion: the axle midpoint, d behind (x_b, y_b), moves along the
            // heading; each wheel's contact at speed r omega
            const VecX nu = rs.q(static_cast<int>(S.cols()));
            const VecX qd = S * nu;
            const double phi = q(2), phid = qd(2);
            const Eigen::Vector2d e(std::cos(phi), std::sin(phi)),
                nrm(-std::sin(phi), std::cos(phi));
            const Eigen::Vector2d axle = Eigen::Vector2d(qd(0), qd(1)) - d * phid * nrm;
            VERIFY2(std::fabs(axle.dot(nrm)) < 1e-15, str("lateral ", axle.dot(nrm)));
            const double vL = axle.dot(e) - 0.25 * phid, vR = axle.dot(e) + 0.25 * phid;
            VERIFY(std::fabs(vL - 0.1 * nu(0)) < 1e-15 && std::fabs(vR - 0.1 * nu(1)) < 1e-15);
            // Sdot nu against a central difference of S along the motion
            const double h = 1e-6;
            const VecX fd =
                (admissibleBasis(m, q + h * qd) - admissibleBasis(m, q - h * qd)) * nu / (2 * h);
            VERIFY2(relErr(admissibleBasisRate(m, q, nu), fd) < 1e-8, "Sdot nu");
            const VecX jdfd =
                (nonholonomicJacobian(m, q + h * qd) - nonholonomicJacobian(m, q - h * qd)) * qd /
                (2 * h);
            VERIFY2(relErr(nonholonomicJacobianDotTimesRate(m, q, qd), jdfd) < 1e-8, "Jdot_c qd");
        }
    }
}

// The reduced equations and the equations with multipliers are two formulations of the same
// constrained motion: the same qdd at random states and torques, to 1e-10 relative; the
// multiplier's accelerations keep J_c qdd + Jdot_c qd = 0, and the reduced inverse dynamics
// gives back the torques.
MAXLOAD_TEST(reducedAgainstMultipliers) {
    RandomStates rs(11);
    for (double d : {0.0, 0.25}) {
        const RobotModel m = wheeledPuma(d);
        for (int k = 0; k < 10; ++k) {
            const VecX q = randomQ(rs, m.dof());
            const MatX S = admissibleBasis(m, q);
            const VecX nu = rs.q(static_cast<int>(S.cols())) * 2.0;
            const VecX u = rs.q(static_cast<int>(S.cols())) * 15.0;
            const double mL = rs.uniform(0, 5);
            const VecX qd = S * nu;
            const VecX nuDot = reducedForwardDynamics(m, q, nu, u, mL);
            const VecX qddReduced = S * nuDot + admissibleBasisRate(m, q, nu);
            const ConstrainedAcceleration ca = constrainedForwardDynamics(m, q, qd, u, mL);
            VERIFY2(relErr(ca.qdd, qddReduced) < 1e-10, str("qdd: ", relErr(ca.qdd, qddReduced)));
            const VecX acc =
                nonholonomicJacobian(m, q) * ca.qdd + nonholonomicJacobianDotTimesRate(m, q, qd);
            VERIFY2(acc.cwiseAbs().maxCoeff() < 1e-10, "J_c qdd + Jdot_c qd");
            VERIFY2(relErr(reducedInverseDynamics(m, q, nu, nuDot, mL), u) < 1e-10, "u");
        }
    }
}

// Without torques the constrained motion keeps T + V (gravity on, the wheels' spin counted):
// RK4 on the reduced form, error falling as h^4; the no-slip residual stays at rounding.
MAXLOAD_TEST(energyConservedWithoutTorques) {
    const RobotModel m = wheeledPuma(0.25);
    RandomStates rs(5);
    const VecX q0 = randomQ(rs, m.dof());
    const VecX nu0 = rs.q(m.dof() - 1);
    const double mL = 2.0;
    auto energy = [&](const VecX& q, const VecX& nu) {
        return constrainedKineticEnergy(m, q, admissibleBasis(m, q) * nu, mL) +
               potentialEnergy(m, q, mL);
    };
    auto drift = [&](int steps, double& slip) {
        const VecX zero = VecX::Zero(nu0.size());
        auto f = [&](const VecX& q, const VecX& nu, VecX& qd, VecX& nud) {
            qd = admissibleBasis(m, q) * nu;
            nud = reducedForwardDynamics(m, q, nu, zero, mL);
        };
        VecX q = q0, nu = nu0, k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v;
        const double T = 0.5, dt = T / steps;
        slip = 0.0;
        for (int s = 0; s < steps; ++s) {
            f(q, nu, k1q, k1v);
            f(q + dt / 2 * k1q, nu + dt / 2 * k1v, k2q, k2v);
            f(q + dt / 2 * k2q, nu + dt / 2 * k2v, k3q, k3v);
            f(q + dt * k3q, nu + dt * k3v, k4q, k4v);
            q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
            nu += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
            const VecX qd = admissibleBasis(m, q) * nu;
            slip = std::max(slip, std::fabs((nonholonomicJacobian(m, q) * qd)(0)));
        }
        return std::fabs(energy(q, nu) - energy(q0, nu0));
    };
    double slip1 = 0, slip2 = 0;
    const double e1 = drift(100, slip1), e2 = drift(200, slip2);
    const double E0 = std::fabs(energy(q0, nu0));
    infof("energy drift %.3e (h), %.3e (h/2) of %.3f J: ratio %.1f; slip %.1e m/s", e1, e2, E0,
          e1 / e2, std::max(slip1, slip2));
    VERIFY2(e1 / std::max(1.0, E0) < 1e-6, str("drift ", e1));
    VERIFY2(e1 / e2 > 10.0, str("order: the drift fell by ", e1 / e2, " when h halved (16: h^4)"));
    VERIFY2(std::max(slip1, slip2) < 1e-12, "the constraint holds along the motion");
}

MAXLOAD_TEST_MAIN("TstWheeled")
