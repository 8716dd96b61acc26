// The Bullet wrapper (core/geometry/CollisionWorld): closest distances and witness points
// against analytic values for sphere-sphere, sphere-box, capsule-capsule and box-box pairs,
// separated and penetrating, to 1e-6 m; and bad shapes refused.

#include "CoreTest.h"
#include "TestSupport.h"

#include "geometry/Clearance.h"
#include "geometry/CollisionWorld.h"
#include "ilp/IlpSolver.h"
#include "report/Export.h"
#include "trajectory/InitialTrajectory.h"

#include "kinematics/Kinematics.h"
#include <algorithm>
#include <cmath>
#include <random>

using namespace maxload;
using namespace maxload::test;
using Eigen::Vector3d;

namespace {
Eigen::Isometry3d at(const Vector3d& p,
                     const Eigen::AngleAxisd& r = Eigen::AngleAxisd::Identity()) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = r.toRotationMatrix();
    T.translation() = p;
    return T;
}

/// Closest points of segments p0-p1 and q0-q1 (brute force on a fine grid, then refined by
/// ternary search in both parameters: the squared distance is convex in (s, t)).
double segmentDistance(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                       const Vector3d& q1) {
    auto d2 = [&](double s, double t) {
        return ((p0 + s * (p1 - p0)) - (q0 + t * (q1 - q0))).squaredNorm();
    };
    auto bestT = [&](double s) {
        double lo = 0, hi = 1;
        for (int k = 0; k < 200; ++k) {
            const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
            (d2(s, a) < d2(s, b) ? hi : lo) = (d2(s, a) < d2(s, b) ? b : a);
        }
        return 0.5 * (lo + hi);
    };
    double lo = 0, hi = 1;
    for (int k = 0; k < 200; ++k) {
        const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
        const double fa = d2(a, bestT(a)), fb = d2(b, bestT(b));
        (fa < fb ? hi : lo) = (fa < fb ? b : a);
    }
    const double s = 0.5 * (lo + hi);
    return std::sqrt(d2(s, bestT(s)));
}
/// Bullet's answer against the analytic distance, to 1e-6 m; prints both.
bool agrees(const ClosestPoints& c, double expected, const char* pair) {
    const double err = std::fabs(c.distance - expected);
    INFOF("%s: distance %.9f m, analytic %.9f m, error %.1e m", pair, c.distance, expected, err);
    return c.valid && err < 1e-6;
}
} // namespace

namespace {
/// The paper scene with link capsules, a base capsule, the floor and a load sphere (and,
/// optionally, a 10 cm cube on the straight tool path half way).
Json geometryDocument(bool obstacle) {
    Json doc = maxload::test::paperDocument();
    doc["geometry"] = Json::parse(R"({
        "clearance": 0.02,
        "floor": -0.8,
        "load": 0.05,
        "links": [
            {"joint": "x_b", "radius": 0.15, "from": [-0.2, 0, -0.6], "to": [0.2, 0, -0.6]},
            {"joint": "theta0", "radius": 0.08, "from": [0, 0, -0.5], "to": [0, 0, 0]},
            {"joint": "theta1", "radius": 0.06},
            {"joint": "theta2", "radius": 0.05}
        ],
        "obstacles": []
    })");
    if (obstacle)
        doc["geometry"]["obstacles"] = Json::parse(
            R"([{"name": "crate", "shape": "box", "position": [0.9, 0.3, 0.3], "half_extents": [0.05, 0.05, 0.05]}])");
    return doc;
}
} // namespace

namespace {
struct SphereSphereRow {
    double gap; ///< centre distance minus both radii
};
} // namespace

