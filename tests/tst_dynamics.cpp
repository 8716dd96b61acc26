// Dynamics: recursive Newton-Euler (eq. 10) against an independent Lagrangian formulation
// written here from the energies; M symmetric positive definite; the exact derivatives of the
// state-space dynamics (eq. 11) against central finite differences; energy conservation.
// Run on the paper robot and on a random tree with prismatic and revolute joints.

#include "CoreTest.h"
#include "TestSupport.h"

#include "dynamics/Dynamics.h"
#include "dynamics/RigidBodyAlgorithms.h"
#include "kinematics/Kinematics.h"
#include "trajectory/InitialTrajectory.h"
#include "urdf/UrdfImporter.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <fstream>
#include <optional>
#include <unsupported/Eigen/AutoDiff>

using namespace maxload;
using namespace maxload::test;

namespace {

// ---- An independent formulation: Lagrange's equations from the kinetic and potential energy.
// Poses by 4x4 homogeneous transforms with Eigen's AngleAxis; Jacobians of every COM and of
// every body's orientation by forward-mode AD; M = sum m Jc^T Jc + Jw^T I Jw; the Christoffel
// terms from dM/dq by Richardson-extrapolated central differences.
// Fixed-size derivatives (up to 8 joints): constants then carry zero derivatives, which the
// dynamic-size AutoDiffScalar does not guarantee in mixed products.
using Deriv8 = Eigen::Matrix<double, 8, 1>;
using ADS = Eigen::AutoDiffScalar<Deriv8>;

template <typename T> using M4 = Eigen::Matrix<T, 4, 4>;

template <typename T>
std::vector<M4<T>> homogeneousPoses(const RobotModel& m, const Eigen::Matrix<T, -1, 1>& q) {
    std::vector<M4<T>> Tw(static_cast<size_t>(m.dof()));
    for (int i : m.topologicalOrder()) {
        const Joint& J = m.joint(i);
        M4<T> place = M4<T>::Identity();
        place.template topLeftCorner<3, 3>() = J.rotation.cast<T>();
        place.template topRightCorner<3, 1>() = J.origin.cast<T>();
        M4<T> motion = M4<T>::Identity();
        if (J.type == JointType::Revolute)
            motion.template topLeftCorner<3, 3>() =
                Eigen::AngleAxis<T>(q(i), J.axis.cast<T>()).toRotationMatrix();
        else
            motion.template topRightCorner<3, 1>() = J.axis.cast<T>() * q(i);
        const M4<T> parent =
            J.parent >= 0 ? Tw[static_cast<size_t>(J.parent)] : M4<T>(M4<T>::Identity());
        Tw[static_cast<size_t>(i)] = parent * place * motion;
    }
    return Tw;
}

struct Lagrange {
    const RobotModel& model;
    double mL;

    // Jacobians of body i's COM (3 x n) and angular velocity (3 x n), and of the tool point.
    void jacobians(const VecX& q, std::vector<MatX>& Jc, std::vector<MatX>& Jw,
                   std::vector<Mat3>& R, MatX& Jt) const {
        const int n = model.dof();
        Eigen::Matrix<ADS, -1, 1> qa(n);
        for (int i = 0; i < n; ++i) qa(i) = ADS(q(i), Deriv8::Unit(i));
        const auto Tw = homogeneousPoses<ADS>(model, qa);
        Jc.assign(static_cast<size_t>(n), MatX(3, n));
        Jw.assign(static_cast<size_t>(n), MatX(3, n));
        R.assign(static_cast<size_t>(n), Mat3());
        for (int i = 0; i < n; ++i) {
            const auto& T = Tw[static_cast<size_t>(i)];
            const Eigen::Matrix<ADS, 4, 1> c =
                T * model.joint(i).body.com.cast<ADS>().homogeneous();
            Mat3 Rv;
            for (int r = 0; r < 3; ++r)
                for (int k = 0; k < 3; ++k) Rv(r, k) = T(r, k).value();
            R[static_cast<size_t>(i)] = Rv;
            for (int k = 0; k < n; ++k) {
                for (int r = 0; r < 3; ++r)
                    Jc[static_cast<size_t>(i)](r, k) = c(r).derivatives()(k);
                Mat3 dR;
                for (int r = 0; r < 3; ++r)
                    for (int cc = 0; cc < 3; ++cc) dR(r, cc) = T(r, cc).derivatives()(k);
                const Mat3 W = dR * Rv.transpose(); // skew(omega_k)
                Jw[static_cast<size_t>(i)].col(k) = Vec3(W(2, 1), W(0, 2), W(1, 0));
            }
        }
        const auto& Tt = Tw[static_cast<size_t>(model.toolParent())];
        const Eigen::Matrix<ADS, 4, 1> p = Tt * model.toolPoint().cast<ADS>().homogeneous();
        Jt.resize(3, n);
        for (int k = 0; k < n; ++k)
            for (int r = 0; r < 3; ++r) Jt(r, k) = p(r).derivatives()(k);
    }

