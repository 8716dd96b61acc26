// The "geometry" section: link bodies, the load body, the floor, the track and the
// obstacles, and the clearance d_min. (docs/scene-format.md)

#include "scene/SceneSections.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace maxload::scene {

/// The "geometry" section (docs/scene-format.md): read after the robot model, whose joint
/// names and child origins it uses.
/// A length of /geometry that may be 0 (clearance, load radius), in its range.
void nonNegativeLength(Reader& rd, const Json& obj, const std::string& ptr, const char* key,
                       double def, double& target, const Range& range) {
    if (auto v = rd.number(obj, ptr, key, def)) {
        if (*v < 0)
            rd.error(child(ptr, key), "must be >= 0 m (got " + numberText(*v, 10) + ")");
        else if (rd.within(child(ptr, key), *v, range))
            target = *v;
    }
}

/// A box's half extents, each > 0 m.
Vec3 boxHalfExtents(Reader& rd, const Json& obj, const std::string& ptr) {
    // (each element's magnitude first; the sign is the vector's rule)
    const auto h = rd.vec3(obj, ptr, "half_extents", std::nullopt, ranges::kCoordinate);
    if (h && !(h->minCoeff() > 0))
        rd.error(ptr + "/half_extents", "every half extent must be > 0 m");
    return h.value_or(Vec3::Zero());
}

/// The load: a radius (m), or {"radius": r} or {"density": rho} (the radius follows m_L).
void readLoadGeometry(Reader& rd, const Json& gj, const std::string& p, SceneGeometry& G) {
    if (const Json* lj = rd.member(gj, p, "load", false)) {
        if (lj->is_object()) {
            const std::string lp = p + "/load";
            rd.checkKeys(*lj, lp, {"radius", "density"});
            if (lj->contains("radius") == lj->contains("density"))
                rd.error(lp, "give the load's radius or its density (one of them)");
            nonNegativeLength(rd, *lj, lp, "radius", 0.0, G.loadRadius, ranges::kClearance);
            if (lj->contains("density"))
                if (auto rho = rd.number(*lj, lp, "density")) {
                    // from a foam to the densest metals, with room: outside it the radius is
                    // not a sensible body
                    if (!(*rho >= 1 && *rho <= 1e5))
                        rd.error(lp + "/density",
                                 "must be 1 to 100000 kg/m^3 (got " + numberText(*rho, 10) + ")");
                    else
                        G.loadDensity = *rho;
                }
        } else {
            nonNegativeLength(rd, gj, p, "load", 0.0, G.loadRadius, ranges::kClearance);
        }
    }
}

void readTrack(Reader& rd, const Json& gj, const std::string& p, SceneGeometry& G) {
    if (const Json* tj = rd.member(gj, p, "track", false)) {
        const std::string tp = p + "/track";
        if (rd.isObject(*tj, tp)) {
            rd.checkKeys(*tj, tp, {"position", "half_extents", "rotation"});
            G.hasTrack = true;
            G.track.name = "track";
            G.track.position = rd.vec3(*tj, tp, "position").value_or(Vec3::Zero());
            G.track.rotation = rd.rotation(*tj, tp, "rotation").value_or(Mat3::Identity());
            const Vec3 h = boxHalfExtents(rd, *tj, tp);
            G.track.shape = ShapeSpec::box(h);
        }
    }
}

/// A hull's points (/geometry/links/i/points): kMinHullPoints to kMaxHullPoints points of 3
/// coordinates that span a volume. Reading stops at the first bad point (one error, not
/// thousands).
std::shared_ptr<const HullPoints> hullPoints(Reader& rd, const Json& l, const std::string& lp) {
    const Json* pj = rd.member(l, lp, "points", true);
    if (!pj) return nullptr;
    const std::string pp = lp + "/points";
    if (!pj->is_array() || pj->size() < kMinHullPoints || pj->size() > kMaxHullPoints) {
        rd.error(pp, "must be an array of " + std::to_string(kMinHullPoints) + " to " +
                         std::to_string(kMaxHullPoints) + " points [x, y, z] (got " +
                         (pj->is_array() ? std::to_string(pj->size()) + " points"
                                         : std::string(typeName(*pj))) +
                         ")");
        return nullptr;
    }
    auto points = std::make_shared<HullPoints>();
    points->reserve(pj->size());
    for (size_t k = 0; k < pj->size(); ++k) {
        const auto v = rd.vec3((*pj)[k], child(pp, k));
        if (!v) return nullptr;
        points->push_back(*v);
    }
    // The points' spread along their flattest direction: a hull of points on a plane or a line
    // has no inside, and GJK's answers on it are not a body's.
    Vec3 mean = Vec3::Zero();
    for (const auto& q : *points) mean += q;
    mean /= double(points->size());
    Mat3 spread = Mat3::Zero();
    for (const auto& q : *points) spread += (q - mean) * (q - mean).transpose();
    spread /= double(points->size());
    const double thinnest = std::sqrt(std::max(
        0.0, Eigen::SelfAdjointEigenSolver<Mat3>(spread, Eigen::EigenvaluesOnly).eigenvalues()(0)));
    if (!(thinnest >= kMinHullThickness)) {
        rd.error(pp, "the points lie on a plane or a line (their spread across it is " +
                         numberText(thinnest, 3) + " m): a hull needs a volume");
        return nullptr;
    }
    return points;
}