MAXLOAD_DATA_TEST(sphereSphere, SphereSphereRow,
                  {{"apart 0.5 m", {0.5}},
                   {"apart 1 mm", {1e-3}},
                   {"touching", {0.0}},
                   {"overlap 2 cm", {-0.02}}}) {
    CollisionWorld w;
    const double ra = 0.1, rb = 0.25;
    const Vector3d dir = Vector3d(1, 2, -0.5).normalized();
    const int a = w.addBody("a", ShapeSpec::sphere(ra), at(Vector3d(0.3, -0.2, 0.4)));
    const int b = w.addBody("b", ShapeSpec::sphere(rb),
                            at(Vector3d(0.3, -0.2, 0.4) + dir * (ra + rb + row.gap)));
    const ClosestPoints c = w.closest(a, b);
    VERIFY(c.valid);
    VERIFY2(std::fabs(c.distance - row.gap) < 1e-6,
            argf("distance %1, expected %2", c.distance, row.gap));
    // witness points on the surfaces, normal from b towards a
    VERIFY((c.onA - (Vector3d(0.3, -0.2, 0.4) + dir * ra)).norm() < 1e-6);
    VERIFY((c.normal + dir).norm() < 1e-6);
    VERIFY(std::fabs((c.onA - c.onB).dot(c.normal) - c.distance) < 1e-9);
}

namespace {
struct SphereBoxRow {
    Vector3d centre;
};
} // namespace

// sphere centres around a box of half extents (0.2, 0.3, 0.1) at the origin, rotated
// (centre: in the box frame)
MAXLOAD_DATA_TEST(sphereBox, SphereBoxRow,
                  {{"off a face", {Vector3d(0.5, 0.05, 0.02)}},
                   {"off an edge", {Vector3d(0.4, 0.5, 0.0)}},
                   {"off a corner", {Vector3d(0.35, -0.45, 0.3)}},
                   {"near a corner, 2 mm",
                    {Vector3d(0.2 + 0.052 / std::sqrt(3.0), 0.3 + 0.052 / std::sqrt(3.0),
                              0.1 + 0.052 / std::sqrt(3.0))}},
                   {"penetrating a face by 1 cm", {Vector3d(0.0, 0.34, 0.0)}}}) {
    const Vector3d half(0.2, 0.3, 0.1);
    const double r = 0.05;
    const Eigen::Isometry3d boxPose =
        at(Vector3d(1.0, 0.5, 0.2), Eigen::AngleAxisd(0.7, Vector3d(0.3, 1, 0.2).normalized()));
    CollisionWorld w;
    const int s = w.addBody("sphere", ShapeSpec::sphere(r), boxPose * at(row.centre));
    const int b = w.addBody("box", ShapeSpec::box(half), boxPose);
    // analytic: distance from the row.centre to the box, minus r (inside: minus the depth)
    const Vector3d clamped = row.centre.cwiseMax(-half).cwiseMin(half);
    double expected;
    if ((clamped - row.centre).norm() > 0)
        expected = (row.centre - clamped).norm() - r;
    else
        expected = -(half - row.centre.cwiseAbs()).minCoeff() - r;
    const ClosestPoints c = w.closest(s, b);
    VERIFY(agrees(c, expected, "sphere-box"));
    if (expected > 0) // the witness point on the box is the clamped row.centre
        VERIFY2((c.onB - boxPose * clamped).norm() < 1e-6,
                argf("witness off by %1 m", (c.onB - boxPose * clamped).norm()));
}

namespace {
struct CapsuleCapsuleRow {
    Vector3d position;
    Vector3d axis;
};
} // namespace

MAXLOAD_DATA_TEST(capsuleCapsule, CapsuleCapsuleRow,
                  {{"parallel, side by side", {Vector3d(0.5, 0, 0), Vector3d(0, 0, 1)}},
                   {"crossed, perpendicular", {Vector3d(0.1, 0.4, 0.2), Vector3d(1, 0, 0)}},
                   {"skew, ends closest", {Vector3d(0.2, 0.3, 0.9), Vector3d(1, 1, 1)}},
                   {"collinear, end to end", {Vector3d(0, 0, 0.75), Vector3d(0, 0, 1)}},
                   {"crossing, penetrating", {Vector3d(0.05, 0.0, 0.1), Vector3d(0, 1, 0)}}}) {
    const double ra = 0.06, ha = 0.25, rb = 0.04, hb = 0.2;
    const Vector3d u = row.axis.normalized();
    const Eigen::AngleAxisd rot(Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), u));
    CollisionWorld w;
    const int a = w.addBody("link a", ShapeSpec::capsule(ra, ha));
    const int b = w.addBody("link b", ShapeSpec::capsule(rb, hb), at(row.position, rot));
    const double seg = segmentDistance(Vector3d(0, 0, -ha), Vector3d(0, 0, ha),
                                       row.position - hb * u, row.position + hb * u);
    const double expected = seg - ra - rb;
    VERIFY(agrees(w.closest(a, b), expected, "capsule-capsule"));
}

