// Kinematics: forward kinematics against eq. (51) of the paper, J and J_a against finite
// differences, det(J_a) against eq. (52), IK against resolved-rate integration (eq. 8).

#include "CoreTest.h"
#include "TestSupport.h"

#include "kinematics/Kinematics.h"
#include "trajectory/InitialTrajectory.h"

#include <cmath>
#include <numbers>

using namespace maxload;
using namespace maxload::test;

namespace {
// eq. (51) with the conventions of docs/model.md (l = 0.5, h = 0): written out independently.
Vec3 paperTool(const VecX& q) {
    const double l = 0.5, t0 = q(0), t1 = q(1), t2 = q(2), xb = q(3);
    const double r = l * (std::sin(t1) + std::sin(t1 + t2));
    return {xb + r * std::cos(t0), r * std::sin(t0), l * (std::cos(t1) + std::cos(t1 + t2))};
}
double paperDet(const VecX& q) {
    const double S = std::sin(q(1)) + std::sin(q(1) + q(2));
    return 0.25 * std::cos(q(0)) * S * S; // eq. (52) with the l^2 the paper drops
}
} // namespace

namespace {
const Scenario& paper() {
    static const Scenario sc = paperScenario();
    return sc;
}
} // namespace

MAXLOAD_TEST(modelPoses) {
    const Scenario& sc = paper();
    // The start and goal poses of docs/model.md, on the cos(theta0) < 0 branch
    const Trajectory t = initialTrajectory(sc);
    VecX qs(4), qg(4);
    qs << 4.14221, 0.50828, -2.35619, 0.37176;
    qg << 4.05462, -0.09268, -1.88496, 0.99098;
    VERIFY2((t.q.col(0) - qs).cwiseAbs().maxCoeff() < 1e-5, "start pose");
    VERIFY2((t.q.col(t.points) - qg).cwiseAbs().maxCoeff() < 1e-5, "goal pose");
    VERIFY(std::cos(t.q(0, 0)) < 0);
    VERIFY(augmentedJacobianDeterminant(sc.model, t.q.col(0)) < 0);
}

MAXLOAD_TEST(forwardKinematics) {
    const Scenario& sc = paper();
    RandomStates rs(7);
    for (int k = 0; k < 50; ++k) {
        const VecX q = rs.q(4) * 3.0;
        VERIFY((toolPosition(sc.model, q) - paperTool(q)).norm() < 1e-14);
    }
}

MAXLOAD_TEST(jacobianAgainstFiniteDifferences) {
    const Scenario& sc = paper();
    RandomStates rs(11);
    for (int k = 0; k < 20; ++k) {
        const VecX q = rs.q(4) * 3.0;
        const MatX J = toolJacobian(sc.model, q);
        MatX Jfd(3, 4);
        const double h = 1e-6;
        for (int i = 0; i < 4; ++i) {
            VecX qp = q, qm = q;
            qp(i) += h, qm(i) -= h;
            Jfd.col(i) = (toolPosition(sc.model, qp) - toolPosition(sc.model, qm)) / (2 * h);
        }
        VERIFY2(relErr(J, Jfd) < 1e-9, str(relErr(J, Jfd)));
    }
}