    MatX M(const VecX& q) const {
        std::vector<MatX> Jc, Jw;
        std::vector<Mat3> R;
        MatX Jt;
        jacobians(q, Jc, Jw, R, Jt);
        MatX out = mL * Jt.transpose() * Jt;
        for (int i = 0; i < model.dof(); ++i) {
            const auto& b = model.joint(i).body;
            const Mat3 Iw =
                R[static_cast<size_t>(i)] * b.inertia * R[static_cast<size_t>(i)].transpose();
            out += b.mass * Jc[static_cast<size_t>(i)].transpose() * Jc[static_cast<size_t>(i)] +
                   Jw[static_cast<size_t>(i)].transpose() * Iw * Jw[static_cast<size_t>(i)];
        }
        return out;
    }

    VecX G(const VecX& q) const { // dV/dq, V = -sum m g.c
        std::vector<MatX> Jc, Jw;
        std::vector<Mat3> R;
        MatX Jt;
        jacobians(q, Jc, Jw, R, Jt);
        VecX g = -mL * Jt.transpose() * model.gravity();
        for (int i = 0; i < model.dof(); ++i)
            g -=
                model.joint(i).body.mass * Jc[static_cast<size_t>(i)].transpose() * model.gravity();
        return g;
    }

    MatX dM(const VecX& q, int k) const { // Richardson extrapolation of central differences
        auto cd = [&](double h) {
            VecX qp = q, qm = q;
            qp(k) += h, qm(k) -= h;
            return MatX((M(qp) - M(qm)) / (2 * h));
        };
        const double h = 1e-3;
        return MatX((4 * cd(h / 2) - cd(h)) / 3); // Richardson: O(h^4)
    }

    VecX tau(const VecX& q, const VecX& qd, const VecX& qdd) const {
        const int n = model.dof();
        MatX Mdot = MatX::Zero(n, n);
        VecX dTdq(n);
        for (int k = 0; k < n; ++k) {
            const MatX dMk = dM(q, k);
            Mdot += dMk * qd(k);
            dTdq(k) = 0.5 * qd.dot(dMk * qd);
        }
        return M(q) * qdd + Mdot * qd - dTdq + G(q);
    }
};

RobotModel randomTree(unsigned seed) {
    RandomStates rs(seed);
    std::vector<Joint> js(5);
    const int parents[5] = {-1, 0, 1, 1, 3};
    for (int i = 0; i < 5; ++i) {
        Joint& J = js[static_cast<size_t>(i)];
        J.name = "j" + std::to_string(i);
        J.type = (i == 0 || i == 3) ? JointType::Prismatic : JointType::Revolute;
        J.parent = parents[i];
        J.origin = Vec3(rs.uniform(-0.3, 0.3), rs.uniform(-0.3, 0.3), rs.uniform(0, 0.5));
        J.rotation =
            Eigen::AngleAxisd(rs.uniform(-1, 1), Vec3(rs.q(3)).normalized()).toRotationMatrix();
        J.axis = Vec3(rs.q(3)).normalized();
        J.motor = {10, 1};
        J.body.mass = rs.uniform(1, 10);
        J.body.com = Vec3(rs.q(3)) * 0.3;
        Mat3 A = Mat3::Random() * 0.3;
        J.body.inertia = A * A.transpose() + 0.01 * Mat3::Identity();
    }
    RedundancyFunction g;
    g.name = "g";
    g.coefficients = VecX::Unit(5, 2);
    g.prescribed = 2;
    return RobotModel(js, 4, Vec3(0.1, 0.2, 0.3), Vec3(0, 0, -9.81), {g});
}

struct Sample {
    VecX q, qd, qdd;
    double mL;
};
Sample randomSample(int n, unsigned seed) {
    RandomStates rs(seed);
    return {rs.q(n) * 3.0, rs.q(n) * 2.0, rs.q(n) * 5.0, rs.uniform(0, 5)};
}

} // namespace