MAXLOAD_TEST(boxBoxRotated) {
    // a unit cube turned 45 degrees about z, its edge facing a second cube's face
    CollisionWorld w;
    const int a = w.addBody("a", ShapeSpec::box(Vector3d(0.5, 0.5, 0.5)),
                            at(Vector3d::Zero(), Eigen::AngleAxisd(M_PI / 4, Vector3d::UnitZ())));
    const double gap = 0.123;
    const int b = w.addBody("b", ShapeSpec::box(Vector3d(0.5, 0.5, 0.5)),
                            at(Vector3d(std::sqrt(0.5) + gap + 0.5, 0.0, 0.2)));
    const ClosestPoints c = w.closest(a, b);
    VERIFY(c.valid);
    VERIFY2(std::fabs(c.distance - gap) < 1e-6, str(c.distance, 'g', 12));
    VERIFY(std::fabs(c.onA.x() - std::sqrt(0.5)) < 1e-6 && std::fabs(c.onA.y()) < 1e-6);
}

// The bounding-sphere bound the clearance rows use to skip far pairs (RobotGeometry::closestAt)
// never exceeds the distance GJK measures (to GJK's accuracy), for every pair of shapes at
// random poses, and is the distance itself for two spheres.
MAXLOAD_TEST(distanceLowerBoundBelowDistance) {
    CollisionWorld w;
    const std::vector<ShapeSpec> shapes{
        ShapeSpec::sphere(0.2), ShapeSpec::box(Vector3d(0.3, 0.1, 0.5)),
        ShapeSpec::capsule(0.05, 0.3), ShapeSpec::cylinder(0.1, 0.2)};
    std::vector<int> ids;
    for (size_t k = 0; k < shapes.size(); ++k)
        ids.push_back(w.addBody("s" + std::to_string(k), shapes[k]));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    int measured = 0;
    for (int trial = 0; trial < 200; ++trial) {
        for (int id : ids)
            w.setPose(id,
                      at(Vector3d(u(rng), u(rng), u(rng)),
                         Eigen::AngleAxisd(u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized())));
        for (size_t a = 0; a < ids.size(); ++a)
            for (size_t b = a + 1; b < ids.size(); ++b) {
                const ClosestPoints c = w.closest(ids[a], ids[b]);
                if (!c.valid) continue;
                ++measured;
                const double bound = w.distanceLowerBound(ids[a], ids[b]);
                VERIFY2(bound <= c.distance + 1e-6,
                        argf("bound %1 above the distance %2", bound, c.distance));
            }
    }
    VERIFY2(measured > 1000, argf("%1 pairs measured", measured));
    // a small sphere off each shape's farthest point (a box's corner, a capsule's cap, a
    // cylinder's rim) along the line from its origin: there the bound is the distance itself
    const double gap = 0.05, rs = 0.01;
    const std::vector<std::pair<ShapeSpec, Vector3d>> tight{
        {ShapeSpec::box(Vector3d(0.3, 0.1, 0.5)), Vector3d(0.3, 0.1, 0.5)},
        {ShapeSpec::capsule(0.05, 0.3), Vector3d(0, 0, 0.35)},
        {ShapeSpec::cylinder(0.1, 0.2), Vector3d(0.1, 0, 0.2)}};
    for (const auto& [shape, far] : tight) {
        CollisionWorld pair;
        const int s0 = pair.addBody("shape", shape),
                  s1 = pair.addBody("probe", ShapeSpec::sphere(rs));
        pair.setPose(s1, at(far.normalized() * (far.norm() + gap + rs)));
        const ClosestPoints c = pair.closest(s0, s1);
        VERIFY(c.valid);
        VERIFY2(std::fabs(c.distance - gap) < 1e-6, str(c.distance, 'g', 12));
        VERIFY2(std::fabs(pair.distanceLowerBound(s0, s1) - gap) < 1e-9,
                str(pair.distanceLowerBound(s0, s1), 'g', 12));
    }
    // two spheres: the bound is the distance itself
    CollisionWorld two;
    const int p = two.addBody("p", ShapeSpec::sphere(0.2)),
              q = two.addBody("q", ShapeSpec::sphere(0.3));
    two.setPose(q, at(Vector3d(1.0, 0.0, 0.0)));
    VERIFY2(std::fabs(two.distanceLowerBound(p, q) - 0.5) < 1e-12,
            str(two.distanceLowerBound(p, q), 'g', 12));
}

