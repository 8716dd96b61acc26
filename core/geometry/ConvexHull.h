#pragma once
// Convex hulls of point sets (a mesh's vertices): the hull's vertices, which are all a collision
// shape needs (its support mapping is the farthest vertex along a direction), and its faces as
// triangles, which a view draws. Computed by Bullet's btConvexHullComputer (Preparata and Hong)
// in double precision. Units: those of the points (m).

#include "model/Shape.h"

#include <array>
#include <vector>

namespace maxload {

struct HullFaces {
    HullPoints vertices;
    std::vector<std::array<int, 3>> triangles; ///< counter-clockwise seen from outside
};

/// The hull of `points` with its faces. Points that span no volume (fewer than 4, or all on a
/// plane or a line) give what Bullet gives for them (a flat or empty hull); the callers refuse
/// those by convexHullVolume.
HullFaces convexHull(const HullPoints& points);
/// The vertices of the hull of `points`: every point of `points` on the hull's corners.
HullPoints convexHullVertices(const HullPoints& points);
/// The volume of a hull (by its faces, from the centroid of its vertices), m^3.
double convexHullVolume(const HullFaces& hull);

} // namespace maxload
