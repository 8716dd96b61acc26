#pragma once
// The forward pass of the recursive rigid-body algorithms on the joint tree: the pose, angular
// velocity and acceleration of every joint frame and the velocity and acceleration of its
// origin, templated on the scalar so that the same code gives values (double) and exact
// derivatives (forward-mode automatic differentiation). Forward kinematics and J use it at
// qdd = 0; the Newton-Euler recursion (dynamics/RigidBodyAlgorithms.h) runs its backward pass
// on it.

#include "model/RobotModel.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>
#include <utility>
#include <vector>

namespace maxload::rb {

template <typename T> using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T> using M3 = Eigen::Matrix<T, 3, 3>;
template <typename T> using VX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// Derivative vector with fixed capacity (no heap traffic): 2 * kMaxJoints directions.
using Gradient = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 32, 1>;
using AD = Eigen::AutoDiffScalar<Gradient>;

/// A derivative vector whose size is fixed at compile time: each operation of the scalar is then
/// straight-line vector code, not a loop over a run-time size (the same arithmetic, element by
/// element, so the same results).
template <int N> using FixedGradient = Eigen::Matrix<double, N, 1>;

/// Calls f with a default-constructed derivative vector type for nd directions: a
/// FixedGradient for the counts the linearizations meet most (2 n_f on a rail: 4 to 12; n + n_v
/// on a differential drive: 7 to 13), the fixed-capacity Gradient for any other.
template <class F> void withGradient(int nd, F&& f) {
    auto among = [&]<int... N>(std::integer_sequence<int, N...>) {
        return ((nd == N ? (f(FixedGradient<N>()), true) : false) || ...);
    };
    if (!among(std::integer_sequence<int, 4, 6, 7, 8, 9, 10, 11, 12, 13>())) f(Gradient());
}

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

/// The poses of every joint frame (R, p and the axis a), which depend on q alone.
template <typename T>
void framePoses(const RobotModel& model, const VX<T>& q, std::vector<FrameState<T>>& out) {
    out.resize(static_cast<size_t>(model.dof()));
    const V3<T> zero = V3<T>::Zero();
    for (int i : model.topologicalOrder()) {
        const Joint& J = model.joint(i);
        const bool hasParent = J.parent >= 0;
        const FrameState<T>* P = hasParent ? &out[static_cast<size_t>(J.parent)] : nullptr;
        const M3<T> Rp = hasParent ? P->R : M3<T>::Identity();
        const V3<T> pp = hasParent ? P->p : zero;
        FrameState<T>& S = out[static_cast<size_t>(i)];
        const M3<T> R0 = Rp * J.rotation.template cast<T>();
        const V3<T> o = pp + Rp * lift<T>(J.origin);
        S.a = R0 * lift<T>(J.axis);
        if (J.type == JointType::Revolute) {
            S.R = R0 * axisRotation<T>(J.axis, q(i));
            S.p = o;
        } else {
            S.R = R0;
            S.p = o + S.a * q(i);
        }
    }
}

/// The angular velocity and acceleration of every body and the velocity and acceleration of
/// every frame origin, on the poses framePoses left in `out`. baseAcc is the acceleration given
/// to the world (use -g to include gravity).
template <typename T>
void frameMotion(const RobotModel& model, const VX<T>& qd, const VX<T>& qdd, const V3<T>& baseAcc,
                 std::vector<FrameState<T>>& out) {
    const V3<T> zero = V3<T>::Zero();
    for (int i : model.topologicalOrder()) {
        const Joint& J = model.joint(i);
        const bool hasParent = J.parent >= 0;
        const FrameState<T>* P = hasParent ? &out[static_cast<size_t>(J.parent)] : nullptr;
        const V3<T> pp = hasParent ? P->p : zero;
        const V3<T> wp = hasParent ? P->w : zero;
        const V3<T> dwp = hasParent ? P->dw : zero;
        const V3<T> vp = hasParent ? P->v : zero;
        const V3<T> dvp = hasParent ? P->dv : baseAcc;
        FrameState<T>& S = out[static_cast<size_t>(i)];
        const V3<T> r = S.p - pp;
        if (J.type == JointType::Revolute) {
            S.w = wp + S.a * qd(i);
            S.dw = dwp + S.a * qdd(i) + wp.cross(S.a * qd(i));
            S.v = vp + wp.cross(r);
            S.dv = dvp + dwp.cross(r) + wp.cross(wp.cross(r));
        } else {
            S.w = wp;
            S.dw = dwp;
            const V3<T> aqd = S.a * qd(i);
            S.v = vp + wp.cross(r) + aqd;
            S.dv =
                dvp + dwp.cross(r) + wp.cross(wp.cross(r)) + T(2.0) * wp.cross(aqd) + S.a * qdd(i);
        }
    }
}

/// Forward pass: poses, velocities and accelerations of every joint frame.
/// baseAcc is the acceleration given to the world (use -g to include gravity).
template <typename T>
void forwardPass(const RobotModel& model, const VX<T>& q, const VX<T>& qd, const VX<T>& qdd,
                 const V3<T>& baseAcc, std::vector<FrameState<T>>& out) {
    framePoses<T>(model, q, out);
    frameMotion<T>(model, qd, qdd, baseAcc, out);
}

} // namespace maxload::rb