MAXLOAD_TEST(badShapesRefused) {
    CollisionWorld w;
    VERIFY_THROWS(std::invalid_argument, w.addBody("s", ShapeSpec::sphere(0.0)));
    VERIFY_THROWS(std::invalid_argument, w.addBody("s", ShapeSpec::sphere(std::nan(""))));
    VERIFY_THROWS(std::invalid_argument, w.addBody("b", ShapeSpec::box(Vector3d(0.1, -0.1, 0.1))));
    VERIFY_THROWS(std::invalid_argument, w.addBody("c", ShapeSpec::capsule(-1, 0.2)));
    COMPARE(w.size(), 0);
    VERIFY_THROWS(std::out_of_range, w.closest(0, 1));
}

namespace {
struct SceneGeometryErrorsNamedRow {
    std::string path;
    std::string value;
    std::string message;
};
} // namespace

MAXLOAD_DATA_TEST(
    sceneGeometryErrorsNamed, SceneGeometryErrorsNamedRow,
    {{"unknown joint",
      {"geometry.links.1.joint", "\"elbow\"", "/geometry/links/1/joint: no joint named \"elbow\""}},
     {"negative radius",
      {"geometry.links.2.radius", "-0.1", "/geometry/links/2/radius: link radius must be > 0 m"}},
     {"bad shape",
      {"geometry.obstacles.0.shape", "\"cone\"",
       "/geometry/obstacles/0/shape: must be \"box\" or \"sphere\""}},
     {"flat box",
      {"geometry.obstacles.0.half_extents", "[0.1, 0, 0.1]",
       "/geometry/obstacles/0/half_extents: every half extent must be > 0 m"}},
     {"negative clearance", {"geometry.clearance", "-1", "/geometry/clearance: must be >= 0 m"}},
     {"box link with a radius",
      {"geometry.links.0",
       R"({"joint": "x_b", "shape": "box", "radius": 0.1, "half_extents": [0.2, 0.1, 0.1]})",
       "/geometry/links/0/radius: a box link takes half_extents, center and rotation, not "
       "radius"}},
     {"capsule link with half extents",
      {"geometry.links.1", R"({"joint": "theta0", "radius": 0.1, "half_extents": [0.2, 0.1, 0.1]})",
       "/geometry/links/1/half_extents: a capsule link takes radius, from and to"}},
     {"flat box link",
      {"geometry.links.0", R"({"joint": "x_b", "shape": "box", "half_extents": [0.2, -0.1, 0.1]})",
       "/geometry/links/0/half_extents: every half extent must be > 0 m"}},
     {"load radius and density",
      {"geometry.load", R"({"radius": 0.05, "density": 2700})",
       "/geometry/load: give the load's radius or its "
       "density (one of them)"}},
     {"empty load",
      {"geometry.load", "{}", "/geometry/load: give the load's radius or its density"}},
     {"zero density",
      {"geometry.load", R"({"density": 0})",
       "/geometry/load/density: must be 1 to 100000 kg/m^3 (got 0)"}},
     {"vanishing density",
      {"geometry.load", R"({"density": 1e-310})",
       "/geometry/load/density: must be 1 to 100000 kg/m^3"}},
     {"flat track",
      {"geometry.track", R"({"position": [1, 0, -0.69], "half_extents": [1, 0, 0.02]})",
       "/geometry/track/half_extents: every half extent must be > 0 m"}},
     {"track without position",
      {"geometry.track", R"({"half_extents": [1, 0.1, 0.02]})", "/geometry/track/position"}},
     {"no samples",
      {"geometry.samples_per_interval", "0",
       "/geometry/samples_per_interval: must be 1 (the nodes only)"}},
     {"fractional samples",
      {"geometry.samples_per_interval", "2.5",
       "/geometry/samples_per_interval: must be an integer"}}}) {
    Json doc = geometryDocument(true);
    applyOverride(doc, row.path, row.value);
    try {
        scenarioFromJson(doc);
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(contains(e.what(), row.message), e.what());
    }
}

