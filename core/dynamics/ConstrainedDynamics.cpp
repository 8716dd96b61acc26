#include "dynamics/ConstrainedDynamics.h"

#include "dynamics/Dynamics.h"
#include "dynamics/RigidBodyAlgorithms.h"
#include "kinematics/Kinematics.h"

#include <Eigen/Dense>
#include <cmath>

namespace maxload {

namespace {

bool wheeled(const RobotModel& model) {
    return model.base().kind == BaseKind::DifferentialDrive;
}

/// The wheels' columns of B and their derivative by phi: speed omega = B_w^T qd.
struct WheelColumns {
    MatX B, dBdphi; ///< n x 2
};
WheelColumns wheelColumns(const RobotModel& model, double phi) {
    const DifferentialDrive& w = model.base().drive;
    const double r = w.wheelRadius, half = 0.5 * w.trackWidth, c = std::cos(phi), s = std::sin(phi);
    WheelColumns W{MatX::Zero(model.dof(), 2), MatX::Zero(model.dof(), 2)};
    for (int k = 0; k < 2; ++k) {
        const double side = k == 0 ? -1.0 : 1.0; // left: v - b/2 phi', right: v + b/2 phi'
        W.B(w.x, k) = c / r, W.B(w.y, k) = s / r, W.B(w.phi, k) = side * half / r;
        W.dBdphi(w.x, k) = -s / r, W.dBdphi(w.y, k) = c / r;
    }
    return W;
}

/// The wheels' columns of S and their derivative by phi: the base's rates of a unit wheel
/// speed, v = r (omega_L + omega_R) / 2, phi' = r (omega_R - omega_L) / b, and the reference
/// point's lateral speed d phi' (the constraint).
WheelColumns wheelBasis(const RobotModel& model, double phi) {
    const DifferentialDrive& w = model.base().drive;
    const double r = w.wheelRadius, b = w.trackWidth, d = w.axleOffset, c = std::cos(phi),
                 s = std::sin(phi);
    WheelColumns W{MatX::Zero(model.dof(), 2), MatX::Zero(model.dof(), 2)};
    for (int k = 0; k < 2; ++k) {
        const double dv = 0.5 * r, dphi = (k == 0 ? -1.0 : 1.0) * r / b;
        // x' = v cos - d phi' sin, y' = v sin + d phi' cos
        W.B(w.x, k) = dv * c - d * dphi * s, W.B(w.y, k) = dv * s + d * dphi * c;
        W.B(w.phi, k) = dphi;
        W.dBdphi(w.x, k) = -dv * s - d * dphi * c, W.dBdphi(w.y, k) = dv * c - d * dphi * s;
    }
    return W;
}

} // namespace

namespace {
/// A matrix over the actuators: the wheels' two columns, then a unit column per joint with a
/// motor of its own (B and S agree on those).
MatX actuatorColumns(const RobotModel& model, WheelColumns (*wheels)(const RobotModel&, double),
                     const VecX& q) {
    const Actuators& a = model.actuators();
    MatX A = MatX::Zero(model.dof(), a.count());
    if (a.wheels) A.leftCols(2) = wheels(model, q(model.base().drive.phi)).B;
    for (size_t k = 0; k < a.joints.size(); ++k) A(a.joints[k], a.wheels + int(k)) = 1.0;
    return A;
}
} // namespace

MatX actuationMap(const RobotModel& model, const VecX& q) {
    return actuatorColumns(model, wheelColumns, q);
}

MatX admissibleBasis(const RobotModel& model, const VecX& q) {
    return actuatorColumns(model, wheelBasis, q);
}

MatX admissibleBasisByHeading(const RobotModel& model, const VecX& q) {
    MatX dS = MatX::Zero(model.dof(), model.actuators().count());
    if (wheeled(model)) dS.leftCols(2) = wheelBasis(model, q(model.base().drive.phi)).dBdphi;
    return dS;
}

VecX admissibleBasisRate(const RobotModel& model, const VecX& q, const VecX& nu) {
    VecX r = VecX::Zero(model.dof());
    if (!wheeled(model)) return r;
    const WheelColumns W = wheelBasis(model, q(model.base().drive.phi));
    const double phiDot = W.B.row(model.base().drive.phi).dot(nu.head(2));
    return W.dBdphi * nu.head(2) * phiDot;
}

VecX quasiVelocities(const RobotModel& model, const VecX& q, const VecX& qd) {
    return actuationMap(model, q).transpose() * qd;
}

VecX actuatorSpeeds(const RobotModel& model, const VecX& q, const VecX& qd) {
    return wheeled(model) ? quasiVelocities(model, q, qd) : qd;
}

VecX actuatorAccelerations(const RobotModel& model, const VecX& q, const VecX& qd,
                           const VecX& qdd) {
    if (!wheeled(model)) return qdd;
    const int phi = model.base().drive.phi;
    VecX nuDot = actuationMap(model, q).transpose() * qdd;
    nuDot.head(2) += qd(phi) * wheelColumns(model, q(phi)).dBdphi.transpose() * qd;
    return nuDot;
}

VecX actuatorTorques(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                     double loadMass) {
    if (!wheeled(model)) return inverseDynamics(model, q, qd, qdd, loadMass);
    VecX u = admissibleBasis(model, q).transpose() * inverseDynamics(model, q, qd, qdd, loadMass);
    u.head(2) += model.base().drive.wheelInertia * actuatorAccelerations(model, q, qd, qdd).head(2);
    return u;
}

VecX actuatorLoadTorques(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd) {
    if (!wheeled(model)) return loadTorque(model, q, qd, qdd);
    return admissibleBasis(model, q).transpose() * loadTorque(model, q, qd, qdd);
}

namespace {
/// M_r and S^T (M Sdot nu + C) of the reduced form.
struct ReducedTerms {
    MatX Mr;
    VecX bias;
};
ReducedTerms reducedTerms(const RobotModel& model, const VecX& q, const VecX& nu, double loadMass) {
    const MatX S = admissibleBasis(model, q);
    const VecX qd = S * nu;
    const MatX M = massMatrix(model, q, loadMass);
    ReducedTerms t{S.transpose() * M * S, S.transpose() * (M * admissibleBasisRate(model, q, nu) +
                                                           biasForces(model, q, qd, loadMass))};
    if (wheeled(model))
        t.Mr.topLeftCorner(2, 2).diagonal().array() += model.base().drive.wheelInertia;
    return t;
}
} // namespace

VecX reducedForwardDynamics(const RobotModel& model, const VecX& q, const VecX& nu, const VecX& u,
                            double loadMass) {
    const ReducedTerms t = reducedTerms(model, q, nu, loadMass);
    return t.Mr.ldlt().solve(u - t.bias);
}

VecX reducedInverseDynamics(const RobotModel& model, const VecX& q, const VecX& nu,
                            const VecX& nuDot, double loadMass) {
    const ReducedTerms t = reducedTerms(model, q, nu, loadMass);
    return t.Mr * nuDot + t.bias;
}

ConstrainedAcceleration constrainedForwardDynamics(const RobotModel& model, const VecX& q,
                                                   const VecX& qd, const VecX& u, double loadMass) {
    const int n = model.dof(), c = model.base().constraintCount();
    MatX M = massMatrix(model, q, loadMass);
    VecX h = biasForces(model, q, qd, loadMass);
    if (wheeled(model)) { // the wheels' spin, 1/2 I_w |B^T qd|^2, by Lagrange's equations
        const DifferentialDrive& w = model.base().drive;
        const WheelColumns W = wheelColumns(model, q(w.phi));
        const double Iw = w.wheelInertia, phiDot = qd(w.phi);
        const VecX omega = W.B.transpose() * qd, omegaPhi = W.dBdphi.transpose() * qd;
        M += Iw * W.B * W.B.transpose();
        h += Iw * phiDot * (W.dBdphi * omega + W.B * omegaPhi); // d/dt(B B^T) qd
        h(w.phi) -= Iw * omega.dot(omegaPhi);                   // - dT/dphi
    }
    const MatX Jc = nonholonomicJacobian(model, q);
    MatX K = MatX::Zero(n + c, n + c);
    K.topLeftCorner(n, n) = M;
    K.topRightCorner(n, c) = -Jc.transpose();
    K.bottomLeftCorner(c, n) = Jc;
    VecX rhs(n + c);
    rhs << actuationMap(model, q) * u - h, -nonholonomicJacobianDotTimesRate(model, q, qd);
    const VecX sol = K.partialPivLu().solve(rhs);
    return {sol.head(n), sol.tail(c)};
}

double constrainedKineticEnergy(const RobotModel& model, const VecX& q, const VecX& qd,
                                double loadMass) {
    double T = kineticEnergy(model, q, qd, loadMass);
    if (wheeled(model)) {
        const VecX omega = wheelColumns(model, q(model.base().drive.phi)).B.transpose() * qd;
        T += 0.5 * model.base().drive.wheelInertia * omega.squaredNorm();
    }
    return T;
}

MatX reducedMassMatrix(const RobotModel& model, const VecX& q, double loadMass) {
    const MatX S = admissibleBasis(model, q);
    MatX Mr = S.transpose() * massMatrix(model, q, loadMass) * S;
    if (wheeled(model))
        Mr.topLeftCorner(2, 2).diagonal().array() += model.base().drive.wheelInertia;
    return Mr;
}

namespace {
/// qd = S nu and qdd = S nu' + Sdot nu in any scalar (S depends on phi alone).
template <typename T>
void admissibleMotion(const RobotModel& model, const Actuators& a, const rb::VX<T>& q,
                      const rb::VX<T>& nu, const rb::VX<T>& nuDot, rb::VX<T>& qd, rb::VX<T>& qdd) {
    using std::cos;
    using std::sin;
    const int n = model.dof();
    qd = rb::VX<T>::Zero(n), qdd = rb::VX<T>::Zero(n);
    for (size_t k = 0; k < a.joints.size(); ++k) {
        qd(a.joints[k]) = nu(a.wheels + int(k));
        qdd(a.joints[k]) = nuDot(a.wheels + int(k));
    }
    if (!a.wheels) return;
    const DifferentialDrive& w = model.base().drive;
    const double r = w.wheelRadius, b = w.trackWidth, d = w.axleOffset;
    const T c = cos(q(w.phi)), s = sin(q(w.phi));
    const T v = 0.5 * r * (nu(0) + nu(1)), phid = r / b * (nu(1) - nu(0));
    const T vd = 0.5 * r * (nuDot(0) + nuDot(1)), phidd = r / b * (nuDot(1) - nuDot(0));
    // x' = v cos - d phi' sin, y' = v sin + d phi' cos, and their time derivatives
    qd(w.x) = v * c - d * phid * s, qd(w.y) = v * s + d * phid * c, qd(w.phi) = phid;
    qdd(w.x) = vd * c - d * phidd * s - (v * s + d * phid * c) * phid;
    qdd(w.y) = vd * s + d * phidd * c + (v * c - d * phid * s) * phid;
    qdd(w.phi) = phidd;
}

/// S^T tau in any scalar.
template <typename T>
rb::VX<T> projected(const RobotModel& model, const Actuators& a, const rb::VX<T>& q,
                    const rb::VX<T>& tau) {
    using std::cos;
    using std::sin;
    rb::VX<T> u(a.count());
    for (size_t k = 0; k < a.joints.size(); ++k) u(a.wheels + int(k)) = tau(a.joints[k]);
    if (!a.wheels) return u;
    const DifferentialDrive& w = model.base().drive;
    const double r = w.wheelRadius, b = w.trackWidth, d = w.axleOffset;
    const T c = cos(q(w.phi)), s = sin(q(w.phi));
    for (int k = 0; k < 2; ++k) { // the columns of S (wheelBasis)
        const double dv = 0.5 * r, dphi = (k == 0 ? -1.0 : 1.0) * r / b;
        u(k) = (dv * c - d * dphi * s) * tau(w.x) + (dv * s + d * dphi * c) * tau(w.y) +
               dphi * tau(w.phi);
    }
    return u;
}
} // namespace

ReducedInverseDynamics reducedInverseDynamicsWithDerivatives(const RobotModel& model, const VecX& q,
                                                             const VecX& nu, const VecX& nuDot,
                                                             double loadMass) {
    const Actuators& a = model.actuators();
    const int n = model.dof(), nv = a.count(), nd = n + nv;
    ReducedInverseDynamics R{VecX(nv), MatX(nv, n), MatX(nv, nv), VecX()};
    rb::withGradient(nd, [&](auto gradient) {
        using G = decltype(gradient);
        using AD = Eigen::AutoDiffScalar<G>;
        rb::VX<AD> qa(n), nua(nv), nuda(nv);
        for (int i = 0; i < n; ++i) qa(i) = AD(q(i), G::Unit(nd, i));
        for (int k = 0; k < nv; ++k) {
            nua(k) = AD(nu(k), G::Unit(nd, n + k));
            nuda(k) = AD(nuDot(k), G::Zero(nd));
        }
        rb::VX<AD> qda, qdda;
        admissibleMotion<AD>(model, a, qa, nua, nuda, qda, qdda);
        const rb::VX<AD> ua = projected<AD>(
            model, a, qa, rb::inverseDynamics<AD>(model, qa, qda, qdda, loadMass, true));
        for (int k = 0; k < nv; ++k) {
            R.u(k) = ua(k).value();
            R.dudq.row(k) = ua(k).derivatives().head(n).transpose();
            R.dudnu.row(k) = ua(k).derivatives().segment(n, nv).transpose();
        }
    });
    if (a.wheels) R.u.head(2) += model.base().drive.wheelInertia * nuDot.head(2);
    // the load's share: S^T of the torques a unit mass at the tool needs
    rb::VX<double> qd, qdd;
    admissibleMotion<double>(model, a, q, nu, nuDot, qd, qdd);
    R.dudm = projected<double>(model, a, q, loadTorque(model, q, qd, qdd));
    return R;
}

} // namespace maxload
