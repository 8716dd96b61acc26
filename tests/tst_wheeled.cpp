// A differential-drive base: J_c against the no-slip condition of the wheels' contacts, the
// reduced dynamics against the form with multipliers (two formulations of the constraint), the
// energy of the unforced motion under the reduced form (conserved to the integrator's order)
// and the no-slip residual of that motion.

#include "CoreTest.h"
#include "TestSupport.h"

#include "dynamics/ConstrainedDynamics.h"
#include "dynamics/Dynamics.h"
#include "dynamics/GroundReaction.h"
#include "ilp/IlpSolver.h"
#include "kinematics/FramePass.h"
#include "kinematics/Kinematics.h"
#include "lp/LinearizedProblem.h"
#include "trajectory/InitialTrajectory.h"
#include "transcription/Transcription.h"

#include <cmath>
#include <numbers>

using namespace maxload;
using namespace maxload::test;

namespace {
/// The paper's arm (theta0..theta2 of puma_tracked_paper) on a differential-drive base: x_b,
/// y_b (massless slides), phi_b (the chassis: 40 kg, its COM behind and above the reference
/// point), the waist 0.2 m ahead of the reference point and 0.3 m above it.
RobotModel wheeledPuma(double axleOffset, bool beta = false, bool armYaw = false) {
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
    base.drive = {0, 1, 2, 0.1, 0.5, axleOffset, 0.04, {20, 0.5}, {20, 0.5}, {{0.45, 0.0}}};
    std::vector<RedundancyFunction> red;
    if (beta) { // the paper's elbow angle, beta = pi + theta2, prescribing theta2
        RedundancyFunction g;
        g.name = "beta", g.offset = std::numbers::pi, g.coefficients = VecX::Unit(6, 5);
        g.prescribed = 5;
        red.push_back(g);
    }
    if (armYaw) { // the arm's yaw on the chassis, theta0, prescribed
        RedundancyFunction g;
        g.name = "yaw", g.coefficients = VecX::Unit(6, 3), g.prescribed = 3;
        red.push_back(g);
    }
    return RobotModel(js, 5, paper.toolPoint(), Vec3(0, 0, -9.81), red, base);
}

VecX randomQ(RandomStates& rs, int n) {
    VecX q = rs.q(n);
    q(2) *= 3.0; // any heading
    return q;
}
} // namespace

// The actuators: the two wheels with their motors, then the joints with motors of their own;
// on the rail every joint, in model order.
MAXLOAD_TEST(actuators) {
    const RobotModel m = wheeledPuma(0.25);
    COMPARE(m.actuators().count(), 5);
    COMPARE(m.actuators().joints, (std::vector<int>{3, 4, 5}));
    COMPARE(m.actuatorName(0), std::string("wheel_left"));
    COMPARE(m.actuatorName(1), std::string("wheel_right"));
    COMPARE(m.actuatorName(2), std::string("theta0"));
    COMPARE(m.actuatorMotor(1).K1, 20.0);
    COMPARE(m.actuatorMotor(4).K1, m.joint(5).motor.K1);
    VERIFY(!m.base().jointHasMotor(2) && m.base().jointHasMotor(3));
    const RobotModel rail = paperScenario().model;
    COMPARE(rail.actuators().wheels, 0);
    COMPARE(rail.actuators().joints, (std::vector<int>{0, 1, 2, 3}));
    COMPARE(rail.actuatorName(3), std::string("x_b"));
    // the controls' actuators: the wheels and the free joints; theta2 is prescribed (beta)
    const RobotModel withBeta = wheeledPuma(0.25, true);
    const StateSpaceDynamics wheels(withBeta), track(rail);
    COMPARE(wheels.controlActuators(), (std::vector<int>{0, 1, 2, 3}));
    COMPARE(track.controlActuators(), (std::vector<int>{0, 1, 3}));
}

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

