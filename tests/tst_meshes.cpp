// A URDF's collision meshes (issue: bring your own robot): the convex hull of a point set
// against a cube's known corners, faces and volume; a hull body's distances against the
// analytic ones of the box it is the hull of; a mesh found by every way ROS names a file
// (package:// beside the URDF or on ROS_PACKAGE_PATH, file://, relative), in STL (text and
// binary), OBJ and COLLADA (its unit applied, its up axis not), becoming the hull body of its
// link, with the same distances as the URDF's <box> of that size; a mesh not found or not
// readable becoming its link's stand-in capsule with a warning naming the file; bodies that meet
// at the zero pose left unchecked; a scene's hull bodies refused where they are not a body; and
// the bundled mesh scene between the capsules' load and the free one's.

#include "CoreTest.h"
#include "TestSupport.h"

#include "geometry/Clearance.h"
#include "geometry/CollisionWorld.h"
#include "geometry/ConvexHull.h"
#include "ilp/IlpSolver.h"
#include "scene/SceneLoader.h"
#include "urdf/MeshFile.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

using namespace maxload;
using namespace maxload::test;
namespace fs = std::filesystem;

namespace {

/// The 8 corners of a box of half extents h about the origin.
HullPoints boxCorners(const Vec3& h) {
    HullPoints c;
    for (int i = 0; i < 8; ++i)
        c.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(),
                       (i & 4 ? 1 : -1) * h.z());
    return c;
}

/// The 12 triangles of that box, counter-clockwise from outside, as corner indices.
std::vector<std::array<int, 3>> boxTriangles() {
    // faces by their four corners in counter-clockwise order seen from outside
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    std::vector<std::array<int, 3>> t;
    for (const auto& f : faces) {
        t.push_back({f[0], f[1], f[2]});
        t.push_back({f[0], f[2], f[3]});
    }
    return t;
}

std::string asciiStl(const HullPoints& v) {
    std::ostringstream s;
    s.precision(17);
    s << "solid box\n";
    for (const auto& t : boxTriangles()) {
        s << " facet normal 0 0 0\n  outer loop\n";
        for (int k : t) s << "   vertex " << v[k].x() << " " << v[k].y() << " " << v[k].z() << "\n";
        s << "  endloop\n endfacet\n";
    }
    s << "endsolid box\n";
    return s.str();
}

std::string binaryStl(const HullPoints& v) {
    std::string out(80, ' ');
    auto put = [&](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
    const auto t = boxTriangles();
    const uint32_t count = uint32_t(t.size());
    put(&count, 4);
    for (const auto& tri : t) {
        const float normal[3] = {0, 0, 0};
        put(normal, sizeof normal);
        for (int k : tri) {
            const float p[3] = {float(v[k].x()), float(v[k].y()), float(v[k].z())};
            put(p, sizeof p);
        }
        const uint16_t attributes = 0;
        put(&attributes, 2);
    }
    return out;
}

std::string obj(const HullPoints& v) {
    std::ostringstream s;
    s.precision(17);
    for (const auto& p : v) s << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (const auto& t : boxTriangles())
        s << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
    return s.str();
}

/// COLLADA in millimetres with Z up (as CAD exports it): ROS takes its unit and its own axes.
std::string collada(const HullPoints& v) {
    std::ostringstream s;
    s.precision(17);
    s << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="box" name="box"><mesh>
    <source id="box-pos"><float_array id="box-pos-array" count="24">)";
    for (const auto& p : v) s << 1000 * p.x() << " " << 1000 * p.y() << " " << 1000 * p.z() << " ";
    s << R"(</float_array>
      <technique_common><accessor source="#box-pos-array" count="8" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#box-vtx" offset="0"/><p>)";
    for (const auto& t : boxTriangles()) s << t[0] << " " << t[1] << " " << t[2] << " ";
    s << R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="box-node">
    <instance_geometry url="#box"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
    return s.str();
}

