#pragma once
// Recursive rigid-body algorithms on the joint tree, templated on the scalar so that the same
// code gives values (double) and exact derivatives (forward-mode automatic differentiation).
//
// Recursive Newton-Euler (Luh, Walker, Paul) in world coordinates: a forward pass of joint
// frame poses, angular velocities/accelerations and the velocity/acceleration of each joint
// frame origin; a backward pass of the force and moment each joint transmits. Gravity enters
// as an upward acceleration of the world (-g). The result is eq. (10),
// tau = M(q, m_L) qdd + C(q, qd, m_L), evaluated without forming M or C.

#include "model/RobotModel.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

namespace maxload::rb {

template <typename T> using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T> using M3 = Eigen::Matrix<T, 3, 3>;
template <typename T> using VX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// Derivative vector with fixed capacity (no heap traffic): 2 * kMaxJoints directions.
using Gradient = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 32, 1>;
using AD = Eigen::AutoDiffScalar<Gradient>;

template <typename T> struct FrameState {
    M3<T> R;     ///< orientation of the joint frame (after the joint motion) in the world
    V3<T> p;     ///< origin of the joint frame, world
    V3<T> a;     ///< joint axis, world
    V3<T> w, dw; ///< angular velocity and acceleration of the body, world
    V3<T> v, dv; ///< velocity and acceleration of the frame origin p, world
};

inline Mat3 skew(const Vec3& k) {
    Mat3 K;
    K << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
    return K;
}

/// Rotation by angle about a fixed unit axis (Rodrigues).
template <typename T> M3<T> axisRotation(const Vec3& axis, const T& angle) {
    using std::cos;
    using std::sin;
    const Mat3 K = skew(axis);
    const Mat3 K2 = K * K;
    const T s = sin(angle), c = cos(angle);
    M3<T> R;
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            R(r, col) = T((r == col) ? 1.0 : 0.0) + s * K(r, col) + (T(1.0) - c) * K2(r, col);
    return R;
}

template <typename T> V3<T> lift(const Vec3& v) {
    return v.template cast<T>();
}

/// Forward pass: poses, velocities and accelerations of every joint frame.
/// baseAcc is the acceleration given to the world (use -g to include gravity).
template <typename T>
void forwardPass(const RobotModel& model, const VX<T>& q, const VX<T>& qd, const VX<T>& qdd,
                 const V3<T>& baseAcc, std::vector<FrameState<T>>& out) {
    out.resize(static_cast<size_t>(model.dof()));
    const V3<T> zero = V3<T>::Zero();
    for (int i : model.topologicalOrder()) {
        const Joint& J = model.joint(i);
        const bool hasParent = J.parent >= 0;
        const FrameState<T>* P = hasParent ? &out[static_cast<size_t>(J.parent)] : nullptr;
        const M3<T> Rp = hasParent ? P->R : M3<T>::Identity();
        const V3<T> pp = hasParent ? P->p : zero;
        const V3<T> wp = hasParent ? P->w : zero;
        const V3<T> dwp = hasParent ? P->dw : zero;
        const V3<T> vp = hasParent ? P->v : zero;
        const V3<T> dvp = hasParent ? P->dv : baseAcc;

        FrameState<T>& S = out[static_cast<size_t>(i)];
        const M3<T> R0 = Rp * J.rotation.template cast<T>();
        const V3<T> o = pp + Rp * lift<T>(J.origin);
        S.a = R0 * lift<T>(J.axis);
        if (J.type == JointType::Revolute) {
            S.R = R0 * axisRotation<T>(J.axis, q(i));
            S.p = o;
            S.w = wp + S.a * qd(i);
            S.dw = dwp + S.a * qdd(i) + wp.cross(S.a * qd(i));
            const V3<T> r = S.p - pp;
            S.v = vp + wp.cross(r);
            S.dv = dvp + dwp.cross(r) + wp.cross(wp.cross(r));
        } else {
            S.R = R0;
            S.p = o + S.a * q(i);
            S.w = wp;
            S.dw = dwp;
            const V3<T> r = S.p - pp;
            const V3<T> aqd = S.a * qd(i);
            S.v = vp + wp.cross(r) + aqd;
            S.dv =
                dvp + dwp.cross(r) + wp.cross(wp.cross(r)) + T(2.0) * wp.cross(aqd) + S.a * qdd(i);
        }
    }
}

/// Inverse dynamics (eq. 10) by recursive Newton-Euler. bodyScale multiplies every body's mass
/// and inertia (1 for the robot, 0 to isolate the load's share); loadMass is m_L at the tool.
template <typename T>
VX<T> inverseDynamics(const RobotModel& model, const VX<T>& q, const VX<T>& qd, const VX<T>& qdd,
                      double loadMass, bool withGravity, double bodyScale = 1.0) {
    const int n = model.dof();
    std::vector<FrameState<T>> s;
    const V3<T> baseAcc = withGravity ? V3<T>(lift<T>(-model.gravity())) : V3<T>(V3<T>::Zero());
    forwardPass<T>(model, q, qd, qdd, baseAcc, s);

    std::vector<V3<T>> f(static_cast<size_t>(n)), nm(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        const Joint& J = model.joint(i);
        const FrameState<T>& S = s[static_cast<size_t>(i)];
        const V3<T> rc = S.R * lift<T>(J.body.com);
        const V3<T> ac = S.dv + S.dw.cross(rc) + S.w.cross(S.w.cross(rc));
        const M3<T> Iw = S.R * J.body.inertia.template cast<T>() * S.R.transpose();
        const V3<T> F = ac * T(J.body.mass * bodyScale);
        const V3<T> N = (Iw * S.dw + S.w.cross(Iw * S.w)) * T(bodyScale);
        f[static_cast<size_t>(i)] = F;
        nm[static_cast<size_t>(i)] = N + rc.cross(F);
        if (i == model.toolParent() && loadMass != 0.0) {
            const V3<T> rt = S.R * lift<T>(model.toolPoint());
            const V3<T> at = S.dv + S.dw.cross(rt) + S.w.cross(S.w.cross(rt));
            const V3<T> FL = at * T(loadMass);
            f[static_cast<size_t>(i)] += FL;
            nm[static_cast<size_t>(i)] += rt.cross(FL);
        }
    }
    VX<T> tau(n);
    const auto& order = model.topologicalOrder();
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const int i = *it;
        const Joint& J = model.joint(i);
        const FrameState<T>& S = s[static_cast<size_t>(i)];
        tau(i) = (J.type == JointType::Revolute) ? S.a.dot(nm[static_cast<size_t>(i)])
                                                 : S.a.dot(f[static_cast<size_t>(i)]);
        if (J.parent >= 0) {
            const auto p = static_cast<size_t>(J.parent);
            f[p] += f[static_cast<size_t>(i)];
            nm[p] += nm[static_cast<size_t>(i)] + (S.p - s[p].p).cross(f[static_cast<size_t>(i)]);
        }
    }
    return tau;
}

} // namespace maxload::rb