// The reduced inverse dynamics by the recursion: the same u as M_r nu' + S^T (M Sdot nu + C), and
// its derivatives by q and nu against central differences.
MAXLOAD_TEST(reducedRecursionAndItsDerivatives) {
    RandomStates rs(23);
    const RobotModel m = wheeledPuma(0.25);
    for (int k = 0; k < 5; ++k) {
        const VecX q = randomQ(rs, m.dof());
        const int nv = m.dof() - 1;
        const VecX nu = rs.q(nv) * 2.0, nuDot = rs.q(nv) * 3.0;
        const double mL = rs.uniform(0, 5);
        const ReducedInverseDynamics R = reducedInverseDynamicsWithDerivatives(m, q, nu, nuDot, mL);
        VERIFY2(relErr(R.u, reducedInverseDynamics(m, q, nu, nuDot, mL)) < 1e-12, "u");
        VERIFY2(relErr(reducedMassMatrix(m, q, mL) * nuDot,
                       reducedInverseDynamics(m, q, nu, nuDot, mL) -
                           reducedInverseDynamics(m, q, nu, VecX::Zero(nv), mL)) < 1e-12,
                "M_r");
        const double h = 1e-6;
        MatX dq(nv, m.dof()), dnu(nv, nv);
        for (int i = 0; i < m.dof(); ++i) {
            const VecX e = VecX::Unit(m.dof(), i) * h;
            dq.col(i) = (reducedInverseDynamics(m, q + e, nu, nuDot, mL) -
                         reducedInverseDynamics(m, q - e, nu, nuDot, mL)) /
                        (2 * h);
        }
        for (int i = 0; i < nv; ++i) {
            const VecX e = VecX::Unit(nv, i) * h;
            dnu.col(i) = (reducedInverseDynamics(m, q, nu + e, nuDot, mL) -
                          reducedInverseDynamics(m, q, nu - e, nuDot, mL)) /
                         (2 * h);
        }
        VERIFY2(relErr(R.dudq, dq) < 1e-7, str("du/dq ", relErr(R.dudq, dq)));
        VERIFY2(relErr(R.dudnu, dnu) < 1e-7, str("du/dnu ", relErr(R.dudnu, dnu)));
        const VecX fdm = (reducedInverseDynamics(m, q, nu, nuDot, mL + 1) -
                          reducedInverseDynamics(m, q, nu, nuDot, mL));
        VERIFY2(relErr(R.dudm, fdm) < 1e-10, "du/dm_L");
    }
}