void writeFile(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

/// A two-joint arm on a rail: the arm link's <collision> is `geometry` at a turned origin.
std::string armUrdf(const std::string& geometry) {
    return R"(<robot name="t"><link name="base"/>)"
           R"(<link name="arm"><inertial><mass value="2"/><inertia ixx="0.02" iyy="0.03" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)"
           R"(<collision><origin xyz="0.3 0.02 -0.01" rpy="0.2 -0.4 0.7"/><geometry>)" +
           geometry +
           R"(</geometry></collision></link>)"
           R"(<link name="fore"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
           R"(<link name="tool"/>)"
           R"(<joint name="j" type="continuous"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit effort="5" velocity="2"/></joint>)"
           R"(<joint name="k" type="continuous"><parent link="arm"/><child link="fore"/><origin xyz="0.6 0 0"/><axis xyz="0 1 0"/><limit effort="5" velocity="2"/></joint>)"
           R"(<joint name="t" type="fixed"><parent link="fore"/><child link="tool"/><origin xyz="0.3 0 0"/></joint></robot>)";
}

/// A scene of that arm on a rail, its <collision> as link bodies, a sphere to be near.
Json armScene(const std::string& urdf) {
    Json doc = Json::parse(R"({"format_version": 1,
        "joints": [{"name": "x_b", "type": "prismatic", "axis": [1, 0, 0], "limits": {"lower": 0, "upper": 1},
                    "motor": {"K1": 100, "K2": 10}, "body": {"mass": 5}}],
        "robot": {"parent": "x_b", "origin": [0, 0, 0.5], "collision": true},
        "task": {"start": [0.9, 0.0, 0.5], "goal": [1.2, 0.3, 0.5], "duration": 1.0, "points": 10},
        "geometry": {"obstacles": [{"name": "ball", "shape": "sphere", "radius": 0.05, "position": [0.45, 0.35, 0.6]}]}})");
    doc["robot"]["urdf"] = urdf;
    return doc;
}

/// The joint frame's distances of the arm's body to the ball over a sweep of the joints.
std::vector<double> armDistances(const Scenario& sc) {
    RobotGeometry g(sc);
    std::vector<double> d;
    for (double x : {0.0, 0.3, 0.7})
        for (double th = -3.0; th <= 3.0; th += 0.25) {
            VecX q(3);
            q << x, th, 0.3;
            d.push_back(g.closestAt(q).distance);
        }
    return d;
}

const Vec3 kFileHalf(0.0625, 0.125, 0.25); ///< the mesh file's box (exact in binary floats)
const Vec3 kScale(2, 0.5, 1);              ///< the URDF's <mesh scale>: a (0.125, 0.0625, 0.25) box

struct MeshRow {
    std::string file;                ///< where the mesh is, from the test folder
    std::string filename;            ///< the URDF's <mesh filename>
    std::string format;              ///< stl, binary stl, obj, dae
    std::string rosPackagePath = ""; ///< ROS_PACKAGE_PATH, from the test folder ("": unset)
};

} // namespace

// A cube's 8 corners among points inside it and on its faces: the hull is the 8 corners, its
// 12 triangles face outward, its volume is the cube's; random points in a ball: every point
// inside every face's plane, the vertices among the points.
MAXLOAD_TEST(convexHullOfPoints) {
    HullPoints p = boxCorners(Vec3(0.5, 1.0, 2.0));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 200; ++k) p.emplace_back(0.5 * u(rng), u(rng), 2 * u(rng));
    for (int k = 0; k < 50; ++k) p.emplace_back(0.5, u(rng), 2 * u(rng)); // on a face
    const HullFaces h = convexHull(p);
    COMPARE(h.vertices.size(), size_t(8));
    for (const auto& v : h.vertices)
        VERIFY2((v.cwiseAbs() - Vec3(0.5, 1.0, 2.0)).norm() < 1e-15,
                argf("vertex %1", v.transpose()));
    COMPARE(h.triangles.size(), size_t(12));
    for (const auto& t : h.triangles) {
        const Vec3 n =
            (h.vertices[t[1]] - h.vertices[t[0]]).cross(h.vertices[t[2]] - h.vertices[t[0]]);
        VERIFY2(n.dot(h.vertices[t[0]]) > 0, "a triangle faces inward");
    }
    VERIFY2(std::fabs(convexHullVolume(h) - 8.0) < 1e-12, argf("volume %1", convexHullVolume(h)));

    HullPoints ball;
    for (int k = 0; k < 500; ++k) {
        Vec3 v(u(rng), u(rng), u(rng));
        if (v.norm() <= 1) ball.push_back(v);
    }
    const HullFaces b = convexHull(ball);
    double outside = 0;
    VERIFY(b.vertices.size() > 20 && b.vertices.size() < ball.size());
    for (const auto& t : b.triangles) {
        const Vec3 a = b.vertices[t[0]];
        const Vec3 n = (b.vertices[t[1]] - a).cross(b.vertices[t[2]] - a).normalized();
        for (const auto& q : ball) outside = std::max(outside, n.dot(q - a));
    }
    INFOF("farthest point outside a face: %.3g", outside);
    VERIFY2(outside < 1e-12, argf("a point %1 outside a face", outside));
    for (const auto& v : b.vertices)
        VERIFY(std::any_of(ball.begin(), ball.end(), [&](const Vec3& q) { return q == v; }));
    COMPARE(convexHullVertices(ball).size(), b.vertices.size());
}