MAXLOAD_TEST(augmentedJacobianAndDeterminant) {
    const Scenario& sc = paper();
    RandomStates rs(13);
    for (int k = 0; k < 50; ++k) {
        const VecX q = rs.q(4) * 3.0;
        const MatX Ja = augmentedJacobian(sc.model, q);
        // the beta row: d(pi + theta2)/dq
        VERIFY((Ja.row(3) - Eigen::RowVector4d(0, 0, 1, 0)).norm() == 0.0);
        MatX Jfd(4, 4);
        const double h = 1e-6;
        for (int i = 0; i < 4; ++i) {
            VecX qp = q, qm = q;
            qp(i) += h, qm(i) -= h;
            Jfd.col(i).head(3) = (paperTool(qp) - paperTool(qm)) / (2 * h);
            Jfd(3, i) =
                (redundancyValues(sc.model, qp)(0) - redundancyValues(sc.model, qm)(0)) / (2 * h);
        }
        VERIFY2(relErr(Ja, Jfd) < 1e-9, "J_a against finite differences of eq. (51)");
        const double d = augmentedJacobianDeterminant(sc.model, q);
        VERIFY2(std::fabs(d - paperDet(q)) < 1e-13, str(d, " vs ", paperDet(q)));
    }
    // the two singular families of the paper, and what each loses
    VecX q(4);
    q << std::numbers::pi / 2, 0.3, -0.8, 0.5; // base: cos(theta0) = 0
    VERIFY(std::fabs(augmentedJacobianDeterminant(sc.model, q)) < 1e-15);
    SingularityDirection d = singularityDirection(sc.model, q);
    VERIFY(d.smallestSingularValue < 1e-12);
    COMPARE(d.joints.size(), size_t(2)); // columns of theta0 and x_b are multiples
    COMPARE(d.kind, std::string("base"));
    VERIFY(std::count(d.joints.begin(), d.joints.end(), 3) == 1 &&
           std::count(d.joints.begin(), d.joints.end(), 0) == 1);
    q << 4.0, 0.4, -0.8, 0.5; // arm: sin(theta1) + sin(theta1 + theta2) = 0
    VERIFY(std::fabs(augmentedJacobianDeterminant(sc.model, q)) < 1e-15);
    d = singularityDirection(sc.model, q);
    COMPARE(d.joints, std::vector<int>{0}); // the first column vanishes
    COMPARE(d.kind, std::string("arm"));
    COMPARE(d.text, std::string("the null motion moves theta0"));
}

// The base a scene implies without a base section: the prismatic joints at the root and those
// they carry are a rail; an arm with none stands fixed.
MAXLOAD_TEST(impliedBase) {
    const RobotModel& paperModel = paper().model;
    VERIFY(paperModel.base().kind == BaseKind::Rail);
    COMPARE(paperModel.base().joints, std::vector<int>{paperModel.jointIndex("x_b")});
    const RobotModel planar =
        loadScenarioFile(scenePath("puma_wrist_planar_base.json")).scenario.model;
    VERIFY(planar.base().kind == BaseKind::Rail);
    COMPARE(planar.base().joints,
            (std::vector<int>{planar.jointIndex("y_b"), planar.jointIndex("x_b")}));
    // without x_b the waist is the root: a revolute joint, so the arm stands fixed
    std::vector<Joint> arm(paperModel.joints().begin(), paperModel.joints().begin() + 3);
    arm[0].parent = -1;
    const BaseDescription fixed = impliedBase(arm);
    VERIFY(fixed.kind == BaseKind::Fixed);
    VERIFY(fixed.joints.empty());
    COMPARE(std::string(baseKindName(BaseKind::Rail)), std::string("rail"));
}

MAXLOAD_TEST(jacobianDot) {
    const Scenario& sc = paper();
    // Jdot qd against the finite difference of J(q + qd dt) qd
    RandomStates rs(17);
    for (int k = 0; k < 20; ++k) {
        const VecX q = rs.q(4) * 3.0, qd = rs.q(4);
        const double h = 1e-6;
        const Vec3 fd =
            (toolJacobian(sc.model, q + h * qd) * qd - toolJacobian(sc.model, q - h * qd) * qd) /
            (2 * h);
        VERIFY((toolJacobianDotTimesRate(sc.model, q, qd) - fd).norm() < 1e-8);
    }
}

