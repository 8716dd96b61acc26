#include "geometry/CollisionWorld.h"

#include "support/Numbers.h"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <algorithm>
#include <btBulletCollisionCommon.h>
#include <cmath>
#include <stdexcept>

namespace maxload {

namespace {
btTransform toBullet(const Eigen::Isometry3d& T) {
    const Eigen::Matrix3d R = T.rotation();
    const Eigen::Vector3d p = T.translation();
    return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                   R(2, 1), R(2, 2)),
                       btVector3(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d fromBullet(const btTransform& t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const btMatrix3x3& b = t.getBasis();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) T.linear()(r, c) = b[r][c];
    T.translation() = Eigen::Vector3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
    return T;
}

Eigen::Vector3d toEigen(const btVector3& v) {
    return {v.x(), v.y(), v.z()};
}

bool positive(double v) {
    return std::isfinite(v) && v > 0.0;
}

std::unique_ptr<btConvexShape> makeShape(const ShapeSpec& s) {
    switch (s.kind) {
    case ShapeKind::Sphere:
        if (!positive(s.radius)) throw std::invalid_argument("sphere radius must be > 0 m");
        return std::make_unique<btSphereShape>(s.radius);
    case ShapeKind::Box: {
        if (!positive(s.halfExtents.x()) || !positive(s.halfExtents.y()) ||
            !positive(s.halfExtents.z()))
            throw std::invalid_argument("box half extents must be > 0 m");
        auto b = std::make_unique<btBoxShape>(
            btVector3(s.halfExtents.x(), s.halfExtents.y(), s.halfExtents.z()));
        b->setMargin(0.0); // sharp corners (see the header)
        return b;
    }
    case ShapeKind::Capsule:
        if (!positive(s.radius) || !(std::isfinite(s.halfLength) && s.halfLength >= 0.0))
            throw std::invalid_argument("capsule radius must be > 0 m and half length >= 0 m");
        return std::make_unique<btCapsuleShapeZ>(s.radius, 2.0 * s.halfLength);
    case ShapeKind::Cylinder: {
        if (!positive(s.radius) || !positive(s.halfLength))
            throw std::invalid_argument("cylinder radius and half length must be > 0 m");
        auto c = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, s.halfLength));
        c->setMargin(0.0);
        return c;
    }
    case ShapeKind::Hull: {
        if (!s.points || s.points->size() < 4)
            throw std::invalid_argument("a convex hull needs at least 4 points");
        auto h = std::make_unique<btConvexHullShape>();
        for (const auto& p : *s.points) {
            if (!p.allFinite()) throw std::invalid_argument("a hull point is not finite");
            h->addPoint(btVector3(p.x(), p.y(), p.z()), false);
        }
        h->recalcLocalAabb();
        h->setMargin(0.0); // its corners as sharp as a box's (see the header)
        return h;
    }
    }
    throw std::invalid_argument("unknown shape kind");
}

/// The radius of the smallest sphere about the shape's origin that holds it.
double boundingRadius(const ShapeSpec& s) {
    switch (s.kind) {
    case ShapeKind::Sphere:
        return s.radius;
    case ShapeKind::Box:
        return s.halfExtents.norm();
    case ShapeKind::Capsule:
        return s.halfLength + s.radius;
    case ShapeKind::Cylinder:
        return std::hypot(s.halfLength, s.radius);
    case ShapeKind::Hull: {
        double r = 0.0;
        for (const auto& p : *s.points) r = std::max(r, p.norm());
        return r;
    }
    }
    return kInf;
}
} // namespace

/// Small pools: the closest points come from GJK/EPA directly, never from the dispatcher's
/// contact manifolds, whose default pools (4096 each) take 7 MB per world.
btDefaultCollisionConstructionInfo smallPools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 16;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
    return info;
}

struct CollisionWorld::Impl {
    btDefaultCollisionConfiguration config{smallPools()};
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    btCollisionWorld world{&dispatcher, &broadphase, &config};
    struct Body {
        std::string name;
        ShapeSpec spec;
        double bound = 0.0; ///< boundingRadius(spec), m
        std::unique_ptr<btConvexShape> shape;
        std::unique_ptr<btCollisionObject> object;
    };
    std::vector<Body> bodies;

    ~Impl() {
        for (auto& b : bodies) world.removeCollisionObject(b.object.get());
    }
    const Body& at(int i) const {
        if (i < 0 || i >= static_cast<int>(bodies.size()))
            throw std::out_of_range("collision body " + std::to_string(i) + " does not exist");
        return bodies[static_cast<size_t>(i)];
    }
};

CollisionWorld::CollisionWorld() : d_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;

int CollisionWorld::addBody(const std::string& name, const ShapeSpec& shape,
                            const Eigen::Isometry3d& pose) {
    Impl::Body b;
    b.name = name;
    b.spec = shape;
    b.shape = makeShape(shape);
    b.bound = boundingRadius(shape);
    b.object = std::make_unique<btCollisionObject>();
    b.object->setCollisionShape(b.shape.get());
    b.object->setWorldTransform(toBullet(pose));
    d_->world.addCollisionObject(b.object.get());
    d_->bodies.push_back(std::move(b));
    return static_cast<int>(d_->bodies.size()) - 1;
}

void CollisionWorld::setShape(int body, const ShapeSpec& shape) {
    d_->at(body); // range check
    Impl::Body& b = d_->bodies[static_cast<size_t>(body)];
    auto made = makeShape(shape); // may throw: nothing changed yet
    b.object->setCollisionShape(made.get());
    b.shape = std::move(made);
    b.spec = shape;
    b.bound = boundingRadius(shape);
}

void CollisionWorld::setPose(int body, const Eigen::Isometry3d& pose) {
    d_->at(body).object->setWorldTransform(toBullet(pose));
}

Eigen::Isometry3d CollisionWorld::pose(int body) const {
    return fromBullet(d_->at(body).object->getWorldTransform());
}

int CollisionWorld::size() const {
    return static_cast<int>(d_->bodies.size());
}

const std::string& CollisionWorld::name(int body) const {
    return d_->at(body).name;
}

const ShapeSpec& CollisionWorld::shape(int body) const {
    return d_->at(body).spec;
}

double CollisionWorld::distanceLowerBound(int a, int b) const {
    const Impl::Body& A = d_->at(a);
    const Impl::Body& B = d_->at(b);
    const btVector3 between =
        A.object->getWorldTransform().getOrigin() - B.object->getWorldTransform().getOrigin();
    return between.length() - A.bound - B.bound;
}

ClosestPoints CollisionWorld::closest(int a, int b) const {
    const Impl::Body& A = d_->at(a);
    const Impl::Body& B = d_->at(b);
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector gjk(A.shape.get(), B.shape.get(), &simplex, &epa);
    btGjkPairDetector::ClosestPointInput in;
    in.m_transformA = A.object->getWorldTransform();
    in.m_transformB = B.object->getWorldTransform();
    btPointCollector out;
    gjk.getClosestPoints(in, out, nullptr);
    ClosestPoints r;
    r.valid = out.m_hasResult;
    if (!r.valid) return r;
    r.distance = out.m_distance;
    r.normal = toEigen(out.m_normalOnBInWorld);
    r.onB = toEigen(out.m_pointInWorld);
    r.onA = r.onB + r.normal * r.distance;
    return r;
}

} // namespace maxload