// The state-space form over (q_f, nu_f) with a prescribed arm joint (theta2 through beta): its
// linearization against central differences of f, of q_f' = (S nu)_f and of the prescribed
// joint's torque.
MAXLOAD_TEST(stateSpaceLinearization) {
    const RobotModel m = wheeledPuma(0.25, true);
    const StateSpaceDynamics dyn(m);
    COMPARE(dyn.freeCount(), 5);     // x_b, y_b, phi_b, theta0, theta1
    COMPARE(dyn.velocityCount(), 4); // omega_L, omega_R, theta0', theta1'
    RandomStates rs(31);
    for (int k = 0; k < 4; ++k) {
        const VecX x = rs.q(dyn.stateSize()) * 1.5;
        const VecX u = rs.q(4) * 10.0;
        const PrescribedSample p{rs.q(1), rs.q(1), rs.q(1)};
        const double mL = rs.uniform(0, 5);
        const auto L = dyn.linearize(x, u, mL, p);
        VERIFY2(relErr(L.f, dyn.acceleration(x, u, mL, p)) < 1e-13, "f");
        VERIFY2(relErr(L.qdot, dyn.positionRate(x, p)) < 1e-15, "qdot");
        auto tauP = [&](const VecX& xx, const VecX& uu, double mm) {
            const VecX all = dyn.jointTorques(xx, dyn.acceleration(xx, uu, mm, p), mm, p);
            return VecX(all.tail(1)); // theta2's, the last actuator
        };
        VERIFY2(relErr(L.tauP, tauP(x, u, mL)) < 1e-12, "tau_p");
        // the free actuators' torques come back from their accelerations
        VERIFY2(relErr(dyn.jointTorques(x, L.f, mL, p).head(4), u) < 1e-10, "u");
        const double h = 1e-6;
        MatX fx(4, 9), qx(5, 9), px(1, 9), fu(4, 4);
        for (int i = 0; i < 9; ++i) {
            const VecX e = VecX::Unit(9, i) * h;
            fx.col(i) =
                (dyn.acceleration(x + e, u, mL, p) - dyn.acceleration(x - e, u, mL, p)) / (2 * h);
            qx.col(i) = (dyn.positionRate(x + e, p) - dyn.positionRate(x - e, p)) / (2 * h);
            px.col(i) = (tauP(x + e, u, mL) - tauP(x - e, u, mL)) / (2 * h);
        }
        for (int i = 0; i < 4; ++i) {
            const VecX e = VecX::Unit(4, i) * h;
            fu.col(i) =
                (dyn.acceleration(x, u + e, mL, p) - dyn.acceleration(x, u - e, mL, p)) / (2 * h);
        }
        VERIFY2(relErr(L.dfdx, fx) < 1e-6, str("df/dx ", relErr(L.dfdx, fx)));
        VERIFY2(relErr(L.dqdotdx, qx) < 1e-8, str("dqdot/dx ", relErr(L.dqdotdx, qx)));
        VERIFY2(relErr(L.dtauPdx, px) < 1e-6, str("dtau_p/dx ", relErr(L.dtauPdx, px)));
        VERIFY2(relErr(L.dfdtau, fu) < 1e-7, "df/du");
        const VecX fm =
            (dyn.acceleration(x, u, mL + 1e-4, p) - dyn.acceleration(x, u, mL - 1e-4, p)) / 2e-4;
        VERIFY2(relErr(L.dfdm, fm) < 1e-7, str("df/dm_L ", relErr(L.dfdm, fm)));
    }
}

// Both transcriptions' linearized steps reproduce the true rule's defect at the linearization
// point and follow it to second order away from it.
MAXLOAD_TEST(transcriptionLinearization) {
    for (Transcription kind : {Transcription::Euler, Transcription::Trapezoidal}) {
        Scenario sc;
        sc.model = wheeledPuma(0.25, true);
        sc.task.points = 6, sc.task.duration = 1.2;
        sc.task.redundancyStart = {std::numbers::pi / 4}, sc.task.redundancyEnd = {1.2};
        sc.solver.transcription = kind;
        const StateSpaceDynamics dyn(sc.model);
        const TranscribedDynamics tr(sc, dyn);
        RandomStates rs(41);
        const MatX X = MatX::Random(9, 7) * 0.5, U = MatX::Random(4, tr.controls()) * 10.0;
        const double mL = 2.0;
        LinearizedProblem p;
        p.m = 6, p.nx = 9, p.nu = 4, p.controlNodes = tr.controls();
        tr.linearize(X, U, mL, p);
        const double d0 = tr.defect(X, U, mL);
        VERIFY2(std::fabs(linearizedStepResidual(p, X, U, mL) - d0) < 1e-12 * std::max(1.0, d0),
                "the rows' residual at the point is the defect");
        // away from it by eps: the linear rows miss the true defect by O(eps^2)
        const MatX dX = MatX::Random(9, 7), dU = MatX::Random(4, tr.controls());
        double miss[2];
        for (int s = 0; s < 2; ++s) {
            const double eps = s == 0 ? 1e-3 : 5e-4;
            MatX Xe = X + eps * dX;
            Xe.col(0) = X.col(0);
            const MatX Ue = U + eps * dU;
            // per-row signed residuals: true rule and linear rows
            double worst = 0.0;
            for (int j = 0; j < 6; ++j) {
                const auto js = static_cast<size_t>(j);
                const bool trap = kind == Transcription::Trapezoidal;
                VecX lin = (trap ? VecX(p.E[js] * Xe.col(j + 1)) : VecX(Xe.col(j + 1))) -
                           p.G[js] * Xe.col(j) - p.H[js] * Ue.col(j) - p.B[js] * mL - p.D[js];
                if (trap) lin -= p.Hn[js] * Ue.col(j + 1);
                const VecX Fj = tr.derivative(
                    j, Xe.col(j), Ue.col(TranscribedDynamics::controlAt(kind, j, 6)), mL);
                VecX truth;
                if (trap)
                    truth = Xe.col(j + 1) - Xe.col(j) -
                            0.1 * (Fj + tr.derivative(j + 1, Xe.col(j + 1), Ue.col(j + 1), mL));
                else
                    truth = Xe.col(j + 1) - Xe.col(j) - 0.2 * Fj;
                worst = std::max(worst, (lin - truth).cwiseAbs().maxCoeff());
            }
            miss[s] = worst;
        }
        infof("%s: linear rows miss the rule by %.2e at eps, %.2e at eps/2",
              transcriptionName(kind), miss[0], miss[1]);
        VERIFY2(miss[0] / miss[1] > 3.0, str("second order: ratio ", miss[0] / miss[1]));
        (void)rs;
    }
}