MAXLOAD_TEST(initialPathThroughObstacle) {
    // The initial trajectory moves the tool on the straight line through the crate: the load
    // sphere collides there, and the reported distance is the analytic sphere-box one.
    const Scenario sc = scenarioFromJson(geometryDocument(true)).scenario;
    const Trajectory t = initialTrajectory(sc, 0.0);
    const ClearanceReport r = clearanceAlong(sc, t);
    COMPARE(static_cast<int>(r.nodes.size()), sc.task.points + 1);
    VERIFY(r.collidingNodes > 0);
    VERIFY2(r.minPair.ends_with("obstacle crate"), r.minPair.c_str());
    // the load - crate pair at the deepest node against the analytic sphere-box distance
    RobotGeometry g(sc);
    g.closestAt(t.q.col(r.minNode));
    int loadCrate = -1;
    for (int k = 0; k < g.pairCount(); ++k)
        if (g.pairName(k) == "load - obstacle crate") loadCrate = k;
    VERIFY(loadCrate >= 0);
    const Vector3d tool = toolPosition(sc.model, t.q.col(r.minNode));
    const Vector3d c(0.9, 0.3, 0.3), half(0.05, 0.05, 0.05);
    const Vector3d rel = tool - c, clamped = rel.cwiseMax(-half).cwiseMin(half);
    const double analytic = (rel - clamped).norm() > 0 ? (rel - clamped).norm() - 0.05
                                                       : -(half - rel.cwiseAbs()).minCoeff() - 0.05;
    const double got = g.pairDistances()[static_cast<size_t>(loadCrate)];
    VERIFY2(std::fabs(got - analytic) < 1e-6, argf("load - crate %1, analytic %2", got, analytic));
    VERIFY(got < 0); // the load passes through the crate
    INFOF("initial path: %d of %zu nodes colliding, deepest %.4f m (%s) at t = %.3f s",
          r.collidingNodes, r.nodes.size(), r.minimum, r.minPair.c_str(), t.time(r.minNode));
}

MAXLOAD_TEST(clearPathWithoutObstacles) {
    const Scenario sc = scenarioFromJson(geometryDocument(false)).scenario;
    const Trajectory t = initialTrajectory(sc, 0.0);
    const ClearanceReport r = clearanceAlong(sc, t);
    COMPARE(r.collidingNodes, 0);
    VERIFY(r.minimum > 0.0);
    RobotGeometry g(sc);
    COMPARE(g.pairCount(), 4 /* links - floor */ + 1 /* load - floor */ +
                               3 /* non-adjacent links */ + 3 /* load - links */);
    INFOF("without obstacles: smallest clearance %.4f m (%s) at node %d", r.minimum,
          r.minPair.c_str(), r.minNode);
    // a scene without a geometry section has nothing to check
    const ClearanceReport none = clearanceAlong(maxload::test::paperScenario(), t);
    VERIFY(none.nodes.empty());
}