namespace {
Scenario sc = paperScenario();
RobotModel tree = randomTree(42);

/// The UR5 as its vendor's URDF describes it (../shared/robots, not part of this project), its
/// six joints on a fixed base, the tool at tool0, the elbow prescribed (as the paper's is, for
/// the state-space rows); none where the folder is absent.
std::optional<RobotModel> importedUr5() {
    const std::string path = std::string(MAXLOAD_SHARED_ROBOTS_DIR) + "/ur5_robot.urdf";
    if (!std::ifstream(path)) return std::nullopt;
    UrdfImportOptions o;
    o.baseLink = "base_link";
    o.toolLink = "tool0";
    const UrdfRobot r = importUrdfFile(path, o);
    RedundancyFunction elbow;
    elbow.name = "elbow";
    elbow.coefficients = VecX::Unit(static_cast<int>(r.joints.size()), 2);
    elbow.prescribed = 2; // elbow_joint, the file's third
    return RobotModel(r.joints, r.toolJoint, r.toolPoint, Vec3(0, 0, -9.81), {elbow});
}
const RobotModel& robot(int which) {
    if (which == 2) {
        // (imported at its first row, not before the suite: a failure ends that row only)
        static const std::optional<RobotModel> ur5 = importedUr5();
        if (!ur5)
            throw Skipped{"../shared/robots/ur5_robot.urdf is absent (the third-party "
                          "URDFs beside the project): the imported UR5's rows are skipped"};
        return *ur5;
    }
    return which == 0 ? sc.model : tree;
}
} // namespace