namespace {
/// The ground's reaction summed over the bodies and the load from each one's own motion (the
/// frames' velocities and accelerations), not by the recursion's backward pass.
GroundWrench summedReaction(const RobotModel& m, const VecX& q, const VecX& qd, const VecX& qdd,
                            double mL) {
    std::vector<rb::FrameState<double>> s;
    rb::forwardPass<double>(m, q, qd, qdd, Vec3::Zero(), s);
    GroundWrench w;
    auto add = [&](double mass, const Mat3& Iworld, const rb::FrameState<double>& S,
                   const Vec3& r) { // r: the point's offset from the frame origin, world axes
        const Vec3 a = S.dv + S.dw.cross(r) + S.w.cross(S.w.cross(r));
        const Vec3 F = mass * (a - m.gravity()), p = S.p + r;
        w.force += F;
        w.moment += p.cross(F) + Iworld * S.dw + S.w.cross(Iworld * S.w);
    };
    for (int i = 0; i < m.dof(); ++i) {
        const auto& S = s[static_cast<size_t>(i)];
        const Joint& J = m.joint(i);
        add(J.body.mass, S.R * J.body.inertia * S.R.transpose(), S, S.R * J.body.com);
        if (i == m.toolParent()) add(mL, Mat3::Zero(), S, S.R * m.toolPoint());
    }
    return w;
}
} // namespace

// The ZMP from the Newton-Euler recursion's root wrench against the reaction summed body by
// body, to 1e-10 relative at random states; at rest it is the centre of mass's projection.
MAXLOAD_TEST(zeroMomentPoint) {
    RandomStates rs(53);
    for (const RobotModel& m : {wheeledPuma(0.25), paperScenario().model}) {
        for (int k = 0; k < 8; ++k) {
            const VecX q = randomQ(rs, m.dof()), qd = rs.q(m.dof()), qdd = rs.q(m.dof()) * 2.0;
            const double mL = rs.uniform(0, 10), z0 = rs.uniform(-0.8, 0.0);
            const GroundWrench a = groundReaction(m, q, qd, qdd, mL),
                               b = summedReaction(m, q, qd, qdd, mL);
            VERIFY2(relErr(a.force, b.force) < 1e-12 && relErr(a.moment, b.moment) < 1e-12,
                    str("wrench ", relErr(a.moment, b.moment)));
            const auto pa = zeroMomentPoint(a, z0), pb = zeroMomentPoint(b, z0);
            VERIFY(pa && pb);
            VERIFY2(relErr(*pa, *pb) < 1e-10, str("ZMP ", relErr(*pa, *pb)));
        }
        // at rest the reaction is the weight through the centre of mass
        const VecX q = randomQ(rs, m.dof()), zero = VecX::Zero(m.dof());
        const double mL = 3.0;
        std::vector<rb::FrameState<double>> s;
        rb::forwardPass<double>(m, q, zero, zero, Vec3::Zero(), s);
        Vec3 c = mL * toolPosition(m, q);
        double M = mL;
        for (int i = 0; i < m.dof(); ++i) {
            const auto& S = s[static_cast<size_t>(i)];
            c += m.joint(i).body.mass * (S.p + S.R * m.joint(i).body.com);
            M += m.joint(i).body.mass;
        }
        const auto p = zeroMomentPoint(groundReaction(m, q, zero, zero, mL), -0.5);
        VERIFY(p && std::fabs(p->x() - c.x() / M) < 1e-12 && std::fabs(p->y() - c.y() / M) < 1e-12);
    }
}