// A hull body of a box's corners against a sphere, to the analytic distance of the box (1e-6 m,
// the geometry suite's tolerance), apart and overlapping, at turned poses; its bounding sphere
// a lower bound.
MAXLOAD_TEST(hullBodyDistancesAreTheBoxs) {
    const Vec3 h(0.1, 0.2, 0.3);
    CollisionWorld w;
    const int hull =
        w.addBody("hull", ShapeSpec::hull(std::make_shared<HullPoints>(boxCorners(h))));
    const int ball = w.addBody("ball", ShapeSpec::sphere(0.05));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    double worst = 0;
    int overlapping = 0;
    for (int k = 0; k < 200; ++k) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() =
            Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
        T.translation() = Vec3(u(rng), u(rng), u(rng)) * 0.2;
        const Vec3 c = Vec3(u(rng), u(rng), u(rng)) * 0.4;
        w.setPose(hull, T);
        Eigen::Isometry3d B = Eigen::Isometry3d::Identity();
        B.translation() = c;
        w.setPose(ball, B);
        // the analytic distance: the centre against the box in its frame, less the radius
        const Vec3 local = T.inverse() * c;
        const Vec3 outside = (local.cwiseAbs() - h).cwiseMax(0.0);
        const double inside = std::min(0.0, (local.cwiseAbs() - h).maxCoeff());
        const double analytic = outside.norm() + inside - 0.05;
        const ClosestPoints r = w.closest(hull, ball);
        VERIFY(r.valid);
        worst = std::max(worst, std::fabs(r.distance - analytic));
        VERIFY2(std::fabs(r.distance - analytic) < 1e-6,
                argf("pose %1: hull %2, analytic %3", k, r.distance, analytic));
        VERIFY(w.distanceLowerBound(hull, ball) <= analytic + 1e-12);
        overlapping += analytic < 0;
    }
    VERIFY(overlapping > 10);
    INFOF("worst |hull - analytic| %.3g m over 200 poses, %d overlapping", worst, overlapping);
    VERIFY_THROWS(std::invalid_argument,
                  w.addBody("three", ShapeSpec::hull(std::make_shared<HullPoints>(HullPoints(3)))));
}