MAXLOAD_TEST(inverseKinematicsBranches) {
    const Scenario& sc = paper();
    VecX xz(1);
    xz << sc.task.redundancyStart[0];
    VecX seedA(4), seedB(4);
    seedA << 4.1, 0.5, -2.356, 0.37; // cos(theta0) < 0
    seedB << 1.0, 0.5, -2.356, 0.9;  // the other branch, theta0 + pi
    const IkResult a = inverseKinematics(sc.model, sc.task.start, xz, seedA);
    const IkResult b = inverseKinematics(sc.model, sc.task.start, xz, seedB);
    VERIFY(a.converged && b.converged);
    VERIFY((toolPosition(sc.model, a.q) - sc.task.start).norm() < 1e-12);
    VERIFY((toolPosition(sc.model, b.q) - sc.task.start).norm() < 1e-12);
    VERIFY(std::cos(a.q(0)) < 0);
    VERIFY(std::cos(b.q(0)) > 0);
    // same reach r, so the same sin(theta0) = y / r and opposite cos(theta0): mirrored about
    // the track's normal, with the base elsewhere
    VERIFY(std::fabs(std::sin(a.q(0)) - std::sin(b.q(0))) < 1e-9);
    VERIFY(std::fabs(std::cos(a.q(0)) + std::cos(b.q(0))) < 1e-9);
    VERIFY(std::fabs(a.q(3) - b.q(3)) > 0.1); // different base positions
}

MAXLOAD_TEST(ikAgainstResolvedRateIntegration) {
    const Scenario& sc = paper();
    // Integrate eq. (8) along the straight line with the cubic law (RK4, 4000 steps) from the
    // start pose; it must arrive at the IK solution of the goal on the same branch.
    const Trajectory t = initialTrajectory(sc);
    const double T = sc.task.duration;
    const Vec3 dx = sc.task.goal - sc.task.start;
    const double db = sc.task.redundancyEnd[0] - sc.task.redundancyStart[0];
    auto rate = [&](double time, const VecX& q) {
        const TimeLawValue s = evaluateTimeLaw(TimeLaw::Cubic, time / T);
        VecX xzd(1);
        xzd << db * s.ds / T;
        return resolvedRates(sc.model, q, dx * s.ds / T, xzd);
    };
    VecX q = t.q.col(0);
    const int N = 4000;
    const double H = T / N;
    double worstNode = 0.0;
    for (int k = 0; k < N; ++k) {
        const double tk = k * H;
        const VecX k1 = rate(tk, q), k2 = rate(tk + H / 2, q + H / 2 * k1);
        const VecX k3 = rate(tk + H / 2, q + H / 2 * k2), k4 = rate(tk + H, q + H * k3);
        q += H / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        if ((k + 1) % (N / sc.task.points) == 0) {
            const int j = (k + 1) / (N / sc.task.points);
            worstNode = std::max(worstNode, (q - t.q.col(j)).cwiseAbs().maxCoeff());
        }
    }
    VERIFY2(worstNode < 1e-9, str("max |q_integrated - q_IK| at the nodes: ", worstNode));
    VERIFY((toolPosition(sc.model, q) - sc.task.goal).norm() < 1e-9);
}

MAXLOAD_TEST(initialTrajectoryOnTheLine) {
    const Scenario& sc = paper();
    const Trajectory t = initialTrajectory(sc);
    for (int j = 0; j <= t.points; ++j) {
        const double s = evaluateTimeLaw(TimeLaw::Cubic, double(j) / t.points).s;
        const Vec3 expect = sc.task.start + s * (sc.task.goal - sc.task.start);
        VERIFY((toolPosition(sc.model, t.q.col(j)) - expect).norm() < 1e-12);
        VERIFY(std::fabs(redundancyValues(sc.model, t.q.col(j))(0) -
                         (sc.task.redundancyStart[0] +
                          s * (sc.task.redundancyEnd[0] - sc.task.redundancyStart[0]))) < 1e-12);
    }
    COMPARE(t.qd.col(0).norm(), 0.0);
    VERIFY(t.qd.col(t.points).norm() < 1e-14);
    const SingularityReport sr = singularityReport(sc, t);
    VERIFY(sr.nearNodes.empty());
    VERIFY(sr.detJa.maxCoeff() < 0); // one branch throughout
}

MAXLOAD_TEST_MAIN("TstKinematics")
