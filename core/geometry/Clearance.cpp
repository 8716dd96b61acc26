#include "geometry/Clearance.h"

#include "kinematics/Kinematics.h"
#include "support/SceneError.h"
#include "transcription/Transcription.h"

#include <algorithm>
#include <cmath>

namespace maxload {

namespace {
/// The frame of a capsule along from..to: centred between them, z along the segment.
Eigen::Isometry3d segmentFrame(const Vec3& from, const Vec3& to) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = 0.5 * (from + to);
    const Vec3 d = to - from;
    if (d.norm() > 1e-12)
        T.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
    return T;
}
Eigen::Isometry3d pose(const Mat3& R, const Vec3& p) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = p;
    return T;
}

/// A link body's shape in its own frame (a capsule of no length is a sphere).
ShapeSpec linkShape(const LinkGeometry& l) {
    switch (l.shape) {
    case LinkGeometry::Shape::Box:
        return ShapeSpec::box(l.halfExtents);
    case LinkGeometry::Shape::Hull:
        return ShapeSpec::hull(l.points);
    case LinkGeometry::Shape::Capsule:
        break;
    }
    const double half = 0.5 * (l.to - l.from).norm();
    return half > 1e-12 ? ShapeSpec::capsule(l.radius, half) : ShapeSpec::sphere(l.radius);
}
} // namespace

int RobotGeometry::addBody(const std::string& name, const ShapeSpec& shape, BodyKind kind,
                           int joint, const Eigen::Isometry3d& at) {
    bodies_.push_back({kind, joint});
    return world_.addBody(name, shape, at);
}

/// The body a scene field describes: a shape Bullet refuses (the loader's ranges make this a
/// last guard) is reported at that field's JSON pointer.
int RobotGeometry::addSceneBody(const std::string& pointer, const std::string& name,
                                const ShapeSpec& shape, BodyKind kind, int joint,
                                const Eigen::Isometry3d& at) {
    try {
        return addBody(name, shape, kind, joint, at);
    } catch (const std::invalid_argument& e) {
        throw ScenarioError(pointer, e.what());
    }
}

RobotGeometry::RobotGeometry(const Scenario& sc) : sc_(sc) {
    const SceneGeometry& G = sc.geometry;
    const RobotModel& model = sc.model;
    for (size_t i = 0; i < G.links.size(); ++i) {
        const LinkGeometry& l = G.links[i];
        const std::string name = "link " + model.joint(l.joint).name;
        links_.push_back({addSceneBody("/geometry/links/" + std::to_string(i), name, linkShape(l),
                                       BodyKind::Link, l.joint),
                          l.joint,
                          l.shape == LinkGeometry::Shape::Capsule ? segmentFrame(l.from, l.to)
                                                                  : pose(l.rotation, l.center)});
    }
    if (G.hasLoad())
        load_ = addSceneBody("/geometry/load", "load", ShapeSpec::sphere(G.loadRadiusAt(loadMass_)),
                             BodyKind::Load, model.toolParent());
    std::vector<int> fixed;
    for (size_t i = 0; i < G.obstacles.size(); ++i) {
        const Obstacle& o = G.obstacles[i];
        fixed.push_back(addSceneBody("/geometry/obstacles/" + std::to_string(i),
                                     "obstacle " + o.name, o.shape, BodyKind::Obstacle, -1,
                                     pose(o.rotation, o.position)));
    }
    if (G.hasFloor) // a slab 1 m thick and 200 m wide whose top is the floor
        fixed.push_back(addBody("floor", ShapeSpec::box(Vec3(100, 100, 0.5)), BodyKind::Floor, -1,
                                pose(Mat3::Identity(), Vec3(0, 0, G.floorHeight - 0.5))));
    const int track = G.hasTrack
                          ? addSceneBody("/geometry/track", "track", G.track.shape, BodyKind::Track,
                                         -1, pose(G.track.rotation, G.track.position))
                          : -1;
    for (const auto& l : links_) {
        for (int f : fixed) pairs_.emplace_back(l.body, f);
        if (track >= 0 && !model.base().contains(l.joint)) pairs_.emplace_back(l.body, track);
    }
    if (load_ >= 0) {
        for (int f : fixed) pairs_.emplace_back(load_, f);
        if (track >= 0) pairs_.emplace_back(load_, track);
    }
    for (size_t a = 0; a < links_.size(); ++a)
        for (size_t b = a + 1; b < links_.size(); ++b) {
            const int ja = links_[a].joint, jb = links_[b].joint;
            const bool adjacent =
                ja == jb || model.joint(ja).parent == jb || model.joint(jb).parent == ja;
            if (!adjacent && !G.ignored(ja, jb))
                pairs_.emplace_back(links_[a].body, links_[b].body);
        }
    if (load_ >= 0)
        for (const auto& l : links_)
            if (l.joint != model.toolParent()) pairs_.emplace_back(load_, l.body);
    last_.assign(pairs_.size(), kInf);
    lastPoints_.assign(pairs_.size(), ClosestPoints{});
}

