#pragma once
// A convex shape as a scene describes it (a link's body, an obstacle, the track); the collision
// world (geometry/CollisionWorld.h) builds Bullet's shapes from it. Units: m.

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace maxload {

enum class ShapeKind { Sphere, Box, Capsule, Cylinder, Hull };

/// The points of a convex hull (its vertices, or any points it is the hull of), m.
using HullPoints = std::vector<Eigen::Vector3d>;

/// A convex shape in its own frame, centred at the origin:
///  - Sphere:   radius
///  - Box:      halfExtents (x, y, z)
///  - Capsule:  radius and halfLength: the segment from (0, 0, -halfLength) to (0, 0, halfLength)
///  - Cylinder: radius and halfLength, axis z
///  - Hull:     the convex hull of points (a mesh's, in its frame; not centred), shared
struct ShapeSpec {
    ShapeKind kind = ShapeKind::Sphere;
    double radius = 0.0;
    double halfLength = 0.0;
    Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();
    std::shared_ptr<const HullPoints> points;

    static ShapeSpec sphere(double r) {
        return {ShapeKind::Sphere, r, 0.0, Eigen::Vector3d::Zero(), nullptr};
    }
    static ShapeSpec box(const Eigen::Vector3d& half) {
        return {ShapeKind::Box, 0.0, 0.0, half, nullptr};
    }
    static ShapeSpec capsule(double r, double halfLength) {
        return {ShapeKind::Capsule, r, halfLength, Eigen::Vector3d::Zero(), nullptr};
    }
    static ShapeSpec cylinder(double r, double halfLength) {
        return {ShapeKind::Cylinder, r, halfLength, Eigen::Vector3d::Zero(), nullptr};
    }
    static ShapeSpec hull(std::shared_ptr<const HullPoints> points) {
        return {ShapeKind::Hull, 0.0, 0.0, Eigen::Vector3d::Zero(), std::move(points)};
    }
};

} // namespace maxload
