#pragma once
// A convex shape as a scene describes it (a link's body, an obstacle, the track); the collision
// world (geometry/CollisionWorld.h) builds Bullet's shapes from it. Units: m.

#include <Eigen/Core>

namespace maxload {

enum class ShapeKind { Sphere, Box, Capsule, Cylinder };

/// A convex shape in its own frame, centred at the origin:
///  - Sphere:   radius
///  - Box:      halfExtents (x, y, z)
///  - Capsule:  radius and halfLength: the segment from (0, 0, -halfLength) to (0, 0, halfLength)
///  - Cylinder: radius and halfLength, axis z
struct ShapeSpec {
    ShapeKind kind = ShapeKind::Sphere;
    double radius = 0.0;
    double halfLength = 0.0;
    Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();

    static ShapeSpec sphere(double r) {
        return {ShapeKind::Sphere, r, 0.0, Eigen::Vector3d::Zero()};
    }
    static ShapeSpec box(const Eigen::Vector3d& half) { return {ShapeKind::Box, 0.0, 0.0, half}; }
    static ShapeSpec capsule(double r, double halfLength) {
        return {ShapeKind::Capsule, r, halfLength, Eigen::Vector3d::Zero()};
    }
    static ShapeSpec cylinder(double r, double halfLength) {
        return {ShapeKind::Cylinder, r, halfLength, Eigen::Vector3d::Zero()};
    }
};

} // namespace maxload
