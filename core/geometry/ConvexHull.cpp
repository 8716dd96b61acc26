#include "geometry/ConvexHull.h"

#include <Eigen/Geometry>
#include <LinearMath/btConvexHullComputer.h>
#include <cmath>

namespace maxload {

HullFaces convexHull(const HullPoints& points) {
    HullFaces out;
    if (points.empty()) return out;
    btConvexHullComputer hull;
    // Eigen::Vector3d is three packed doubles; no shrinking (the hull itself)
    hull.compute(points.front().data(), int(sizeof(Eigen::Vector3d)), int(points.size()), 0.0, 0.0);
    out.vertices.reserve(size_t(hull.vertices.size()));
    // (the corners as given: Bullet finds them on a grid of its own, and gives back the grid's
    // points)
    for (int i = 0; i < hull.vertices.size(); ++i)
        out.vertices.push_back(points[size_t(hull.original_vertex_index[i])]);
    // each face is a planar polygon: a fan of triangles from its first vertex
    for (int f = 0; f < hull.faces.size(); ++f) {
        const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
        const int a = first->getSourceVertex();
        const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
        int b = e->getSourceVertex();
        for (e = e->getNextEdgeOfFace(); e != first; e = e->getNextEdgeOfFace()) {
            const int c = e->getSourceVertex();
            out.triangles.push_back({a, b, c});
            b = c;
        }
    }
    return out;
}

HullPoints convexHullVertices(const HullPoints& points) {
    return convexHull(points).vertices;
}

double convexHullVolume(const HullFaces& hull) {
    if (hull.vertices.empty()) return 0.0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& v : hull.vertices) c += v;
    c /= double(hull.vertices.size());
    double six = 0.0; // six times the volume: the tetrahedra from c to every triangle
    for (const auto& t : hull.triangles) {
        const Eigen::Vector3d a = hull.vertices[size_t(t[0])] - c,
                              b = hull.vertices[size_t(t[1])] - c,
                              d = hull.vertices[size_t(t[2])] - c;
        six += a.dot(b.cross(d));
    }
    return std::abs(six) / 6.0;
}

} // namespace maxload