// Integrating the resolved rates of eq. (8): on the rail it is the node-wise IK's motion; on the
// wheeled base it keeps the tool on its line, the redundancy functions on their law and the
// wheels from slipping, at every node.
MAXLOAD_TEST(resolvedRateMotion) {
    {
        const Scenario sc = paperScenario();
        const Trajectory t = initialTrajectory(sc);
        const NodeMotion mo = resolvedRateMotion(sc, t.q.col(0));
        VERIFY2(relErr(mo.q, t.q) < 1e-9, str("q ", relErr(mo.q, t.q)));
        VERIFY2(relErr(mo.qd, t.qd) < 1e-8, str("qd ", relErr(mo.qd, t.qd)));
        VERIFY2(relErr(mo.qdd, t.qdd) < 1e-7, str("qdd ", relErr(mo.qdd, t.qdd)));
    }
    Scenario sc;
    sc.model = wheeledPuma(0.25, true, true);
    VecX q0(6);
    q0 << 0, 0, 0, 0, 1.0, -1.2; // beta = pi - 1.2, the arm reaching forward
    sc.task.start = toolPosition(sc.model, q0);
    sc.task.goal = sc.task.start + Vec3(1.2, 0.9, -0.1);
    sc.task.duration = 3.0, sc.task.points = 60;
    sc.task.redundancyStart = {std::numbers::pi - 1.2, 0.0};
    sc.task.redundancyEnd = {std::numbers::pi - 1.0, 0.0};
    const NodeMotion mo = resolvedRateMotion(sc, q0);
    double slip = 0, slipAcc = 0, line = 0, law = 0;
    for (int j = 0; j <= sc.task.points; ++j) {
        const VecX q = mo.q.col(j), qd = mo.qd.col(j);
        slip = std::max(slip, std::fabs((nonholonomicJacobian(sc.model, q) * qd)(0)));
        slipAcc =
            std::max(slipAcc, std::fabs((nonholonomicJacobian(sc.model, q) * mo.qdd.col(j) +
                                         nonholonomicJacobianDotTimesRate(sc.model, q, qd))(0)));
        const double s = evaluateTimeLaw(sc.task.timeLaw, double(j) / sc.task.points).s;
        line = std::max(
            line, (toolPosition(sc.model, q) - (sc.task.start + s * (sc.task.goal - sc.task.start)))
                      .norm());
        law = std::max(law, std::fabs(q(5) - (-1.2 + 0.2 * s)) + std::fabs(q(3)));
    }
    const double turn = mo.q(2, sc.task.points) - mo.q(2, 0);
    infof("wheeled: slip %.1e m/s, J_c qdd + Jdot_c qd %.1e, tool off the line %.1e m, "
          "law %.1e rad; the base turned by %.1f deg and drove %.3f m",
          slip, slipAcc, line, law, turn * 180 / std::numbers::pi,
          std::hypot(mo.q(0, sc.task.points), mo.q(1, sc.task.points)));
    VERIFY2(slip < 1e-12, "no slip at the nodes");
    VERIFY2(slipAcc < 1e-10, "nor in the accelerations");
    VERIFY2(line < 1e-8, "the tool on its line (RK4 at h/20, its error held by the feedback)");
    VERIFY2(law < 1e-9, "the redundancy functions on their law");
    VERIFY2(std::fabs(turn) > 0.1, "the base turns to carry the tool sideways");
}