/// The keys of a link body by its shape, for the errors of a key that belongs to another.
void refuseKeysOfOtherShapes(Reader& rd, const Json& l, const std::string& lp,
                             LinkGeometry::Shape shape) {
    struct Own {
        LinkGeometry::Shape shape;
        const char* name;
        std::vector<const char*> keys;
    };
    static const std::vector<Own> own = {{LinkGeometry::Shape::Capsule,
                                          "a capsule link takes radius, from and to",
                                          {"radius", "from", "to"}},
                                         {LinkGeometry::Shape::Box,
                                          "a box link takes half_extents, center and rotation",
                                          {"half_extents", "center", "rotation"}},
                                         {LinkGeometry::Shape::Hull,
                                          "a hull link takes points, center, rotation and source",
                                          {"points", "center", "rotation", "source"}}};
    const Own* mine = nullptr;
    for (const auto& o : own)
        if (o.shape == shape) mine = &o;
    for (const auto& o : own)
        for (const char* k : o.keys) {
            const bool takesIt = std::find_if(mine->keys.begin(), mine->keys.end(), [&](auto m) {
                                     return std::string(m) == k;
                                 }) != mine->keys.end();
            if (l.contains(k) && !takesIt)
                rd.error(child(lp, k), std::string(mine->name) + ", not " + k +
                                           (shape == LinkGeometry::Shape::Capsule
                                                ? " (or set \"shape\": \"box\" or \"hull\")"
                                                : ""));
        }
}

/// One link body of /geometry/links: a capsule (radius, from, to), a box or a hull, on its
/// joint. Returns false where the joint is unknown (the error is recorded).
bool readLinkGeometry(Reader& rd, const Json& l, const std::string& lp, const RobotModel& model,
                      LinkGeometry& g) {
    rd.checkKeys(l, lp,
                 {"joint", "shape", "radius", "from", "to", "half_extents", "center", "rotation",
                  "points", "source"});
    if (auto name = rd.string(l, lp, "joint")) {
        g.joint = model.jointIndex(*name);
        if (g.joint < 0) rd.error(lp + "/joint", "no joint named \"" + *name + "\"");
    }
    using Shape = LinkGeometry::Shape;
    rd.choice(l, lp, "shape", g.shape,
              {{"capsule", Shape::Capsule}, {"box", Shape::Box}, {"hull", Shape::Hull}});
    refuseKeysOfOtherShapes(rd, l, lp, g.shape);
    if (g.shape == Shape::Box) {
        g.halfExtents = boxHalfExtents(rd, l, lp);
    } else if (g.shape == Shape::Hull) {
        g.points = hullPoints(rd, l, lp);
        g.source = rd.string(l, lp, "source", "").value_or("");
    } else if (auto r = rd.number(l, lp, "radius")) {
        if (!(*r > 0))
            rd.error(lp + "/radius", "link radius must be > 0 m (got " + numberText(*r, 10) + ")");
        else if (rd.within(lp + "/radius", *r, ranges::kSize))
            g.radius = *r;
    }
    if (g.shape != Shape::Capsule)
        g.rotation = rd.rotation(l, lp, "rotation").value_or(Mat3::Identity());
    if (g.joint < 0) return false;
    if (g.shape == Shape::Hull) {
        g.center = rd.vec3(l, lp, "center", Vec3::Zero()).value_or(Vec3::Zero());
        return true;
    }
    // Default segment: the joint frame's origin to the link's far end
    const Vec3 to = model.linkEnd(g.joint);
    g.from = rd.vec3(l, lp, "from", Vec3::Zero()).value_or(Vec3::Zero());
    g.to = rd.vec3(l, lp, "to", to).value_or(to);
    if (g.shape == Shape::Box) {
        const Vec3 mid = 0.5 * to; // the default segment's middle
        g.center = rd.vec3(l, lp, "center", mid).value_or(mid);
    }
    return true;
}

