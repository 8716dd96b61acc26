#pragma once
// The Newton-Euler recursion (Luh, Walker, Paul) in world coordinates, templated on the scalar
// like its forward pass (kinematics/FramePass.h): the forward pass gives every joint frame's
// pose, velocities and accelerations, and the backward pass here the force and moment each
// joint transmits. Gravity enters as an upward acceleration of the world (-g). The result is
// eq. (10), tau = M(q, m_L) qdd + C(q, qd, m_L), evaluated without forming M or C.

#include "kinematics/FramePass.h"

namespace maxload::rb {

/// The wrench the world exerts on the robot through its root joints: force, and moment about
/// the world origin (world axes; N, N·m).
template <typename T> struct RootWrench { V3<T> force = V3<T>::Zero(), moment = V3<T>::Zero(); };

/// What the backward pass needs of a body that depends on its pose alone (world axes): the
/// centre of mass from the joint frame's origin, the inertia about it, and for the tool's body
/// the tool point from the origin. The mass matrix's n passes share one set (massMatrix).
template <typename T> struct BodyFrame {
    V3<T> rc;     ///< the centre of mass, from the frame origin
    M3<T> Iw;     ///< the inertia about the centre of mass
    V3<T> rt;     ///< the tool point, from the frame origin (the tool's body only)
    bool hasTool; ///< the tool's body, with a load
};

/// The bodies' pose-dependent quantities on the poses in `s` (framePoses).
template <typename T>
void bodyFrames(const RobotModel& model, const std::vector<FrameState<T>>& s, double loadMass,
                std::vector<BodyFrame<T>>& out) {
    const int n = model.dof();
    out.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        const Joint& J = model.joint(i);
        const FrameState<T>& S = s[static_cast<size_t>(i)];
        BodyFrame<T>& B = out[static_cast<size_t>(i)];
        B.rc = S.R * lift<T>(J.body.com);
        B.Iw = S.R * J.body.inertia.template cast<T>() * S.R.transpose();
        B.hasTool = i == model.toolParent() && loadMass != 0.0;
        if (B.hasTool) B.rt = S.R * lift<T>(model.toolPoint());
    }
}

/// The backward pass's per-joint force and moment (its workspace).
template <typename T> struct JointWrenches { std::vector<V3<T>> f, nm; };

/// The backward pass of the Newton-Euler recursion on the frames' motion in `s` (forwardPass)
/// and the bodies' quantities in `bodies` (bodyFrames): each body's force and moment, summed
/// from the leaves to the roots, and each joint's share into `tau` (sized dof). bodyScale
/// multiplies every body's mass and inertia (1 for the robot, 0 to isolate the load's share);
/// loadMass is m_L at the tool. `root`, if given, receives the wrench the pass ends with at the
/// root joints.
template <typename T, typename Out>
void backwardPass(const RobotModel& model, const std::vector<FrameState<T>>& s,
                  const std::vector<BodyFrame<T>>& bodies, double loadMass, double bodyScale,
                  RootWrench<T>* root, JointWrenches<T>& w, Out&& tau) {
    const int n = model.dof();
    w.f.resize(static_cast<size_t>(n)), w.nm.resize(static_cast<size_t>(n));
    auto& f = w.f;
    auto& nm = w.nm;
    for (int i = 0; i < n; ++i) {
        const Joint& J = model.joint(i);
        const FrameState<T>& S = s[static_cast<size_t>(i)];
        const BodyFrame<T>& B = bodies[static_cast<size_t>(i)];
        const V3<T>& rc = B.rc;
        const V3<T> ac = S.dv + S.dw.cross(rc) + S.w.cross(S.w.cross(rc));
        const M3<T>& Iw = B.Iw;
        const V3<T> F = ac * T(J.body.mass * bodyScale);
        const V3<T> N = (Iw * S.dw + S.w.cross(Iw * S.w)) * T(bodyScale);
        f[static_cast<size_t>(i)] = F;
        nm[static_cast<size_t>(i)] = N + rc.cross(F);
        if (B.hasTool) {
            const V3<T>& rt = B.rt;
            const V3<T> at = S.dv + S.dw.cross(rt) + S.w.cross(S.w.cross(rt));
            const V3<T> FL = at * T(loadMass);
            f[static_cast<size_t>(i)] += FL;
            nm[static_cast<size_t>(i)] += rt.cross(FL);
        }
    }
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
        } else if (root) { // about the world origin: the root frame's moment moved from S.p
            root->force += f[static_cast<size_t>(i)];
            root->moment += nm[static_cast<size_t>(i)] + S.p.cross(f[static_cast<size_t>(i)]);
        }
    }
}

/// The backward pass with its bodies' quantities computed for it; returns the joint torques.
template <typename T>
VX<T> backwardPass(const RobotModel& model, const std::vector<FrameState<T>>& s, double loadMass,
                   double bodyScale = 1.0, RootWrench<T>* root = nullptr) {
    std::vector<BodyFrame<T>> bodies;
    bodyFrames<T>(model, s, loadMass, bodies);
    JointWrenches<T> w;
    VX<T> tau(model.dof());
    backwardPass<T>(model, s, bodies, loadMass, bodyScale, root, w, tau);
    return tau;
}

/// Inverse dynamics (eq. 10) by recursive Newton-Euler: the forward pass, then the backward
/// pass (bodyScale, loadMass and root as there).
template <typename T>
VX<T> inverseDynamics(const RobotModel& model, const VX<T>& q, const VX<T>& qd, const VX<T>& qdd,
                      double loadMass, bool withGravity, double bodyScale = 1.0,
                      RootWrench<T>* root = nullptr) {
    std::vector<FrameState<T>> s;
    const V3<T> baseAcc = withGravity ? V3<T>(lift<T>(-model.gravity())) : V3<T>(V3<T>::Zero());
    forwardPass<T>(model, q, qd, qdd, baseAcc, s);
    return backwardPass<T>(model, s, loadMass, bodyScale, root);
}

} // namespace maxload::rb