// J_a = (J; J_z; J_c) is square with two redundancy functions (the elbow angle and the arm's
// yaw): n = 6 = 3 + 2 + 1. It is singular, of the base's kind, where the tool lies on the axle's
// line (the wheels cannot move it sideways: phi' turns it about the axle midpoint, on the
// line), and of the arm's where sin(theta1) + sin(theta1 + theta2) = 0, as on the rail.
MAXLOAD_TEST(singularKinds) {
    const RobotModel m = wheeledPuma(0.25, true, true);
    VecX q(6);
    q << 0.3, -0.2, 0.4, 0, 1.0, -1.2;
    COMPARE(augmentedJacobian(m, q).rows(), Eigen::Index(6));
    VERIFY(std::fabs(augmentedJacobianDeterminant(m, q)) > 1e-3);
    // the arm singularity
    q(4) = 0.6; // sin(0.6) + sin(-0.6) = 0
    VERIFY(std::fabs(augmentedJacobianDeterminant(m, q)) < 1e-15);
    COMPARE(singularityDirection(m, q).kind, std::string("arm"));
    // the base singularity: the tool's reach r = l (sin theta1 + sin(theta1 + theta2)) puts it
    // on the axle's line, 0.2 + r = -d along the heading
    double t1 = -0.5;
    for (int k = 0; k < 50; ++k) { // Newton on 0.5 (sin t1 + sin(t1 - 1.2)) = -0.45
        const double g = 0.5 * (std::sin(t1) + std::sin(t1 - 1.2)) + 0.45;
        t1 -= g / (0.5 * (std::cos(t1) + std::cos(t1 - 1.2)));
    }
    q(4) = t1;
    VERIFY2(std::fabs(augmentedJacobianDeterminant(m, q)) < 1e-12,
            str("det ", augmentedJacobianDeterminant(m, q)));
    const SingularityDirection d = singularityDirection(m, q);
    COMPARE(d.kind, std::string("base"));
    infof("%s", d.text.c_str());
}

MAXLOAD_TEST_MAIN("TstWheeled")

namespace {
const Scenario& diffDrive() {
    static const Scenario sc = loadScenarioFile(scenePath("puma_diffdrive.json")).scenario;
    return sc;
}
const IlpResult& diffDriveResult() {
    static const IlpResult r = IlpSolver(diffDrive()).solve();
    return r;
}
} // namespace

