#pragma once
// The ground's reaction on the whole robot and its zero-moment point (docs/method.md, "Tip-over"):
// the wrench the floor must supply so that every body and the load move as (q, qd, qdd) says
// under gravity,
//     F = sum_i m_i (a_i - g),   N_O = sum_i (r_i x m_i (a_i - g) + I_i w_i' + w_i x I_i w_i),
// the load a point mass at the tool, N_O about the world origin. It is the wrench the Newton-
// Euler recursion's backward pass ends with at the root joints. At fixed (q, qd) it is affine in
// qdd and in m_L, so a support-polygon edge's moment is too: one linearized LP row per edge per
// node.

#include "model/RobotModel.h"

#include <Eigen/Core>
#include <optional>

namespace maxload {

struct GroundWrench {
    Vec3 force = Vec3::Zero();  ///< N, world axes
    Vec3 moment = Vec3::Zero(); ///< N·m, about the world origin
};
GroundWrench groundReaction(const RobotModel& model, const VecX& q, const VecX& qd, const VecX& qdd,
                            double loadMass);

/// The point of the floor plane z = floorHeight (m) about which the reaction's moment has no
/// horizontal part: p_x = (z F_x - N_y) / F_z, p_y = (N_x + z F_y) / F_z. None when F_z <= 0
/// (the floor would have to pull).
std::optional<Eigen::Vector2d> zeroMomentPoint(const GroundWrench& w, double floorHeight);

} // namespace maxload