// The issue's mesh rows: the file found as ROS would, read, and its hull the link's body: the
// corners of the scaled box in the joint frame, the distances those of the URDF's <box>.
MAXLOAD_DATA_TEST(
    meshBecomesItsLinksHull, MeshRow,
    ({
        {"stl, package:// beside the URDF",
         {"my_robot/meshes/arm.stl", "package://my_robot/meshes/arm.stl", "stl"}},
        {"binary stl, package:// on ROS_PACKAGE_PATH",
         {"ws/src/arm_description/meshes/arm.stl", "package://arm_description/meshes/arm.stl",
          "binary stl", "elsewhere:ws/src"}},
        {"obj, relative to the URDF", {"my_robot/meshes/arm.obj", "../meshes/arm.obj", "obj"}},
        {"dae in millimetres with z up, file://",
         {"my_robot/meshes/arm.dae", "file://FOLDER/my_robot/meshes/arm.dae", "dae"}},
    })) {
    TemporaryDir dir;
    const HullPoints file = boxCorners(kFileHalf);
    const std::string text = row.format == "stl"          ? asciiStl(file)
                             : row.format == "binary stl" ? binaryStl(file)
                             : row.format == "obj"        ? obj(file)
                                                          : collada(file);
    writeFile(fs::path(dir.path()) / row.file, text);
    std::string filename = row.filename;
    if (const size_t at = filename.find("FOLDER"); at != std::string::npos)
        filename.replace(at, 6, dir.path());
    const fs::path urdf = fs::path(dir.path()) / "my_robot/urdf/arm.urdf";
    writeFile(urdf, armUrdf("<mesh filename=\"" + filename + "\" scale=\"2 0.5 1\"/>"));
    writeFile(fs::path(dir.path()) / "box.urdf", armUrdf(R"(<box size="0.25 0.125 0.5"/>)"));
    std::string path;
    for (size_t at = 0; !row.rosPackagePath.empty() && at <= row.rosPackagePath.size();) {
        const size_t colon = std::min(row.rosPackagePath.find(':', at), row.rosPackagePath.size());
        path += (path.empty() ? "" : ":") + dir.path() + "/" +
                row.rosPackagePath.substr(at, colon - at);
        at = colon + 1;
    }
    if (path.empty())
        ::unsetenv("ROS_PACKAGE_PATH");
    else
        ::setenv("ROS_PACKAGE_PATH", path.c_str(), 1);
    const SceneDocument sd = expandRobot(armScene(urdf.string()), "");
    ::unsetenv("ROS_PACKAGE_PATH");
    for (const auto& w : sd.warnings) INFO(w.text());
    const Json& links = sd.doc["geometry"]["links"];
    COMPARE(links.size(), size_t(1));
    COMPARE(links[0]["shape"].get<std::string>(), std::string("hull"));
    COMPARE(links[0]["source"].get<std::string>(), filename);
    const Scenario mesh = scenarioFromDocument(sd).scenario;
    const LinkGeometry& body = mesh.geometry.links.at(0);
    COMPARE(body.shape, LinkGeometry::Shape::Hull);
    COMPARE(body.points->size(), size_t(8));
    // the corners of the scaled box, in the mesh's frame (float files: exact binary numbers)
    for (const Vec3& v : *body.points)
        VERIFY2((v.cwiseAbs() - kFileHalf.cwiseProduct(kScale)).norm() < 1e-12,
                argf("corner %1", v.transpose()));
    const Scenario box =
        scenarioFromDocument(expandRobot(armScene(dir.filePath("box.urdf")), "")).scenario;
    COMPARE(box.geometry.links.at(0).shape, LinkGeometry::Shape::Box);
    VERIFY((body.center - box.geometry.links[0].center).norm() < 1e-15);
    VERIFY((body.rotation - box.geometry.links[0].rotation).norm() < 1e-15);
    const std::vector<double> a = armDistances(mesh), b = armDistances(box);
    double worst = 0, nearest = kInf;
    for (size_t k = 0; k < a.size(); ++k) {
        worst = std::max(worst, std::fabs(a[k] - b[k]));
        nearest = std::min(nearest, b[k]);
        VERIFY2(std::fabs(a[k] - b[k]) < 1e-6, argf("pose %1: hull %2 m, box %3 m", k, a[k], b[k]));
    }
    VERIFY(nearest < 0); // the sweep passes through the ball
    INFOF("hull against box over %zu poses: worst %.3g m", a.size(), worst);
}