namespace {
struct DistanceGradientMatchesFiniteDifferencesRow {
    std::string pair;
    int node;
};
std::vector<Named<DistanceGradientMatchesFiniteDifferencesRow>>
distanceGradientMatchesFiniteDifferencesRows() {
    std::vector<Named<DistanceGradientMatchesFiniteDifferencesRow>> rows;
    rows.push_back({"load - crate, approaching", {"load - obstacle crate", 8}});
    rows.push_back({"forearm - crate, approaching", {"link theta2 - obstacle crate", 8}});
    rows.push_back({"forearm - floor", {"link theta2 - floor", 20}});
    rows.push_back({"column - forearm (link - link)", {"link theta0 - link theta2", 30}});
    rows.push_back({"load - upper arm (load - link)", {"load - link theta1", 40}});
    rows.push_back({"base - crate (prismatic x_b)", {"link x_b - obstacle crate", 10}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(distanceGradientMatchesFiniteDifferences,
                  DistanceGradientMatchesFiniteDifferencesRow,
                  (distanceGradientMatchesFiniteDifferencesRows())) {
    // n . (J_A p_A - J_B p_B) against central differences of Bullet's distance in every joint.
    const Scenario sc = scenarioFromJson(geometryDocument(true)).scenario;
    const Trajectory t = initialTrajectory(sc, 0.0);
    RobotGeometry g(sc);
    int k = -1;
    for (int i = 0; i < g.pairCount(); ++i)
        if (g.pairName(i) == row.pair) k = i;
    VERIFY2(k >= 0, row.pair);
    const Eigen::VectorXd q = t.q.col(row.node);
    g.closestAt(q);
    const double d0 = g.pairDistances()[static_cast<size_t>(k)];
    VERIFY(d0 > 0); // separated: the distance is smooth
    const Eigen::VectorXd grad = g.distanceGradient(k);
    Eigen::VectorXd fd(q.size());
    const double h = 1e-6;
    for (int i = 0; i < q.size(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp(i) += h, qm(i) -= h;
        g.closestAt(qp);
        const double dp = g.pairDistances()[static_cast<size_t>(k)];
        g.closestAt(qm);
        const double dm = g.pairDistances()[static_cast<size_t>(k)];
        fd(i) = (dp - dm) / (2 * h);
    }
    const double err = (grad - fd).cwiseAbs().maxCoeff() / std::max(1.0, fd.cwiseAbs().maxCoeff());
    VERIFY2(err < 1e-6, argf("gradient error %1", err));
    VERIFY(grad.cwiseAbs().maxCoeff() > 1e-3); // it moves with q
    INFOF("%s at node %d: d = %.4f m, |grad| = %.4f, relative error %.1e", row.pair.c_str(),
          row.node, d0, grad.norm(), err);
}

MAXLOAD_TEST(resultReportsClearance) {
    // The ILP's result carries the clearance of the initial and the optimal trajectory, and the
    // JSON summary and CSV show them; a scene without geometry gives nulls and empty cells.
    const Scenario sc = scenarioFromJson(geometryDocument(true)).scenario;
    IlpSolver solver(sc);
    const IlpResult r = solver.solve();
    COMPARE(static_cast<int>(r.initialClearance.nodes.size()), sc.task.points + 1);
    COMPARE(static_cast<int>(r.clearance.nodes.size()), sc.task.points + 1);
    VERIFY(r.initialClearance.collidingNodes > 0);
    const Json j = resultSummaryJson(sc, r);
    VERIFY(j["min_clearance_initial"].is_number());
    COMPARE(j["min_clearance_initial"].get<double>(), r.initialClearance.minimum);
    COMPARE(j["colliding_nodes_initial"].get<int>(), r.initialClearance.collidingNodes);
    COMPARE(j["clearance_required"].get<double>(), 0.02);
    std::ostringstream csv;
    writeTrajectoryCsv(csv, sc, r.optimal);
    std::istringstream in(csv.str());
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    VERIFY(header.ends_with(",min_clearance"));
    const double cell = std::stod(first.substr(first.rfind(',') + 1));
    VERIFY(std::fabs(cell - r.clearance.nodes.front().distance) < 1e-12);

    const Scenario plain = maxload::test::paperScenario();
    IlpSolver ps(plain);
    const IlpResult pr = ps.solve();
    VERIFY(pr.clearance.nodes.empty());
    VERIFY(resultSummaryJson(plain, pr)["min_clearance"].is_null());
}

MAXLOAD_TEST(optimalTrajectoryKeepsClearance) {
    // The ILP with the linearized clearance rows: the initial straight path runs through the
    // crate, the optimal trajectory keeps d >= d_min at every node, and between the nodes (a 20x
    // finer grid, joints interpolated linearly) within 1 mm of it, because the ILP
    // also checks 3 points inside every interval (geometry.samples_per_interval = 4). Measured:
    // 0.09 mm below d_min; with the nodes only (samples_per_interval = 1) 5.2 mm, with 2 1.1 mm.
    const Scenario sc = scenarioFromJson(geometryDocument(true)).scenario;
    IlpSolver solver(sc);
    const IlpResult r = solver.solve();
    COMPARE(r.status, IlpStatus::Converged);
    VERIFY(r.initialClearance.collidingNodes > 0);
    COMPARE(r.clearance.collidingNodes, 0);
    COMPARE(r.clearance.closeNodes, 0);
    VERIFY2(r.clearance.minimum >= sc.geometry.clearance - 1e-9, str(r.clearance.minimum, 'g', 12));
    RobotGeometry g(sc);
    double fine = kInf;
    for (int j = 0; j < r.optimal.points; ++j)
        for (int k = 0; k < 20; ++k) {
            const double a = k / 20.0;
            const Eigen::VectorXd q = (1 - a) * r.optimal.q.col(j) + a * r.optimal.q.col(j + 1);
            fine = std::min(fine, g.closestAt(q).distance);
        }
    VERIFY2(fine >= sc.geometry.clearance - 1e-3, str(fine, 'g', 12));
    COMPARE(r.clearance.fineMinimum, fine); // the report's own fine grid is the same one
    VERIFY(r.checks.defect <= 1e-10);
    INFOF("with the crate: m_L = %.6f kg; clearance at the nodes %.6f m (%s), on the 20x grid "
          "%.6f m; initial path %d colliding nodes, deepest %.4f m",
          r.loadMass, r.clearance.minimum, r.clearance.minPair.c_str(), fine,
          r.initialClearance.collidingNodes, r.initialClearance.minimum);
}

MAXLOAD_TEST(noObstacleSameLoad) {
    // Geometry without obstacles (links, base, floor, load): nothing comes near contact in a way
    // the free joints can change, so the ILP gives the paper scene's m_L.
    const Scenario sc = scenarioFromJson(geometryDocument(false)).scenario;
    const Scenario paper = maxload::test::paperScenario();
    IlpSolver a(sc), b(paper);
    const IlpResult ra = a.solve(), rb = b.solve();
    COMPARE(ra.status, IlpStatus::Converged);
    VERIFY2(std::fabs(ra.loadMass - rb.loadMass) < 1e-9,
            argf("%1 vs %2", ra.loadMass, rb.loadMass));
    COMPARE(ra.clearance.collidingNodes, 0);
}

namespace {
int pairNamed(const RobotGeometry& g, const std::string& name) {
    for (int k = 0; k < g.pairCount(); ++k)
        if (g.pairName(k) == name) return k;
    return -1;
}
/// Distance from a sphere to an axis-aligned box (centre c, half extents h), analytic.
double sphereToBox(const Vec3& p, double r, const Vec3& c, const Vec3& h) {
    const Vec3 q = (p - c).cwiseMax(-h).cwiseMin(h) + c; // the box point nearest p
    return (p - q).norm() - r;
}
} // namespace

MAXLOAD_TEST(boxLinkAndTrack) {
    // The base as a box on x_b and the track as a fixed box under it: the carriage is not
    // checked against its own track, every other link and the load are; distances are the
    // analytic ones.
    Json doc = geometryDocument(false);
    doc["geometry"]["links"][0] = Json::parse(
        R"({"joint": "x_b", "shape": "box", "center": [0, 0, -0.6], "half_extents": [0.2, 0.15, 0.06]})");
    doc["geometry"]["track"] =
        Json::parse(R"({"position": [1.0, 0, -0.69], "half_extents": [1.2, 0.08, 0.02]})");
    const Scenario sc = scenarioFromJson(doc).scenario;
    VERIFY(sc.geometry.links[0].shape == LinkGeometry::Shape::Box);
    RobotGeometry g(sc);
    COMPARE(pairNamed(g, "link x_b - track"), -1);
    const int columnTrack = pairNamed(g, "link theta0 - track");
    const int loadTrack = pairNamed(g, "load - track");
    const int baseFloor = pairNamed(g, "link x_b - floor");
    VERIFY(columnTrack >= 0 && loadTrack >= 0 && baseFloor >= 0);
    const Trajectory t = initialTrajectory(sc, 0.0);
    double worst = 0.0;
    for (int j : {0, 20, 50}) {
        g.closestAt(t.q.col(j));
        const auto& d = g.pairDistances();
        // the base box's bottom is 0.66 m below the track joint, the floor 0.8 m
        worst = std::max(worst, std::fabs(d[size_t(baseFloor)] - 0.14));
        const Vec3 tool = toolPosition(sc.model, t.q.col(j));
        worst = std::max(
            worst, std::fabs(d[size_t(loadTrack)] -
                             sphereToBox(tool, 0.05, Vec3(1.0, 0, -0.69), Vec3(1.2, 0.08, 0.02))));
        // the column capsule's lower end is 0.5 m below theta0, radius 0.08, above the track
        worst = std::max(worst, std::fabs(d[size_t(columnTrack)] - (0.67 - 0.5 - 0.08)));
    }
    VERIFY2(worst < 1e-9, str(worst));
    INFOF("base box, track: largest error against the analytic distances %.1e m", worst);
}

MAXLOAD_TEST(loadRadiusFromDensity) {
    // "load": {"density": rho}: the load sphere's radius follows m_L, r = (3 m / (4 pi rho))^(1/3);
    // the distance's derivative in m_L (the clearance rows' m_L coefficient) against central
    // differences; and the ILP keeps the clearance with the sphere at the optimal m_L.
    Json doc = geometryDocument(true);
    doc["geometry"]["load"] = Json::parse(R"({"density": 1000})");
    const Scenario sc = scenarioFromJson(doc).scenario;
    COMPARE(sc.geometry.loadDensity, 1000.0);
    RobotGeometry g(sc);
    const int k = pairNamed(g, "load - obstacle crate");
    VERIFY(k >= 0);
    const Trajectory t = initialTrajectory(sc, 0.0);
    const Eigen::VectorXd q = t.q.col(8); // approaching the crate
    const double m = 3.0;
    g.setLoadMass(m);
    g.closestAt(q);
    const double r = std::cbrt(3.0 * m / (4.0 * M_PI * 1000.0));
    int load = -1;
    for (int b = 0; b < g.world().size(); ++b)
        if (g.bodyKind(b) == RobotGeometry::BodyKind::Load) load = b;
    COMPARE(g.world().shape(load).radius, r);
    const double dm = g.distanceLoadDerivative(k);
    const double step = 1e-4;
    g.setLoadMass(m + step);
    g.closestAt(q);
    const double dPlus = g.pairDistances()[size_t(k)];
    g.setLoadMass(m - step);
    g.closestAt(q);
    const double dMinus = g.pairDistances()[size_t(k)];
    const double fd = (dPlus - dMinus) / (2 * step);
    VERIFY2(std::fabs(dm - fd) < 1e-6 * std::fabs(fd), argf("%1 against %2", dm, fd));

    IlpSolver solver(sc);
    const IlpResult res = solver.solve();
    COMPARE(res.status, IlpStatus::Converged);
    COMPARE(res.clearance.collidingNodes, 0);
    COMPARE(res.clearance.closeNodes, 0);
    VERIFY(res.clearance.fineMinimum >= sc.geometry.clearance - 1e-3);
    INFOF("load of density 1000 kg/m^3: d distance / d m_L %.6g m/kg (central difference %.6g); "
          "ILP m_L = %.6f kg, load radius %.4f m, clearance %.5f m at the nodes, %.5f m on the "
          "20x grid",
          dm, fd, res.loadMass, sc.geometry.loadRadiusAt(res.loadMass), res.clearance.minimum,
          res.clearance.fineMinimum);
}

MAXLOAD_TEST(endPoseInsideObstacleIsInfeasible) {
    // The crate moved onto the goal point: the goal pose is fixed by the task, so no trajectory
    // can keep d_min there. The solver says so before any LP, naming the pose and the pair.
    Json doc = geometryDocument(true);
    doc["geometry"]["obstacles"][0]["position"] = Json::array({1.3, 0.4, 0.3});
    const Scenario sc = scenarioFromJson(doc).scenario;
    IlpSolver solver(sc);
    const IlpResult r = solver.solve();
    COMPARE(r.status, IlpStatus::Infeasible);
    COMPARE(r.lpSolves, 0);
    VERIFY2(r.message.starts_with("at the goal pose (t = 2.4 s) "), r.message.c_str());
    VERIFY2(contains(r.message, "obstacle crate"), r.message);
    COMPARE(r.infeasibleGroups.size(), size_t(1));
    VERIFY(r.infeasibleGroups[0].starts_with("clearance at the goal pose"));
}

MAXLOAD_TEST_MAIN("TstGeometry")
