#pragma once
// Geometry for clearances: convex collision shapes with poses, kept in one Bullet
// btCollisionWorld (double precision), and the closest points between any two of them.
//
// Distances come from Bullet's GJK (separated shapes) and EPA (penetrating shapes: negative
// distance, the penetration depth). Boxes, cylinders and hulls get a zero collision margin, so
// their corners and rims are sharp: Bullet's default margin (0.04 m) would round them off and make
// distances near a corner wrong by up to 0.04 m. Spheres and capsules are exact by nature
// (Bullet models them as a point or segment plus a radius). Units: m.

#include "model/Shape.h"

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace maxload {

/// Closest points of two shapes, in world coordinates.
struct ClosestPoints {
    double distance = 0.0;    ///< m; negative: penetration depth
    Eigen::Vector3d onA, onB; ///< witness points on each surface
    Eigen::Vector3d normal;   ///< unit, from B towards A (moving A along it increases distance)
    bool valid = false;       ///< false: GJK/EPA found no answer (degenerate shapes)
};

/// RAII owner of a btCollisionWorld with its configuration, dispatcher and broadphase, and of
/// the shapes and objects in it. Not copyable; not thread-safe (one per worker).
class CollisionWorld {
public:
    CollisionWorld();
    ~CollisionWorld();
    CollisionWorld(const CollisionWorld&) = delete;
    CollisionWorld& operator=(const CollisionWorld&) = delete;

    /// Add a body; throws std::invalid_argument for a non-positive or non-finite size.
    int addBody(const std::string& name, const ShapeSpec& shape,
                const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
    void setPose(int body, const Eigen::Isometry3d& pose);
    /// Replace a body's shape (a load sphere whose radius follows m_L); throws like addBody and
    /// then leaves the body as it was.
    void setShape(int body, const ShapeSpec& shape);
    Eigen::Isometry3d pose(int body) const;
    int size() const;
    const std::string& name(int body) const;
    const ShapeSpec& shape(int body) const;

    /// Closest points between two bodies (GJK, or EPA when they overlap).
    ClosestPoints closest(int a, int b) const;
    /// A lower bound on their distance: their origins' distance less the radii of the spheres
    /// about them that hold the shapes (a few operations where GJK takes hundreds).
    double distanceLowerBound(int a, int b) const;

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

} // namespace maxload