namespace {
struct UnreadRow {
    std::string content; ///< the mesh file's text ("": no file)
    std::string reasons; ///< what the warning says of it (any of them, separated by |)
    std::string file = "arm.obj";
};

/// The COLLADA file that crashes assimp 5.2.5 (found by fuzz_mesh; its first byte there picks
/// the format).
std::string crashingCollada() {
    std::ifstream in(std::string(MAXLOAD_SCENES_DIR) + "/../fuzz/regressions/fuzz_mesh/"
                                                       "collada-broken-unit",
                     std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return bytes.empty() ? bytes : bytes.substr(1);
}
} // namespace

// A mesh that is not there, or that assimp does not read, or crashes on (read apart, in a child
// process), or that is flat: the link's stand-in capsule (from its joint to what it carries, as
// thick as its inertia says) with a warning naming the file and why, and the scene still loads.
MAXLOAD_DATA_TEST(
    meshNotReadBecomesAStandInCapsule, UnreadRow,
    ({
        {"missing", {"", "not found (looked in"}},
        {"not a mesh", {"this is not a mesh\n\x01\x02", "not a mesh assimp reads"}},
        {"flat", {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n", "span no volume"}},
        {"empty", {"\n", "not a mesh assimp reads"}},
        // (a later assimp may refuse it instead of crashing: either is a mesh not read)
        {"a COLLADA file assimp crashes on",
         {crashingCollada(), "the mesh reader (assimp) crashed on it|not a mesh assimp reads",
          "arm.dae"}},
    })) {
    TemporaryDir dir;
    if (!row.content.empty()) writeFile(dir.filePath(row.file), row.content);
    writeFile(dir.filePath("arm.urdf"), armUrdf("<mesh filename=\"" + row.file + "\"/>"));
    const SceneDocument sd = expandRobot(armScene("arm.urdf"), dir.path());
    const Json& links = sd.doc["geometry"]["links"];
    COMPARE(links.size(), size_t(1));
    VERIFY(!links[0].contains("shape"));
    // from the joint to the tool 0.6 m along x; r = sqrt(2 I_min / m) = sqrt(2 0.01 / 2) = 0.1
    VERIFY(std::fabs(links[0]["radius"].get<double>() - 0.1) < 1e-15);
    COMPARE(links[0]["to"], Json::parse("[0.6, 0.0, 0.0]"));
    bool warned = false;
    std::vector<std::string> reasons;
    for (size_t at = 0; at <= row.reasons.size();) {
        const size_t bar = std::min(row.reasons.find('|', at), row.reasons.size());
        reasons.push_back(row.reasons.substr(at, bar - at));
        at = bar + 1;
    }
    for (const auto& w : sd.warnings)
        for (const auto& reason : reasons)
            warned = warned || (contains(w.message, "mesh '" + row.file + "' of link 'arm'") &&
                                contains(w.message, reason) &&
                                contains(w.message, "a capsule along the link stands for it"));
    std::string all;
    for (const auto& w : sd.warnings) all += w.text() + "\n";
    VERIFY2(warned, all);
    VERIFY(scenarioFromDocument(sd).scenario.geometry.links.size() == 1);
}

namespace {
struct BadHullRow {
    std::string body;  ///< /geometry/links/0
    std::string error; ///< what the loader says
};
} // namespace

MAXLOAD_DATA_TEST(
    badHullBodiesAreRefused, BadHullRow,
    ({
        {"three points",
         {R"({"joint": "theta1", "shape": "hull", "points": [[0,0,0],[1,0,0],[0,1,0]]})",
          "/geometry/links/0/points: must be an array of 4 to 10000 points [x, y, z] (got 3 "
          "points)"}},
        {"flat",
         {R"({"joint": "theta1", "shape": "hull", "points": [[0,0,0],[1,0,0],[0,1,0],[1,1,0]]})",
          "/geometry/links/0/points: the points lie on a plane or a line"}},
        {"a point not finite",
         {R"({"joint": "theta1", "shape": "hull", "points": [[0,0,0],[1,0,0],[0,1,0],[0,0,"x"]]})",
          "/geometry/links/0/points/3/2: \"x\" is not a number"}},
        {"a capsule's key",
         {R"({"joint": "theta1", "shape": "hull", "radius": 0.1, "points": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]})",
          "/geometry/links/0/radius: a hull link takes points, center, rotation and source, not "
          "radius"}},
        {"points on a capsule",
         {R"({"joint": "theta1", "radius": 0.1, "points": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]]})",
          "/geometry/links/0/points: a capsule link takes radius, from and to, not points"}},
        {"no points",
         {R"({"joint": "theta1", "shape": "hull"})", "/geometry/links/0/points: is missing"}},
    })) {
    Json doc = defaultDocument();
    doc["geometry"] = Json::object();
    doc["geometry"]["links"] = Json::array({Json::parse(row.body)});
    try {
        scenarioFromJson(doc);
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(contains(e.what(), row.error), e.what());
    }
}

// A hull written in a scene is the body the URDF's mesh made: the expanded document saved and
// read back gives the same points.
MAXLOAD_TEST(hullBodiesRoundTripThroughTheSceneFile) {
    TemporaryDir dir;
    writeFile(dir.filePath("arm.stl"), asciiStl(boxCorners(kFileHalf)));
    writeFile(dir.filePath("arm.urdf"), armUrdf(R"(<mesh filename="arm.stl"/>)"));
    const SceneDocument sd = expandRobot(armScene("arm.urdf"), dir.path());
    const Scenario a = scenarioFromDocument(sd).scenario;
    const Scenario b = scenarioFromJson(Json::parse(sd.doc.dump())).scenario;
    COMPARE(*a.geometry.links.at(0).points, *b.geometry.links.at(0).points);
}

// Link bodies that meet with every joint at 0 (two joints apart: not parent and child) are
// not checked against each other: expanded into /geometry/ignore_pairs with a note, and
// RobotGeometry has no such pair; bodies apart at 0 keep theirs. A scene's own ignore_pairs
// are read by joint name.
MAXLOAD_TEST(bodiesThatMeetAtZeroAreNotChecked) {
    TemporaryDir dir;
    // four links along x, a box on each
    const std::string inertial =
        R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
    auto link = [&](const std::string& name, const std::string& box) {
        return "<link name=\"" + name + "\">" + inertial +
               R"(<collision><origin xyz="0.15 0 0"/><geometry><box size=")" + box +
               R"("/></geometry></collision></link>)";
    };
    auto joint = [](const std::string& name, const std::string& parent, const std::string& child,
                    const std::string& x) {
        return "<joint name=\"" + name + R"(" type="continuous"><parent link=")" + parent +
               R"("/><child link=")" + child + R"("/><origin xyz=")" + x +
               R"( 0 0"/><axis xyz="0 0 1"/><limit effort="5" velocity="2"/></joint>)";
    };
    // a's box covers x in [-0.1, 0.4] of a's frame, c's [0.7, 0.8]: apart; with a 1.4 m box,
    // [-0.55, 0.85], a's reaches 0.15 m into c's; b's is parent or child of both
    auto chain = [&](const std::string& first) {
        writeFile(dir.filePath("chain.urdf"),
                  R"(<robot name="c"><link name="base"/>)" + link("a", first) +
                      link("b", "0.1 0.1 0.1") + link("c", "0.1 0.1 0.1") +
                      link("tool", "0.1 0.1 0.1") + joint("ja", "base", "a", "0") +
                      joint("jb", "a", "b", "0.3") + joint("jc", "b", "c", "0.3") +
                      joint("jt", "c", "tool", "0.3") + "</robot>");
    };
    Json doc = armScene("chain.urdf");
    doc["robot"]["tool_link"] = "tool";
    doc["robot"]["locked"] = Json{{"jt", 0.0}};
    doc["redundancy"] = Json::parse(
        R"([{"name": "hold_jb", "offset": 0, "coefficients": {"jb": 1}, "prescribes": "jb"}])");
    doc["task"]["redundancy"] = Json::parse(R"({"hold_jb": {"start": 0.5, "end": 0.5}})");
    chain("0.5 0.1 0.1");
    const SceneDocument apart = expandRobot(doc, dir.path());
    VERIFY(!apart.doc["geometry"].contains("ignore_pairs"));
    chain("1.4 0.1 0.1");
    const SceneDocument met = expandRobot(doc, dir.path());
    COMPARE(met.doc["geometry"]["ignore_pairs"], Json::parse(R"([["ja", "jc"]])"));
    bool noted = false;
    for (const auto& w : met.warnings)
        noted = noted || contains(w.message, "the link bodies on 'ja' and 'jc' overlap with "
                                             "every joint at 0");
    std::string notes;
    for (const auto& w : met.warnings) notes += w.text() + "\n";
    VERIFY2(noted, notes);
    const Scenario sc = scenarioFromDocument(met).scenario;
    RobotGeometry g(sc);
    for (int k = 0; k < g.pairCount(); ++k)
        VERIFY2(g.pairName(k) != "link ja - link jc", "the pair is checked");
    // without the list, those pairs and no other come back: a's box against jc's two (c's own
    // and the tool's, merged into jc's body)
    Json without = met.doc;
    without["geometry"].erase("ignore_pairs");
    const Scenario checked = scenarioFromJson(without).scenario;
    RobotGeometry all(checked);
    COMPARE(all.pairCount(), g.pairCount() + 2);
}

