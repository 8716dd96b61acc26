#pragma once
// The ground's reaction on the whole robot and its zero-moment point (docs/method.md, "Tip-over"):
// the wrench the floor must supply so that every body and the load move as (q, qd, qdd) says
// under gravity,
//     F = sum_i m_i (a_i - g),   N_O = sum_i (r_i x m_i (a_i - g) + I_i w_i' + w_i x I_i w_i),
// the load a point mass at the tool, N_O about the world origin. It is the wrench the Newton-
// Euler recursion's backward pass ends with at the root joints. At fixed (q, qd) it is affine in
// qdd and in m_L, so a support-polygon edge's moment is too: one linearized LP row per edge per
// node.

#include "model/Scenario.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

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

/// The base frame on the floor at pose q: the frame of the base's last joint projected on the
/// floor, its origin (m) and heading (rad, from world x); a fixed base's is the world's.
struct FloorPose {
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    double heading = 0.0;
    Eigen::Vector2d toWorld(const Eigen::Vector2d& v) const {
        return origin + Eigen::Rotation2Dd(heading) * v;
    }
    Eigen::Vector2d toBase(const Eigen::Vector2d& p) const {
        return Eigen::Rotation2Dd(-heading) * (p - origin);
    }
};
FloorPose baseFloorPose(const Scenario& sc, const VecX& q);

/// The support polygon in the world at pose q: the scene's (or a differential drive's contacts'
/// hull), carried by the base frame (the frame of the base's last joint, projected on the
/// floor: its position and heading), counter-clockwise.
std::vector<Eigen::Vector2d> supportPolygonAt(const Scenario& sc, const VecX& q);
/// The base frame's polygon: stability.polygon, or a differential drive's wheel and caster
/// contacts' convex hull (empty: none known).
std::vector<Eigen::Vector2d> basePolygon(const Scenario& sc);

/// Edge e of a counter-clockwise polygon (from vertex e to e + 1): its inward unit normal and
/// its start vertex.
std::pair<Eigen::Vector2d, Eigen::Vector2d> polygonEdge(const std::vector<Eigen::Vector2d>& poly,
                                                        size_t e);

/// The ZMP's place against the polygon: the smallest signed distance of p inside an edge's line
/// (m; negative: outside), which edge, and whether the floor would have to pull (F_z <= 0).
struct StabilityMargin {
    double margin = kInf; ///< m
    int edge = -1;
    Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
    bool lifts = false;
};
StabilityMargin stabilityMargin(const Scenario& sc, const VecX& q, const VecX& qd, const VecX& qdd,
                                double loadMass);
/// The margin of the robot at rest at pose q without the load (its centre of mass projected),
/// and whether it keeps the stability section's margin there (to 1e-12 m): the condition the
/// tip-over rows need to start from.
StabilityMargin marginAtRest(const Scenario& sc, const VecX& q);
bool keepsMargin(const Scenario& sc, const StabilityMargin& s);

} // namespace maxload