/// One obstacle of /geometry/obstacles: a box, sphere, cylinder or capsule, placed in the world.
Obstacle readObstacle(Reader& rd, const Json& o, const std::string& op, size_t i) {
    rd.checkKeys(
        o, op, {"name", "shape", "position", "rotation", "radius", "half_length", "half_extents"});
    Obstacle ob;
    ob.name = rd.string(o, op, "name", "obstacle " + std::to_string(i + 1)).value_or("");
    ob.position = rd.vec3(o, op, "position").value_or(Vec3::Zero());
    ob.rotation = rd.rotation(o, op, "rotation").value_or(Mat3::Identity());
    ShapeKind kind = ShapeKind::Box;
    rd.choice(o, op, "shape", kind,
              {{"box", ShapeKind::Box},
               {"sphere", ShapeKind::Sphere},
               {"cylinder", ShapeKind::Cylinder},
               {"capsule", ShapeKind::Capsule}});
    auto positiveAt = [&](const char* key) {
        const auto v = rd.number(o, op, key);
        if (v && !(*v > 0))
            rd.error(child(op, key), "must be > 0 m (got " + numberText(*v, 10) + ")");
        else if (v && !rd.within(child(op, key), *v, ranges::kSize))
            return 0.0;
        return v.value_or(0.0);
    };
    if (kind == ShapeKind::Box) {
        const Vec3 h = boxHalfExtents(rd, o, op);
        ob.shape = ShapeSpec::box(h);
    } else if (kind == ShapeKind::Sphere) {
        ob.shape = ShapeSpec::sphere(positiveAt("radius"));
    } else {
        const double r = positiveAt("radius"), hl = positiveAt("half_length");
        ob.shape =
            kind == ShapeKind::Cylinder ? ShapeSpec::cylinder(r, hl) : ShapeSpec::capsule(r, hl);
    }
    return ob;
}

/// /geometry/ignore_pairs: [[JOINT, JOINT], ...], two different joints each.
void readIgnoredPairs(Reader& rd, const Json& gj, const std::string& p, Scenario& sc) {
    const Json* ia = rd.member(gj, p, "ignore_pairs", false);
    if (!ia) return;
    const std::string ip = p + "/ignore_pairs";
    if (!ia->is_array()) {
        rd.error(ip, "must be an array of [joint, joint] pairs");
        return;
    }
    for (size_t k = 0; k < ia->size(); ++k) {
        const Json& pair = (*ia)[k];
        const std::string pp = child(ip, k);
        if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string()) {
            rd.error(pp, "must be a pair of joint names [\"a\", \"b\"]");
            continue;
        }
        int j[2];
        for (size_t e = 0; e < 2; ++e) {
            j[e] = sc.model.jointIndex(pair[e].get<std::string>());
            if (j[e] < 0)
                rd.error(child(pp, e), "no joint named \"" + pair[e].get<std::string>() + "\"");
        }
        if (j[0] >= 0 && j[0] == j[1])
            rd.error(pp, "names one joint twice (a joint's bodies are never checked against "
                         "each other)");
        else if (j[0] >= 0 && j[1] >= 0 && !sc.geometry.ignored(j[0], j[1]))
            sc.geometry.ignoredPairs.push_back(std::minmax(j[0], j[1]));
    }
}

void readGeometry(Reader& rd, const Json& gj, Scenario& sc) {
    const std::string p = "/geometry";
    SceneGeometry& G = sc.geometry;
    rd.checkKeys(gj, p,
                 {"clearance", "floor", "ignore_pairs", "links", "load", "obstacles",
                  "samples_per_interval", "track"});
    nonNegativeLength(rd, gj, p, "clearance", 0.0, G.clearance, ranges::kClearance);
    if (auto S = rd.integer(gj, p, "samples_per_interval", G.samplesPerInterval)) {
        if (*S < 1 || *S > 100)
            rd.error(p + "/samples_per_interval",
                     "must be 1 (the nodes only) to 100 (got " + std::to_string(*S) + ")");
        else
            G.samplesPerInterval = *S;
    }
    if (const Json* fl = rd.member(gj, p, "floor", false)) {
        if (auto z = rd.number(*fl, p + "/floor"); z && rd.within(p + "/floor", *z, ranges::kFloor))
            G.hasFloor = true, G.floorHeight = *z;
    }
    readLoadGeometry(rd, gj, p, G);
    readTrack(rd, gj, p, G);
    if (const Json* la = rd.member(gj, p, "links", false)) {
        if (!la->is_array()) rd.error(p + "/links", "must be an array of {joint, radius}");
        for (size_t i = 0; la->is_array() && i < la->size(); ++i) {
            const std::string lp = child(p + "/links", i);
            LinkGeometry g;
            if (rd.isObject((*la)[i], lp) && readLinkGeometry(rd, (*la)[i], lp, sc.model, g))
                G.links.push_back(g);
        }
    }
    readIgnoredPairs(rd, gj, p, sc);
    if (const Json* oa = rd.member(gj, p, "obstacles", false)) {
        if (!oa->is_array()) rd.error(p + "/obstacles", "must be an array of shapes");
        for (size_t i = 0; oa->is_array() && i < oa->size(); ++i) {
            const std::string op = child(p + "/obstacles", i);
            if (rd.isObject((*oa)[i], op)) G.obstacles.push_back(readObstacle(rd, (*oa)[i], op, i));
        }
    }
}

} // namespace maxload::scene