VecX RobotGeometry::distanceGradient(int k) const {
    VecX g = VecX::Zero(sc_.model.dof());
    const ClosestPoints& c = lastPoints_.at(static_cast<size_t>(k));
    if (!c.valid || lastFrames_.empty()) return g;
    const auto& [a, b] = pairs_[static_cast<size_t>(k)];
    const int ja = bodies_[static_cast<size_t>(a)].joint,
              jb = bodies_[static_cast<size_t>(b)].joint;
    if (ja >= 0)
        g += (c.normal.transpose() * pointJacobian(sc_.model, lastFrames_, ja, c.onA)).transpose();
    if (jb >= 0)
        g -= (c.normal.transpose() * pointJacobian(sc_.model, lastFrames_, jb, c.onB)).transpose();
    return g;
}

void RobotGeometry::setLoadMass(double loadMass) {
    if (load_ < 0 || !(sc_.geometry.loadDensity > 0) || loadMass == loadMass_) return;
    loadMass_ = loadMass;
    world_.setShape(load_, ShapeSpec::sphere(sc_.geometry.loadRadiusAt(loadMass)));
}

double RobotGeometry::distanceLoadDerivative(int k) const {
    const auto& [a, b] = pairs_.at(static_cast<size_t>(k));
    if ((a != load_ && b != load_) || !(sc_.geometry.loadDensity > 0)) return 0.0;
    const double r = sc_.geometry.loadRadiusAt(loadMass_);
    if (r <= 1e-3 || loadMass_ <= 0) return 0.0; // at the 1 mm floor the radius is constant
    return -r / (3.0 * loadMass_);               // r ~ m^(1/3)
}

std::vector<double> RobotGeometry::bodyDistances() const {
    std::vector<double> d(static_cast<size_t>(world_.size()), kInf);
    for (size_t k = 0; k < pairs_.size(); ++k) {
        auto& a = d[static_cast<size_t>(pairs_[k].first)];
        auto& b = d[static_cast<size_t>(pairs_[k].second)];
        a = std::min(a, last_[k]);
        b = std::min(b, last_[k]);
    }
    return d;
}

std::string RobotGeometry::pairName(int k) const {
    const auto& [a, b] = pairs_[static_cast<size_t>(k)];
    return world_.name(a) + " - " + world_.name(b);
}

ClearanceSample RobotGeometry::closestAt(const VecX& q, double exactBelow) {
    ClearanceSample s;
    if (pairs_.empty()) return s;
    lastFrames_ = jointFrames(sc_.model, q); // one forward pass: poses, load and gradients
    const auto& frames = lastFrames_;
    for (const auto& l : links_)
        world_.setPose(l.body, frames[static_cast<size_t>(l.joint)] * l.local);
    if (load_ >= 0) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() =
            frames[static_cast<size_t>(sc_.model.toolParent())] * sc_.model.toolPoint();
        world_.setPose(load_, T);
    }
    s.any = true;
    for (size_t k = 0; k < pairs_.size(); ++k) {
        if (std::isfinite(exactBelow)) {
            const double bound = world_.distanceLowerBound(pairs_[k].first, pairs_[k].second);
            if (bound >= exactBelow) {
                last_[k] = bound;
                lastPoints_[k].valid = false; // (no witness points: no gradient)
                continue;
            }
        }
        const ClosestPoints c = world_.closest(pairs_[k].first, pairs_[k].second);
        last_[k] = c.valid ? c.distance : kInf;
        lastPoints_[k] = c;
        if (c.valid && c.distance < s.distance) {
            s.distance = c.distance;
            s.pair = pairName(static_cast<int>(k));
            s.onA = c.onA;
            s.onB = c.onB;
        }
    }
    return s;
}

ClearanceReport clearanceAlong(const Scenario& sc, const Trajectory& t) {
    ClearanceReport r;
    if (sc.geometry.empty()) return r; // no Bullet world for nothing
    RobotGeometry g(sc);
    if (g.empty()) return r;
    g.setLoadMass(t.loadMass);
    r.fine.reserve(static_cast<size_t>(t.points) * kFineGrid + 1);
    for (int j = 0; j <= t.points; ++j)
        for (int k = 0; k < kFineGrid && (j < t.points || k == 0); ++k) {
            const double a = double(k) / kFineGrid;
            // between the nodes, the motion the transcription stands for
            const ClearanceSample s = g.closestAt(positionAt(t, j, a));
            r.fine.push_back(s.distance);
            if (s.distance < r.fineMinimum)
                r.fineMinimum = s.distance, r.fineTime = (j + a) * t.h(), r.finePair = s.pair;
            if (k > 0) continue;
            r.nodes.push_back(s);
            if (s.distance < r.minimum) r.minimum = s.distance, r.minNode = j, r.minPair = s.pair;
            r.collidingNodes += s.distance < 0;
            // (1e-9: rounding at an active row)
            r.closeNodes += s.distance < sc.geometry.clearance - 1e-9;
        }
    return r;
}

} // namespace maxload