namespace {
struct StatesRow {
    int which;
    unsigned seed;
};
std::vector<Named<StatesRow>> statesRows() {
    std::vector<Named<StatesRow>> rows;
    for (unsigned s = 1; s <= 6; ++s) {
        rows.push_back({argf("paper robot, state %1", s), {0, s}});
        rows.push_back({argf("random tree, state %1", s), {1, s}});
        rows.push_back({argf("UR5 from its URDF, state %1", s), {2, s}});
    }
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(massMatrixSymmetricPositiveDefinite, StatesRow, (statesRows())) {
    const RobotModel& m = robot(row.which);
    const Sample s = randomSample(m.dof(), row.seed);
    // columns straight from Newton-Euler, before any symmetrization
    MatX raw(m.dof(), m.dof());
    for (int k = 0; k < m.dof(); ++k)
        raw.col(k) = inverseDynamics(m, s.q, VecX::Zero(m.dof()), VecX::Unit(m.dof(), k), s.mL) -
                     inverseDynamics(m, s.q, VecX::Zero(m.dof()), VecX::Zero(m.dof()), s.mL);
    VERIFY2(relErr(raw, raw.transpose()) < 1e-12, "M is symmetric");
    const VecX ev = Eigen::SelfAdjointEigenSolver<MatX>(massMatrix(m, s.q, s.mL)).eigenvalues();
    VERIFY2(ev.minCoeff() > 1e-6, argf("smallest eigenvalue %1", ev.minCoeff()));
}

MAXLOAD_DATA_TEST(newtonEulerAgainstLagrange, StatesRow, (statesRows())) {
    const RobotModel& m = robot(row.which);
    const Sample s = randomSample(m.dof(), row.seed);
    const Lagrange L{m, s.mL};
    const VecX ne = inverseDynamics(m, s.q, s.qd, s.qdd, s.mL);
    const VecX la = L.tau(s.q, s.qd, s.qdd);
    const double e = relErr(ne, la);
    // the imported UR5: 1e-10, the URDF issue's figure (a wrong frame or inertia of the
    // importer shows as O(1))
    VERIFY2(e < (row.which == 2 ? 1e-10 : 1e-8), argf("relative difference %1", e));
    VERIFY2(relErr(massMatrix(m, s.q, s.mL), L.M(s.q)) < 1e-12, "M against sum of Jacobian terms");
}

MAXLOAD_DATA_TEST(loadIsAffine, StatesRow, (statesRows())) {
    const RobotModel& m = robot(row.which);
    const Sample s = randomSample(m.dof(), row.seed);
    const VecX t0 = inverseDynamics(m, s.q, s.qd, s.qdd, 0.0);
    const VecX t1 = inverseDynamics(m, s.q, s.qd, s.qdd, s.mL);
    VERIFY(relErr(t1, t0 + s.mL * loadTorque(m, s.q, s.qd, s.qdd)) < 1e-13);
}

namespace {
/// Inverse dynamics with forward-mode derivatives in nd directions (q_i: direction i, qd_i:
/// direction n + i, where they fit), derivatives of type G.
template <class G> MatX differentiatedTorques(const RobotModel& m, const Sample& s, int nd) {
    using AD = Eigen::AutoDiffScalar<G>;
    const int n = m.dof();
    rb::VX<AD> q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) {
        q(i) = AD(s.q(i), G::Zero(nd)), qd(i) = AD(s.qd(i), G::Zero(nd));
        qdd(i) = AD(s.qdd(i), G::Zero(nd));
        if (i < nd) q(i).derivatives()(i) = 1.0;
        if (n + i < nd) qd(i).derivatives()(n + i) = 1.0;
    }
    const rb::VX<AD> tau = rb::inverseDynamics<AD>(m, q, qd, qdd, s.mL, true);
    MatX out(n, nd + 1);
    for (int i = 0; i < n; ++i) {
        out(i, 0) = tau(i).value();
        out.row(i).tail(nd) = tau(i).derivatives().head(nd).transpose();
    }
    return out;
}
} // namespace

// rb::withGradient's compile-time sizes run the same arithmetic as the run-time-sized gradient:
// the values and derivatives agree to the last bit, for every count it dispatches and beyond.
MAXLOAD_DATA_TEST(fixedSizeDerivativesBitIdentical, StatesRow, (statesRows())) {
    const RobotModel& m = robot(row.which);
    const Sample s = randomSample(m.dof(), row.seed);
    for (int nd = 1; nd <= 2 * m.dof(); ++nd) {
        const MatX dynamic = differentiatedTorques<rb::Gradient>(m, s, nd);
        MatX dispatched;
        rb::withGradient(
            nd, [&](auto g) { dispatched = differentiatedTorques<decltype(g)>(m, s, nd); });
        VERIFY2(dispatched.cwiseEqual(dynamic).all(), argf("%1 directions", nd));
    }
}

MAXLOAD_DATA_TEST(derivativesAgainstFiniteDifferences, StatesRow, (statesRows())) {
    const RobotModel& m = robot(row.which);
    const StateSpaceDynamics dyn(m);
    const int nf = dyn.freeCount(), np = dyn.prescribedCount();
    COMPARE(np, 1);
    RandomStates rs(row.seed + 100);
    const Sample s = randomSample(m.dof(), row.seed);
    VecX x(2 * nf);
    x << dyn.freePart(s.q), dyn.freePart(s.qd);
    const VecX tau = rs.q(nf) * 10.0;
    const PrescribedSample p{dyn.prescribedPart(s.q), dyn.prescribedPart(s.qd),
                             dyn.prescribedPart(s.qdd)};
    const auto L = dyn.linearize(x, tau, s.mL, p);

    auto f = [&](const VecX& xx, const VecX& tt, double mm) {
        return dyn.acceleration(xx, tt, mm, p);
    };
    auto tauP = [&](const VecX& xx, const VecX& tt, double mm) {
        return dyn.prescribedPart(dyn.jointTorques(xx, f(xx, tt, mm), mm, p));
    };
    VERIFY(relErr(L.f, f(x, tau, s.mL)) < 1e-14);
    VERIFY(relErr(L.tauP, tauP(x, tau, s.mL)) < 1e-12);

    const double h = 1e-6;
    MatX fx(nf, 2 * nf), px(np, 2 * nf);
    for (int k = 0; k < 2 * nf; ++k) {
        VecX xp = x, xm = x;
        xp(k) += h, xm(k) -= h;
        fx.col(k) = (f(xp, tau, s.mL) - f(xm, tau, s.mL)) / (2 * h);
        px.col(k) = (tauP(xp, tau, s.mL) - tauP(xm, tau, s.mL)) / (2 * h);
    }
    MatX fu(nf, nf), pu(np, nf);
    for (int k = 0; k < nf; ++k) {
        VecX tp = tau, tm = tau;
        tp(k) += h, tm(k) -= h;
        fu.col(k) = (f(x, tp, s.mL) - f(x, tm, s.mL)) / (2 * h);
        pu.col(k) = (tauP(x, tp, s.mL) - tauP(x, tm, s.mL)) / (2 * h);
    }
    const VecX fm = (f(x, tau, s.mL + h) - f(x, tau, s.mL - h)) / (2 * h);
    const VecX pm = (tauP(x, tau, s.mL + h) - tauP(x, tau, s.mL - h)) / (2 * h);
    const double tol = 1e-6;
    VERIFY2(relErr(L.dfdx, fx) < tol, argf("df/dX %1", relErr(L.dfdx, fx)));
    VERIFY2(relErr(L.dfdtau, fu) < tol, argf("df/dtau %1", relErr(L.dfdtau, fu)));
    VERIFY2(relErr(L.dfdm, fm) < tol, argf("df/dm_L %1", relErr(L.dfdm, fm)));
    VERIFY2(relErr(L.dtauPdx, px) < tol, argf("dtau_p/dX %1", relErr(L.dtauPdx, px)));
    VERIFY2(relErr(L.dtauPdtau, pu) < tol, "dtau_p/dtau");
    VERIFY2(relErr(L.dtauPdm, pm) < tol, "dtau_p/dm_L");
}

namespace {
struct EnergyConservedRow {
    int which;
};
} // namespace

MAXLOAD_DATA_TEST(energyConserved, EnergyConservedRow,
                  {{"paper robot", {0}}, {"random tree", {1}}}) {
    // Torque-free and gravity-free, all joints free: T = 1/2 qd^T M qd must stay constant.
    const RobotModel& src = robot(row.which);
    const RobotModel m(src.joints(), src.toolParent(), src.toolPoint(), Vec3::Zero(), {});
    const int n = m.dof();
    const Sample s = randomSample(n, 5);
    const double mL = 2.0;
    VecX q = s.q, qd = s.qd;
    const VecX zero = VecX::Zero(n);
    const double E0 = kineticEnergy(m, q, qd, mL);
    const double dt = 1e-3;
    auto acc = [&](const VecX& qq, const VecX& vv) { return forwardDynamics(m, qq, vv, zero, mL); };
    for (int k = 0; k < 1000; ++k) { // RK4 over 1 s
        const VecX a1 = acc(q, qd);
        const VecX a2 = acc(q + dt / 2 * qd, qd + dt / 2 * a1);
        const VecX a3 = acc(q + dt / 2 * (qd + dt / 2 * a1), qd + dt / 2 * a2);
        const VecX a4 = acc(q + dt * (qd + dt / 2 * a2), qd + dt * a3);
        const VecX v2 = qd + dt / 2 * a1, v3 = qd + dt / 2 * a2, v4 = qd + dt * a3;
        q += dt / 6 * (qd + 2 * v2 + 2 * v3 + v4);
        qd += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    }
    const double drift = std::fabs(kineticEnergy(m, q, qd, mL) - E0) / E0;
    VERIFY2(drift < 1e-8, argf("relative energy drift %1 over 1 s", drift));
    // with gravity back: T + V conserved too
    const RobotModel mg(src.joints(), src.toolParent(), src.toolPoint(), Vec3(0, 0, -9.81), {});
    q = s.q, qd = s.qd;
    const double H0 = kineticEnergy(mg, q, qd, mL) + potentialEnergy(mg, q, mL);
    auto accg = [&](const VecX& qq, const VecX& vv) {
        return forwardDynamics(mg, qq, vv, zero, mL);
    };
    for (int k = 0; k < 1000; ++k) {
        const VecX a1 = accg(q, qd), v1 = qd;
        const VecX v2 = qd + dt / 2 * a1, a2 = accg(q + dt / 2 * v1, v2);
        const VecX v3 = qd + dt / 2 * a2, a3 = accg(q + dt / 2 * v2, v3);
        const VecX v4 = qd + dt * a3, a4 = accg(q + dt * v3, v4);
        q += dt / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
        qd += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    }
    const double H1 = kineticEnergy(mg, q, qd, mL) + potentialEnergy(mg, q, mL);
    VERIFY2(std::fabs(H1 - H0) / std::max(1.0, std::fabs(H0)) < 1e-8,
            "T + V conserved with gravity");
}

MAXLOAD_TEST(staticGravityTorques) {
    // docs/model.md: at the start pose, gravity alone needs about 11.8 N·m at the elbow.
    const Trajectory t = initialTrajectory(sc);
    const VecX zero = VecX::Zero(4);
    const VecX g = inverseDynamics(sc.model, t.q.col(0), zero, zero, 0.0);
    VERIFY2(std::fabs(g(2) - 11.8) < 0.05, argf("elbow %1 N·m", g(2)));
    COMPARE(g(0), 0.0); // waist axis is vertical
    COMPARE(g(3), 0.0); // track is horizontal
}

MAXLOAD_TEST_MAIN("TstDynamics")