// scenes/puma_diffdrive.json: the ILP on the wheeled base converges to an executable result
// that turns the base by more than 30 degrees, keeps the wheels from slipping at the nodes
// (the state carries their speeds) and, with the rows between the nodes, on the 20x grid.
MAXLOAD_TEST(diffDriveSceneSolves) {
    const Scenario& sc = diffDrive();
    const IlpResult& r = diffDriveResult();
    COMPARE(r.status, IlpStatus::Converged);
    VERIFY2(r.tracking.executable, str("deviation ", r.tracking.maxDeviation));
    const DifferentialDrive& w = sc.model.base().drive;
    const Trajectory& t = r.optimal;
    const double turn = (t.q(w.phi, t.points) - t.q(w.phi, 0)) * 180 / std::numbers::pi;
    infof("m_L %.6f kg (initial %.6f), turn %.2f deg, no slip %.2e m/s at the nodes, %.2e on "
          "the 20x grid; closed loop within %.3g mm",
          r.loadMass, r.initialCapacity.capacity, turn, r.checks.noSlip.nodes, r.checks.noSlip.fine,
          1e3 * r.tracking.maxDeviation);
    VERIFY2(turn >= 30.0, str("turn ", turn));
    VERIFY(r.checks.noSlip.nodes <= 1e-9);
    VERIFY2(r.checks.noSlip.fine <= 1e-4, str("fine ", r.checks.noSlip.fine));
    VERIFY(r.loadMass > 2 * r.initialCapacity.capacity);
    VERIFY2(r.checks.defect < 1e-9, str("defect ", r.checks.defect));
    for (const FamilyCheck& c : r.constraints) VERIFY2(c.passed, c.family + " " + c.where);
    // the wheels are controls: their torques stay in the plan's windows at every node, on
    // their own speeds
    COMPARE(t.tau.rows(), Eigen::Index(5));
    for (int j = 0; j < t.tau.cols(); ++j) {
        const VecX nu = actuatorSpeeds(sc.model, t.q.col(j), t.qd.col(j));
        for (int k = 0; k < 2; ++k) VERIFY(planWindow(sc, k, nu(k)).excess(t.tau(k, j)) < 1e-9);
        // and they are the reduced inverse dynamics of the nodes' motion
        const VecX u = reducedInverseDynamics(
            sc.model, t.q.col(j), nu,
            actuatorAccelerations(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j)), t.loadMass);
        VERIFY2(relErr(u, VecX(t.tau.col(j))) < 1e-9, str("node ", j));
    }
}

// The rows between the nodes are what keeps the interpolant from slipping: without them
// (slip_tolerance null) the same task slips by more than 1e-3 m/s between the nodes, and
// carries a little more.
MAXLOAD_TEST(noSlipRowsMatter) {
    Scenario sc = diffDrive();
    DifferentialDrive w = sc.model.base().drive;
    w.slipTolerance = 0.0;
    BaseDescription b = sc.model.base();
    b.drive = w;
    sc.model = RobotModel(sc.model.joints(), sc.model.toolParent(), sc.model.toolPoint(),
                          sc.model.gravity(), sc.model.redundancy(), b);
    const IlpResult r = IlpSolver(sc).solve();
    COMPARE(r.status, IlpStatus::Converged);
    infof("without the rows: m_L %.6f kg, %.2e m/s between the nodes", r.loadMass,
          r.checks.noSlip.fine);
    VERIFY(r.checks.noSlip.nodes <= 1e-9);
    VERIFY(r.checks.noSlip.fine > 1e-3);
    VERIFY(r.loadMass > diffDriveResult().loadMass);
}