namespace {
struct BadPairRow {
    std::string pairs;
    std::string error;
};
} // namespace

MAXLOAD_DATA_TEST(
    badIgnorePairsAreRefused, BadPairRow,
    ({
        {"not an array", {R"("theta1")", "/geometry/ignore_pairs: must be an array"}},
        {"not a pair",
         {R"([["theta1"]])", "/geometry/ignore_pairs/0: must be a pair of joint names"}},
        {"an unknown joint",
         {R"([["theta1", "elbow"]])", "/geometry/ignore_pairs/0/1: no joint named \"elbow\""}},
        {"one joint twice",
         {R"([["theta1", "theta1"]])", "/geometry/ignore_pairs/0: names one joint twice"}},
    })) {
    Json doc = defaultDocument();
    doc["geometry"] = Json::object();
    doc["geometry"]["ignore_pairs"] = Json::parse(row.pairs);
    try {
        scenarioFromJson(doc);
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(contains(e.what(), row.error), e.what());
    }
}

// The bundled mesh scene (scenes/puma_tracked_obstacle_meshes.json): the URDF's STL links, each
// a 16-sided prism inside the crate scene's cylinder, are hull bodies of 32 corners inside the
// crate scene's capsules; so every clearance is at least the capsules' and m_L lies between the
// crate scene's and the scene's without the crate (a body that shrinks can only free the path).
MAXLOAD_TEST(bundledMeshSceneLiesBetweenCapsulesAndNone) {
    const Scenario meshes =
        loadScenarioFile(scenePath("puma_tracked_obstacle_meshes.json")).scenario;
    const Scenario capsules =
        loadScenarioFile(scenePath("puma_tracked_obstacle_urdf.json")).scenario;
    int hulls = 0;
    for (const LinkGeometry& l : meshes.geometry.links)
        if (l.shape == LinkGeometry::Shape::Hull) {
            ++hulls;
            COMPARE(l.points->size(), size_t(32));
            COMPARE(l.source.substr(0, 12), std::string("meshes/puma_"));
        }
    COMPARE(hulls, 3);
    // the same poses: every pair at least as far apart as with the capsules
    RobotGeometry a(meshes), b(capsules);
    COMPARE(a.pairCount(), b.pairCount());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int k = 0; k < 50; ++k) {
        VecX q(4);
        q << u(rng), u(rng), u(rng), 0.5 + 0.5 * u(rng);
        a.closestAt(q), b.closestAt(q);
        for (int p = 0; p < a.pairCount(); ++p)
            VERIFY2(a.pairDistances()[size_t(p)] >= b.pairDistances()[size_t(p)] - 1e-9,
                    argf("%1: hull %2 m, capsule %3 m", a.pairName(p), a.pairDistances()[size_t(p)],
                         b.pairDistances()[size_t(p)]));
    }
    const IlpResult rm = IlpSolver(meshes).solve(), rc = IlpSolver(capsules).solve();
    Scenario free = capsules;
    free.geometry.obstacles.clear();
    const IlpResult rf = IlpSolver(free).solve();
    for (const IlpResult* r : {&rm, &rc, &rf}) COMPARE(r->status, IlpStatus::Converged);
    VERIFY2(
        rc.loadMass - 1e-9 <= rm.loadMass && rm.loadMass <= rf.loadMass + 1e-9,
        argf("m_L: capsules %1, meshes %2, no crate %3", rc.loadMass, rm.loadMass, rf.loadMass));
    VERIFY(clearanceAlong(meshes, rm.optimal).fineMinimum >= meshes.geometry.clearance - 1e-6);
    INFOF("m_L: capsules %.9g, meshes %.9g, no crate %.9g kg", rc.loadMass, rm.loadMass,
          rf.loadMass);
}

MAXLOAD_TEST_MAIN("TstMeshes")