// The plan's wheel torques, fed open-loop to the form with multipliers (q, qd of every joint,
// the ground's lateral force from J_c qdd + Jdot_c qd = 0), move the robot as the reduced form
// the checks simulate does: the two agree along the plan's first 0.5 s to 1e-9.
MAXLOAD_TEST(planUnderTheFormWithMultipliers) {
    const Scenario& sc = diffDrive();
    const Trajectory& t = diffDriveResult().optimal;
    const RobotModel& model = sc.model;
    const StateSpaceDynamics dyn(model);
    const int n = model.dof(), steps = 200;
    const double T = 0.5, h = T / steps;
    // the prescribed joints move by their law; here every actuator's torque is the plan's
    // (the prescribed joints' too), so both forms see the same inputs
    auto u = [&](double time) { return VecX(sampleTrajectory(t, time).tau); };
    VecX x(2 * n);
    x << t.q.col(0), t.qd.col(0);
    auto multipliers = [&](double time, const VecX& s) {
        VecX d(2 * n);
        d << s.tail(n),
            constrainedForwardDynamics(model, s.head(n), s.tail(n), u(time), t.loadMass).qdd;
        return d;
    };
    VecX y(n + model.actuators().count()); // q and nu: the reduced form
    y << t.q.col(0), actuatorSpeeds(model, t.q.col(0), t.qd.col(0));
    auto reduced = [&](double time, const VecX& s) {
        const VecX q = s.head(n), nu = s.tail(s.size() - n);
        VecX d(s.size());
        d << admissibleBasis(model, q) * nu,
            reducedForwardDynamics(model, q, nu, u(time), t.loadMass);
        return d;
    };
    auto rk4 = [&](auto f, VecX& s, double time) {
        const VecX k1 = f(time, s), k2 = f(time + h / 2, s + h / 2 * k1),
                   k3 = f(time + h / 2, s + h / 2 * k2), k4 = f(time + h, s + h * k3);
        s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    };
    for (int k = 0; k < steps; ++k) rk4(multipliers, x, k * h), rk4(reduced, y, k * h);
    const VecX qd = admissibleBasis(model, y.head(n)) * y.tail(y.size() - n);
    const double dq = (x.head(n) - y.head(n)).cwiseAbs().maxCoeff();
    const double dqd = (x.tail(n) - qd).cwiseAbs().maxCoeff();
    const double slip = std::fabs((nonholonomicJacobian(model, x.head(n)) * x.tail(n))(0));
    infof("after %.1f s: |q| differs by %.1e, |qd| by %.1e; the multipliers' motion slips by "
          "%.1e m/s",
          T, dq, dqd, slip);
    VERIFY(dq < 1e-9 && dqd < 1e-9);
    VERIFY(slip < 1e-9);
}

// scenes/puma_diffdrive_tipover.json: without the stability rows the optimum's ZMP leaves the
// support polygon; with them the margin holds at every node and on the 20x grid to 1 mm, and the
// load is lower. The margin at the nodes is the ZMP the result's own wrench gives.
MAXLOAD_TEST(tipOverRows) {
    Scenario sc = loadScenarioFile(scenePath("puma_diffdrive_tipover.json")).scenario;
    VERIFY(sc.stability.enabled);
    const IlpResult on = IlpSolver(sc).solve();
    sc.stability.enabled = false;
    const IlpResult off = IlpSolver(sc).solve();
    COMPARE(on.status, IlpStatus::Converged);
    COMPARE(off.status, IlpStatus::Converged);
    infof("without the rows: m_L %.6f kg, ZMP %.4f m inside at t = %.3f s (edge %d); with them: "
          "m_L %.6f kg, margin %.5f m at the nodes, %.5f m on the 20x grid",
          off.loadMass, off.stability.minMargin, off.stability.time, off.stability.edge,
          on.loadMass, on.stability.minMargin, on.stability.minMarginFine);
    VERIFY2(off.stability.minMargin < -0.01, "the optimum without the rows tips");
    const double margin = sc.stability.margin;
    VERIFY(on.stability.minMargin >= margin - 1e-6);
    VERIFY(on.stability.minMarginFine >= margin - 1e-3);
    VERIFY(on.loadMass < off.loadMass);
    VERIFY(on.tracking.executable);
    for (const FamilyCheck& c : on.constraints) VERIFY2(c.passed, c.family + " " + c.where);
    // the reported margin is the polygon's against the node's own ZMP
    const Trajectory& t = on.optimal;
    const int j = static_cast<int>(std::lround(on.stability.time / t.h()));
    const GroundWrench w =
        groundReaction(sc.model, t.q.col(j), t.qd.col(j), t.qdd.col(j), t.loadMass);
    const Eigen::Vector2d p = *zeroMomentPoint(w, 0.0);
    const auto poly = supportPolygonAt(sc, t.q.col(j));
    double inside = kInf;
    for (size_t e = 0; e < poly.size(); ++e) {
        const Eigen::Vector2d a = poly[e], d = poly[(e + 1) % poly.size()] - a;
        inside = std::min(inside, (p - a).dot(Eigen::Vector2d(-d.y(), d.x()).normalized()));
    }
    VERIFY2(std::fabs(inside - on.stability.minMargin) < 1e-12, str(inside));
}
