// The URDF importer (core/urdf, docs/urdf.md): the paper's robot written as a URDF is the
// scene's robot to the last bit and gives its result; inertial frames, fixed joints, locks and
// motors as URDF defines them, against hand computations; every malformed URDF of the list is
// refused with an error that names its element. The tests that read the third-party URDFs of
// ../shared/robots say so and are skipped when that folder is absent.

#include "CoreTest.h"
#include "TestSupport.h"

#include "dynamics/Dynamics.h"
#include "geometry/Clearance.h"
#include "ilp/IlpSolver.h"
#include "report/Export.h"
#include "scene/SceneLoader.h"
#include "urdf/UrdfImporter.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <unsupported/Eigen/AutoDiff>
#include <urdf_parser/urdf_parser.h>

using namespace maxload;
using namespace maxload::test;

namespace {

std::string scene(const std::string& name) {
    return std::string(MAXLOAD_SCENES_DIR) + "/" + name;
}

/// The largest difference between two models' joints, bodies, motors and tool (0: identical).
double modelDifference(const RobotModel& a, const RobotModel& b, std::string& where) {
    double worst = a.dof() == b.dof() ? 0.0 : kInf;
    auto note = [&](double d, const std::string& w) {
        if (d > worst) worst = d, where = w;
    };
    for (int i = 0; i < std::min(a.dof(), b.dof()); ++i) {
        const Joint &x = a.joint(i), &y = b.joint(i);
        const std::string n = x.name + "/" + y.name;
        note(x.name == y.name && x.type == y.type && x.parent == y.parent ? 0.0 : kInf,
             n + " tree");
        note((x.origin - y.origin).cwiseAbs().maxCoeff(), n + " origin");
        note((x.rotation - y.rotation).cwiseAbs().maxCoeff(), n + " rotation");
        note((x.axis - y.axis).cwiseAbs().maxCoeff(), n + " axis");
        note(x.lower == y.lower && x.upper == y.upper ? 0.0 : kInf, n + " limits");
        note(std::fabs(x.motor.K1 - y.motor.K1), n + " K1");
        note(std::fabs(x.motor.K2 - y.motor.K2), n + " K2");
        note(std::fabs(x.body.mass - y.body.mass), n + " mass");
        note((x.body.com - y.body.com).cwiseAbs().maxCoeff(), n + " com");
        note((x.body.inertia - y.body.inertia).cwiseAbs().maxCoeff(), n + " inertia");
    }
    note(a.toolParent() == b.toolParent() ? 0.0 : kInf, "tool joint");
    note((a.toolPoint() - b.toolPoint()).cwiseAbs().maxCoeff(), "tool point");
    note(a.base().kind == b.base().kind && a.base().joints == b.base().joints ? 0.0 : kInf, "base");
    return worst;
}

} // namespace

MAXLOAD_TEST(paperRobotFromUrdfIsTheSceneRobot) {
    const LoadedScenario urdf = loadScenarioFile(scene("puma_tracked_urdf.json"));
    const LoadedScenario json = loadScenarioFile(scene("puma_tracked.json"));
    std::string where;
    const double d = modelDifference(urdf.scenario.model, json.scenario.model, where);
    VERIFY2(d == 0.0, argf("the models differ by %1 at %2", d, where));
}

/// The CSV's cells as numbers, row by row (an empty cell: NaN, compared as such).
std::vector<std::vector<double>> csvCells(const std::string& text, std::string& header) {
    std::istringstream in(text);
    std::getline(in, header);
    std::vector<std::vector<double>> rows;
    for (std::string line; std::getline(in, line);) {
        std::vector<double> row;
        std::istringstream cells(line);
        for (std::string c; std::getline(cells, c, ',');)
            row.push_back(c.empty() ? std::nan("") : std::stod(c));
        rows.push_back(row);
    }
    return rows;
}

// The issue's figure: the same m_L to 1e-9 relative and the same CSV to 1e-9. The model is the
// same to the last bit (above), so the runs are too; the tolerance is what is promised.
MAXLOAD_TEST(paperRobotFromUrdfGivesTheSceneResult) {
    const Scenario a = loadScenarioFile(scene("puma_tracked_urdf.json")).scenario;
    const Scenario b = loadScenarioFile(scene("puma_tracked.json")).scenario;
    const IlpResult ra = IlpSolver(a).solve(), rb = IlpSolver(b).solve();
    VERIFY(ra.status == IlpStatus::Converged && rb.status == IlpStatus::Converged);
    VERIFY2(std::fabs(ra.loadMass - rb.loadMass) <= 1e-9 * rb.loadMass,
            argf("m_L %1 from the URDF, %2 from the scene", ra.loadMass, rb.loadMass));
    std::ostringstream ca, cb;
    writeTrajectoryCsv(ca, a, ra.optimal);
    writeTrajectoryCsv(cb, b, rb.optimal);
    std::string ha, hb;
    const auto xa = csvCells(ca.str(), ha), xb = csvCells(cb.str(), hb);
    COMPARE(ha, hb);
    COMPARE(xa.size(), xb.size());
    double worst = 0;
    for (size_t i = 0; i < xa.size(); ++i) {
        COMPARE(xa[i].size(), xb[i].size());
        for (size_t k = 0; k < xa[i].size(); ++k) {
            VERIFY(std::isnan(xa[i][k]) == std::isnan(xb[i][k]));
            if (!std::isnan(xa[i][k]))
                worst = std::max(worst, std::fabs(xa[i][k] - xb[i][k]) /
                                            std::max(1.0, std::fabs(xb[i][k])));
        }
    }
    VERIFY2(worst <= 1e-9, argf("the CSVs differ by %1", worst));
}

namespace {
/// A URDF of two links and a joint between them, its parts given.
std::string twoLinks(const std::string& joint, const std::string& childInertial,
                     const std::string& extra = "") {
    return R"(<robot name="t"><link name="base"/>)"
           R"(<link name="arm">)" +
           childInertial + R"(</link>)" + joint + extra + "</robot>";
}
const std::string kUnitInertial =
    R"(<inertial><mass value="2"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>)";
std::string revolute(const std::string& name = "j", const std::string& inner = "") {
    return R"(<joint name=")" + name +
           R"(" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>)"
           R"(<limit lower="-1" upper="1" effort="5" velocity="2"/>)" +
           inner + "</joint>";
}
Mat3 rpyRotation(double r, double p, double y) { // URDF: R = Rz(y) Ry(p) Rx(r)
    return (Eigen::AngleAxisd(y, Vec3::UnitZ()) * Eigen::AngleAxisd(p, Vec3::UnitY()) *
            Eigen::AngleAxisd(r, Vec3::UnitX()))
        .toRotationMatrix();
}
/// The inertia about the body's own centre of mass from one about the origin, and back.
Mat3 aboutOrigin(const RigidBody& b) {
    return b.inertia +
           b.mass * (b.com.squaredNorm() * Mat3::Identity() - b.com * b.com.transpose());
}
} // namespace

// <inertial> with a turned frame: the tensor as R I R^T, the centre of mass at its xyz; the
// rotation built here from three elementary turns, as URDF defines rpy.
MAXLOAD_TEST(inertialFrameTurnsTheTensor) {
    const std::string inertial =
        R"(<inertial><origin xyz="0.1 0.2 0.3" rpy="0.3 -0.4 1.1"/><mass value="3"/>)"
        R"(<inertia ixx="0.5" iyy="0.4" izz="0.3" ixy="0.01" ixz="0.02" iyz="-0.03"/></inertial>)";
    UrdfImportOptions o;
    o.toolLink = "arm";
    const UrdfRobot r = importUrdf(twoLinks(revolute(), inertial), o);
    COMPARE(r.joints.size(), size_t(1));
    Mat3 I;
    I << 0.5, 0.01, 0.02, 0.01, 0.4, -0.03, 0.02, -0.03, 0.3;
    const Mat3 R = rpyRotation(0.3, -0.4, 1.1);
    const RigidBody& b = r.joints[0].body;
    COMPARE(b.mass, 3.0);
    VERIFY((b.com - Vec3(0.1, 0.2, 0.3)).norm() == 0.0);
    const double err = (b.inertia - R * I * R.transpose()).cwiseAbs().maxCoeff();
    VERIFY2(err < 1e-15, argf("inertia off by %1", err));
    // and the joint: its frame, axis, limits and motor as the element gives them
    const Joint& J = r.joints[0];
    VERIFY(J.type == JointType::Revolute && J.parent == -1 && J.axis == Vec3::UnitZ());
    VERIFY(J.lower == -1.0 && J.upper == 1.0);
    VERIFY(J.motor.K1 == 5.0 && J.motor.K2 == 2.5); // K2 = effort / velocity
}

// Fixed joints merge the links they carry into the moving body above (mass, centre of mass,
// inertia); checked here through the inertia about the joint's origin, which simply adds.
MAXLOAD_TEST(fixedLinksMergeIntoTheMovingBody) {
    const std::string xml =
        R"(<robot name="t"><link name="base"/>)"
        R"(<link name="arm"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>)"
        R"(<inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
        R"(<link name="hand"><inertial><origin xyz="0 0.05 0" rpy="0 0.5 0"/><mass value="0.5"/>)"
        R"(<inertia ixx="0.004" iyy="0.002" izz="0.003" ixy="0.0005" ixz="0" iyz="0"/></inertial></link>)"
        R"(<link name="tcp"/>)"
        R"(<joint name="j" type="continuous"><parent link="base"/><child link="arm"/>)"
        R"(<origin xyz="0 0 0.1" rpy="0 0 0.25"/><axis xyz="0 1 0"/><limit effort="9" velocity="3"/></joint>)"
        R"(<joint name="wrist" type="fixed"><parent link="arm"/><child link="hand"/>)"
        R"(<origin xyz="0.4 0 0" rpy="0.2 0 0.7"/></joint>)"
        R"(<joint name="flange" type="fixed"><parent link="hand"/><child link="tcp"/>)"
        R"(<origin xyz="0 0 0.06" rpy="0 0 0"/></joint></robot>)";
    UrdfImportOptions o;
    o.toolLink = "tcp";
    o.toolPoint = Vec3(0.01, 0, 0);
    const UrdfRobot r = importUrdf(xml, o);
    COMPARE(r.joints.size(), size_t(1));
    const Joint& J = r.joints[0];
    VERIFY(!J.hasLimits()); // continuous
    VERIFY((J.origin - Vec3(0, 0, 0.1)).norm() == 0.0);
    VERIFY((J.rotation - rpyRotation(0, 0, 0.25)).cwiseAbs().maxCoeff() < 1e-15);
    // by hand: the hand's body in the arm's frame
    const Mat3 Rw = rpyRotation(0.2, 0, 0.7), Ri = rpyRotation(0, 0.5, 0);
    RigidBody arm, hand;
    arm.mass = 2, arm.com = Vec3(0.2, 0, 0), arm.inertia = Vec3(0.01, 0.02, 0.03).asDiagonal();
    Mat3 Ih;
    Ih << 0.004, 0.0005, 0, 0.0005, 0.002, 0, 0, 0, 0.003;
    hand.mass = 0.5, hand.com = Vec3(0.4, 0, 0) + Rw * Vec3(0, 0.05, 0);
    hand.inertia = (Rw * Ri) * Ih * (Rw * Ri).transpose();
    const RigidBody& b = J.body;
    VERIFY(std::fabs(b.mass - 2.5) < 1e-15);
    VERIFY((b.com - (2 * arm.com + 0.5 * hand.com) / 2.5).norm() < 1e-15);
    const double err =
        (aboutOrigin(b) - aboutOrigin(arm) - aboutOrigin(hand)).cwiseAbs().maxCoeff();
    VERIFY2(err < 1e-15, argf("inertia about the origin off by %1", err));
    // the tool point through both fixed frames
    const Vec3 tool = Vec3(0.4, 0, 0) + Rw * (Vec3(0, 0, 0.06) + Vec3(0.01, 0, 0));
    VERIFY2((r.toolPoint - tool).norm() < 1e-15,
            argf("tool point off by %1", (r.toolPoint - tool).norm()));
    COMPARE(r.toolJoint, 0);
}

// A locked joint is fixed at its value: what it carries turns with it into the body above.
MAXLOAD_TEST(lockedJointMergesAtItsValue) {
    const std::string xml =
        R"(<robot name="t"><link name="base"/>)"
        R"(<link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
        R"(<link name="finger"><inertial><origin xyz="0.1 0 0"/><mass value="0.2"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
        R"(<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="5" velocity="2"/></joint>)"
        R"(<joint name="grip" type="revolute"><parent link="arm"/><child link="finger"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)"
        "</robot>";
    UrdfImportOptions o;
    o.toolLink = "finger";
    o.locked["grip"] = 0.7;
    const UrdfRobot r = importUrdf(xml, o);
    COMPARE(r.joints.size(), size_t(1));
    const Vec3 finger = Vec3(0, 0, 0.3) + Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Vec3(0.1, 0, 0);
    const Vec3 com = 0.2 * finger / 1.2;
    VERIFY2((r.joints[0].body.com - com).norm() < 1e-15, "the finger turned by its lock");
    // a value outside the joint's limits is refused, naming the joint
    o.locked["grip"] = 1.5;
    try {
        importUrdf(xml, o);
        VERIFY2(false, "a lock outside the limits was accepted");
    } catch (const UrdfError& e) {
        VERIFY2(contains(e.what(), "joint 'grip'") && contains(e.what(), "outside"), e.what());
    }
}

// The order of q is the file's order of the moving joints, not urdfdom's (by name).
MAXLOAD_TEST(jointOrderIsTheFilesOrder) {
    const UrdfRobot r =
        importUrdfFile(scene("puma_tracked.urdf"), UrdfImportOptions{"", "tool", {}, {}, {}});
    COMPARE(r.joints.size(), size_t(4));
    COMPARE(r.joints[0].name, std::string("theta0"));
    COMPARE(r.joints[3].name, std::string("x_b"));
    COMPARE(r.joints[0].parent, 3); // on the carriage, which x_b moves
    VERIFY(r.joints[3].type == JointType::Prismatic && r.joints[3].lower == 0 &&
           r.joints[3].upper == 2);
}

struct BadUrdf {
    std::string xml;      ///< the document ("" with `file` set: read that path)
    std::string expected; ///< what the message must contain: the element and the problem
    std::string file;
    std::map<std::string, double> locked = {};
    std::string tool = ""; ///< the tool link ("": "arm", or "stand" where the row is about it)
};
std::string nested(int depth) {
    std::string xml = "<robot name=\"deep\">";
    for (int i = 0; i < depth; ++i) xml += "<a>";
    for (int i = 0; i < depth; ++i) xml += "</a>";
    return xml + "</robot>";
}

MAXLOAD_DATA_TEST(
    malformedUrdfsNameTheElement, BadUrdf,
    ({
        {"unknown joint type",
         {twoLinks(
              R"(<joint name="j" type="spherical"><parent link="base"/><child link="arm"/></joint>)",
              kUnitInertial),
          "Joint [j] has no known type [spherical]", ""}},
        {"missing parent",
         {twoLinks(R"(<joint name="j" type="fixed"><child link="arm"/></joint>)", kUnitInertial),
          "Joint [j] is missing a parent", ""}},
        {"parent link not defined",
         {twoLinks(R"(<joint name="j" type="fixed"><parent link="zz"/><child link="arm"/></joint>)",
                   kUnitInertial),
          "parent link [zz] of joint [j] not found", ""}},
        {"two parents (a closed loop)",
         {twoLinks(
              revolute("j1"), kUnitInertial,
              R"(<link name="c"/><joint name="j2" type="fixed"><parent link="c"/><child link="arm"/></joint>)"),
          "link 'arm' (line 1) is the child of 2 joints", ""}},
        {"a cycle off the tree",
         {twoLinks(
              revolute("j1"), kUnitInertial,
              R"(<link name="p"/><link name="q"/><joint name="a" type="fixed"><parent link="p"/><child link="q"/></joint><joint name="b" type="fixed"><parent link="q"/><child link="p"/></joint>)"),
          "is part of a closed loop", ""}},
        {"NaN in an origin",
         {twoLinks(revolute("j", R"(<origin xyz="0 nan 0"/>)"), kUnitInertial),
          "Malformed parent origin element for joint [j]", ""}},
        {"a mass of -1",
         {twoLinks(
              revolute(),
              R"(<inertial><mass value="-1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)"),
          "link 'arm' (line 1): <mass value> must be >= 0 kg (got -1)", ""}},
        {"an unreadable file", {"", "no such file", "/nonexistent/robot.urdf"}},
        {"a mimic joint",
         {twoLinks(
              revolute("j"), kUnitInertial,
              R"(<link name="f"><inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
              R"(<joint name="finger" type="prismatic"><parent link="arm"/><child link="f"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/><mimic joint="j"/></joint>)"),
          "joint 'finger' (line 1) mimics joint 'j'", ""}},
        {"a planar joint",
         {twoLinks(
              R"(<joint name="p" type="planar"><parent link="base"/><child link="arm"/><limit effort="1" velocity="1" lower="0" upper="1"/></joint>)",
              kUnitInertial),
          "joint 'p' (line 1) is planar", ""}},
        {"a floating joint",
         {twoLinks(
              R"(<joint name="fl" type="floating"><parent link="base"/><child link="arm"/></joint>)",
              kUnitInertial),
          "joint 'fl' (line 1) is floating", ""}},
        {"a xacro file",
         {R"(<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="a" value="1"/></robot>)",
          "run xacro first", ""}},
        {"not XML", {"<robot><link name=\"a\">", "not well-formed XML (line", ""}},
        {"no robot element", {"<model/>", "root element is <model>, not <robot>", ""}},
        {"an inertia that breaks the triangle inequality",
         {twoLinks(
              revolute(),
              R"(<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial>)"),
          "link 'arm' (line 1): its <inertia> breaks the triangle inequality", ""}},
        {"an inertia that is not positive semi-definite",
         {twoLinks(
              revolute(),
              R"(<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0.5" ixz="0" iyz="0"/></inertial>)"),
          "link 'arm' (line 1): its <inertia> is not positive semi-definite", ""}},
        {"a moving link without mass",
         {twoLinks(revolute(), ""), "link 'arm' (line 1), moved by joint 'j' (line 1), has no mass",
          ""}},
        {"a continuous joint without effort",
         {twoLinks(
              R"(<joint name="c" type="continuous"><parent link="base"/><child link="arm"/></joint>)",
              kUnitInertial),
          "joint 'c' (line 1) has no <limit effort> > 0", ""}},
        {"a tool link on the base",
         {twoLinks(
              revolute(), kUnitInertial,
              R"(<link name="stand"/><joint name="s" type="fixed"><parent link="base"/><child link="stand"/></joint>)"),
          "link 'stand' (line 1) (tool_link) is fixed to the base link", ""}},
        {"a lock of an unknown joint",
         {twoLinks(revolute(), kUnitInertial),
          "no joint named 'elbow' to lock",
          "",
          {{"elbow", 0.0}}}},
        {"a tool link that does not exist",
         {twoLinks(revolute(), kUnitInertial), "no link named 'nope' (tool_link)", "", {}, "nope"}},
        {"elements nested 300 deep", {nested(300), "elements nested more than 256 deep", ""}},
        {"a velocity that makes K2 infinite",
         {twoLinks(
              R"(<joint name="v" type="continuous"><parent link="base"/><child link="arm"/><limit effort="5" velocity="1e-320"/></joint>)",
              kUnitInertial),
          "joint 'v' (line 1): its motor's K1 or K2 = effort / velocity is not finite", ""}},
        // TinyXML would read past the end of a text that ends inside a UTF-8 character
        // (fuzz/regressions/fuzz_urdf)
        {"text ending inside a UTF-8 character",
         {"<robot name=\"r\"><link name=\"a\xe0", "not UTF-8 text (byte 29)", ""}},
        {"a NUL byte",
         {std::string("<robot name=\"r\">\0</robot>", 25), "a NUL byte at offset 16", ""}},
    })) {
    UrdfImportOptions o;
    o.toolLink = !row.tool.empty()                     ? row.tool
                 : contains(row.expected, "tool_link") ? "stand"
                                                       : "arm";
    o.locked = row.locked;
    try {
        if (row.file.empty())
            importUrdf(row.xml, o, "robot.urdf");
        else
            importUrdfFile(row.file, o);
        VERIFY2(false, "accepted");
    } catch (const UrdfError& e) {
        VERIFY2(contains(e.what(), row.expected), argf("the message was: %1", e.what()));
    }
}

namespace {
// ---- An independent computation from the URDF itself: every link's pose by walking urdfdom's
// tree (each joint's origin as a quaternion and translation, then its motion), every link's
// <inertial> on its own (nothing merged), M = sum m Jc'Jc + Jw' I Jw with the Jacobians by
// forward-mode AD, G from the potential energy, the Christoffel terms from dM/dq by
// Richardson-extrapolated central differences: Lagrange's equations, sharing no code with the
// importer or with the recursive Newton-Euler it feeds.
using Deriv = Eigen::Matrix<double, 8, 1>;
using ADS = Eigen::AutoDiffScalar<Deriv>;

struct UrdfLagrange {
    urdf::ModelInterfaceSharedPtr model;
    std::string baseLink, toolLink;
    std::vector<std::string> joints;      ///< the moving joints, in q's order
    std::map<std::string, double> locked; ///< joint -> value
    double mL = 0.0;
    Vec3 toolPoint = Vec3::Zero();

    struct Pose {
        Eigen::Matrix<ADS, 3, 3> R;
        Eigen::Matrix<ADS, 3, 1> p;
    };
    static Pose constant(const urdf::Pose& o) {
        const Mat3 R = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z)
                           .toRotationMatrix();
        return {R.cast<ADS>(), Vec3(o.position.x, o.position.y, o.position.z).cast<ADS>()};
    }
    static Pose times(const Pose& a, const Pose& b) { return {a.R * b.R, a.R * b.p + a.p}; }

    /// World poses of every link below the base link at q (AD in q).
    std::map<std::string, Pose> poses(const Eigen::Matrix<ADS, -1, 1>& q) const {
        std::map<std::string, Pose> out;
        Pose identity{Eigen::Matrix<ADS, 3, 3>::Identity(), Eigen::Matrix<ADS, 3, 1>::Zero()};
        std::vector<std::pair<urdf::LinkConstSharedPtr, Pose>> open{
            {model->getLink(baseLink), identity}};
        while (!open.empty()) {
            auto [link, T] = open.back();
            open.pop_back();
            out[link->name] = T;
            for (const auto& j : link->child_joints) {
                Pose step = times(T, constant(j->parent_to_joint_origin_transform));
                const Vec3 axis = Vec3(j->axis.x, j->axis.y, j->axis.z).normalized();
                ADS value = 0.0;
                bool moves = j->type != urdf::Joint::FIXED;
                if (locked.count(j->name))
                    value = locked.at(j->name);
                else if (moves) {
                    const auto k =
                        std::find(joints.begin(), joints.end(), j->name) - joints.begin();
                    value = q(k);
                }
                if (moves) {
                    Pose m{Eigen::Matrix<ADS, 3, 3>::Identity(), Eigen::Matrix<ADS, 3, 1>::Zero()};
                    if (j->type == urdf::Joint::PRISMATIC)
                        m.p = axis.cast<ADS>() * value;
                    else
                        m.R = Eigen::AngleAxis<ADS>(value, axis.cast<ADS>()).toRotationMatrix();
                    step = times(step, m);
                }
                open.push_back({model->getLink(j->child_link_name), step});
            }
        }
        return out;
    }

    int n() const { return static_cast<int>(joints.size()); }
    Eigen::Matrix<ADS, -1, 1> active(const VecX& q) const {
        Eigen::Matrix<ADS, -1, 1> qa(n());
        for (int i = 0; i < n(); ++i) qa(i) = ADS(q(i), Deriv::Unit(i));
        return qa;
    }
    static MatX jac(const Eigen::Matrix<ADS, 3, 1>& v, int n) {
        MatX J(3, n);
        for (int r = 0; r < 3; ++r) J.row(r) = v(r).derivatives().head(n).transpose();
        return J;
    }

    MatX M(const VecX& q) const {
        const auto P = poses(active(q));
        MatX out = MatX::Zero(n(), n());
        for (const auto& [name, T] : P) {
            const auto link = model->getLink(name);
            if (!link->inertial) continue;
            const urdf::Inertial& in = *link->inertial;
            const Pose c = times(T, constant(in.origin));
            Mat3 R, I;
            for (int r = 0; r < 3; ++r)
                for (int k = 0; k < 3; ++k) R(r, k) = c.R(r, k).value();
            I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
            const MatX Jc = jac(c.p, n());
            MatX Jw(3, n());
            for (int k = 0; k < n(); ++k) {
                Mat3 dR;
                for (int r = 0; r < 3; ++r)
                    for (int cc = 0; cc < 3; ++cc) dR(r, cc) = c.R(r, cc).derivatives()(k);
                const Mat3 W = dR * R.transpose();
                Jw.col(k) = Vec3(W(2, 1), W(0, 2), W(1, 0));
            }
            out += in.mass * Jc.transpose() * Jc + Jw.transpose() * (R * I * R.transpose()) * Jw;
        }
        const MatX Jt = jac(toolWorld(P), n());
        return out + mL * Jt.transpose() * Jt;
    }
    Eigen::Matrix<ADS, 3, 1> toolWorld(const std::map<std::string, Pose>& P) const {
        const Pose& T = P.at(toolLink);
        return T.R * toolPoint.cast<ADS>() + T.p;
    }
    VecX G(const VecX& q, const Vec3& g) const {
        const auto P = poses(active(q));
        VecX out = -mL * jac(toolWorld(P), n()).transpose() * g;
        for (const auto& [name, T] : P) {
            const auto link = model->getLink(name);
            if (!link->inertial) continue;
            const Pose c = times(T, constant(link->inertial->origin));
            out -= link->inertial->mass * jac(c.p, n()).transpose() * g;
        }
        return out;
    }
    MatX dM(const VecX& q, int k) const {
        auto cd = [&](double h) {
            VecX qp = q, qm = q;
            qp(k) += h, qm(k) -= h;
            return MatX((M(qp) - M(qm)) / (2 * h));
        };
        const double h = 1e-3;
        return MatX((4 * cd(h / 2) - cd(h)) / 3);
    }
    VecX tau(const VecX& q, const VecX& qd, const VecX& qdd, const Vec3& g) const {
        MatX Mdot = MatX::Zero(n(), n());
        VecX dTdq(n());
        for (int k = 0; k < n(); ++k) {
            const MatX dMk = dM(q, k);
            Mdot += dMk * qd(k);
            dTdq(k) = 0.5 * qd.dot(dMk * qd);
        }
        return M(q) * qdd + Mdot * qd - dTdq + G(q, g);
    }
};

std::string sharedRobot(const std::string& file) {
    return std::string(MAXLOAD_SHARED_ROBOTS_DIR) + "/" + file;
}
#define REQUIRE_SHARED_ROBOT(file)                                                                 \
    if (!std::ifstream(sharedRobot(file)))                                                         \
    SKIP("../shared/robots/" file " is absent (the third-party URDFs beside the project)")

struct Ur5Row {
    unsigned seed;
    bool lockWrist3;
};
std::vector<Named<Ur5Row>> ur5Rows() {
    std::vector<Named<Ur5Row>> rows;
    for (unsigned s = 1; s <= 5; ++s) {
        rows.push_back({argf("six joints, state %1", s), {s, false}});
        rows.push_back({argf("wrist_3 locked, state %1", s), {s, true}});
    }
    return rows;
}
} // namespace

// The issue's figure: the imported UR5's inverse dynamics (the importer's model, recursive
// Newton-Euler) against Lagrange's equations written from the URDF's own elements, at random
// states with a load at tool0, to 1e-10 relative.
MAXLOAD_DATA_TEST(ur5InverseDynamicsAgainstTheUrdfsLagrangian, Ur5Row, (ur5Rows())) {
    REQUIRE_SHARED_ROBOT("ur5_robot.urdf");
    UrdfImportOptions o;
    o.baseLink = "base_link";
    o.toolLink = "tool0";
    o.toolPoint = Vec3(0.01, -0.02, 0.05);
    if (row.lockWrist3) o.locked["wrist_3_joint"] = 0.4;
    const UrdfRobot r = importUrdfFile(sharedRobot("ur5_robot.urdf"), o);
    const Vec3 g(0, 0, -9.81);
    const RobotModel model(r.joints, r.toolJoint, r.toolPoint, g, {});
    UrdfLagrange L{urdf::parseURDFFile(sharedRobot("ur5_robot.urdf")),
                   "base_link",
                   "tool0",
                   {},
                   o.locked,
                   0.0,
                   o.toolPoint};
    for (const Joint& J : r.joints) L.joints.push_back(J.name);
    const std::vector<std::string> expected = {"shoulder_pan_joint", "shoulder_lift_joint",
                                               "elbow_joint",        "wrist_1_joint",
                                               "wrist_2_joint",      "wrist_3_joint"};
    COMPARE(L.joints,
            std::vector<std::string>(expected.begin(), expected.end() - (row.lockWrist3 ? 1 : 0)));
    std::mt19937 rng(row.seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const int n = L.n();
    VecX q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q(i) = 3 * u(rng), qd(i) = 2 * u(rng), qdd(i) = 5 * u(rng);
    L.mL = 2.5;
    const VecX ne = inverseDynamics(model, q, qd, qdd, L.mL);
    const VecX la = L.tau(q, qd, qdd, g);
    const double e = (ne - la).norm() / la.norm();
    VERIFY2(e < 1e-10, argf("relative difference %1 (|tau| %2)", e, la.norm()));
}

// The Panda (../shared/robots): its second finger mimics the first. Refused, naming the mimic
// joint, until both fingers are locked (docs/urdf.md); then its seven arm joints import, the
// hand and the locked fingers merged into panda_joint7's body.
MAXLOAD_TEST(pandaMimicFingerRefusedThenLocked) {
    REQUIRE_SHARED_ROBOT("panda.urdf");
    UrdfImportOptions o;
    o.toolLink = "panda_hand_tcp";
    try {
        importUrdfFile(sharedRobot("panda.urdf"), o);
        VERIFY2(false, "a mimic joint was accepted");
    } catch (const UrdfError& e) {
        VERIFY2(contains(e.what(), "joint 'panda_finger_joint2' (line ") &&
                    contains(e.what(), "mimics joint 'panda_finger_joint1'") &&
                    contains(e.what(), "lock it"),
                e.what());
    }
    o.locked = {{"panda_finger_joint1", 0.02}, {"panda_finger_joint2", 0.02}};
    const UrdfRobot r = importUrdfFile(sharedRobot("panda.urdf"), o);
    COMPARE(r.joints.size(), size_t(7));
    for (int i = 0; i < 7; ++i) {
        COMPARE(r.joints[static_cast<size_t>(i)].name, "panda_joint" + std::to_string(i + 1));
        COMPARE(r.joints[static_cast<size_t>(i)].parent, i - 1);
    }
    COMPARE(r.toolJoint, 6);
    // the arm's URDF masses, the hand's and fingers' on the last body: nothing lost or doubled
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(sharedRobot("panda.urdf"));
    double urdfMass = 0, imported = r.baseBody.mass;
    for (const auto& [name, link] : model->links_)
        if (link->inertial) urdfMass += link->inertial->mass;
    for (const Joint& J : r.joints) imported += J.body.mass;
    VERIFY2(std::fabs(imported - urdfMass) < 1e-12,
            argf("%1 kg imported of %2", imported, urdfMass));
    VERIFY(r.joints[6].body.mass > model->getLink("panda_link7")->inertial->mass);
}

// The tool link when none is named: the deepest leaf with a word of its name saying tool (not
// the "ee" inside "wheel"), else the deepest leaf.
MAXLOAD_TEST(defaultToolLinkByItsName) {
    const std::string link =
        R"(<link name="%1"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>)";
    auto chain = [&](const std::vector<std::string>& names) {
        std::string xml = R"(<robot name="t"><link name="base"/>)";
        std::string parent = "base";
        for (const auto& n : names) {
            xml += argf(link, n);
            xml += R"(<joint name="j_)" + n + R"(" type="continuous"><parent link=")" + parent +
                   R"("/><child link=")" + n +
                   R"("/><axis xyz="0 0 1"/><limit effort="1" velocity="1"/></joint>)";
            parent = n;
        }
        return xml;
    };
    // a wheel off the base and an arm ending in a flange: the flange, though not the first leaf
    std::string xml = chain({"a1", "a2", "a3", "tool_flange"});
    xml +=
        argf(link, "wheel") +
        R"(<joint name="w" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 1 0"/><limit effort="1" velocity="1"/></joint></robot>)";
    UrdfRobot r = importUrdf(xml, UrdfImportOptions{});
    COMPARE(r.joints[static_cast<size_t>(r.toolJoint)].name, std::string("j_tool_flange"));
    // no name says tool: the deepest leaf, not the wheel
    xml =
        chain({"a1", "a2", "a3"}) + argf(link, "wheel") +
        R"(<joint name="w" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 1 0"/><limit effort="1" velocity="1"/></joint></robot>)";
    r = importUrdf(xml, UrdfImportOptions{});
    COMPARE(r.joints[static_cast<size_t>(r.toolJoint)].name, std::string("j_a3"));
}

// robot.collision: the URDF's <collision> primitives become the scene's link bodies on their
// joints, in the joints' frames through the fixed links they sit on: a box as a box, a sphere
// as a capsule of no length, a cylinder as its bounding capsule; the base link's on the mount.
MAXLOAD_TEST(collisionPrimitivesBecomeLinkBodies) {
    TemporaryDir dir;
    std::ofstream(dir.filePath("arm.urdf"))
        << R"(<robot name="t"><link name="base"><collision><origin xyz="0 0 -0.05"/><geometry><box size="0.4 0.3 0.1"/></geometry></collision></link>)"
           R"(<link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>)"
           R"(<collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision></link>)"
           R"(<link name="hand"><collision><geometry><sphere radius="0.04"/></geometry></collision><collision><geometry><mesh filename="hand.stl"/></geometry></collision></link>)"
           R"(<joint name="j" type="continuous"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit effort="5" velocity="2"/></joint>)"
           R"(<joint name="w" type="fixed"><parent link="arm"/><child link="hand"/><origin xyz="0.4 0 0" rpy="0 0 1.5707963267948966"/></joint></robot>)";
    Json doc = Json::parse(R"({"format_version": 1,
        "joints": [{"name": "x_b", "type": "prismatic", "axis": [1, 0, 0], "limits": {"lower": 0, "upper": 1},
                    "motor": {"K1": 100, "K2": 10}, "body": {"mass": 5}}],
        "robot": {"urdf": "arm.urdf", "tool_link": "hand", "parent": "x_b", "origin": [0, 0, 0.5],
                  "collision": true}})");
    const SceneDocument sd = expandRobot(doc, dir.path());
    const Json& links = sd.doc["geometry"]["links"];
    COMPARE(links.size(), size_t(4));
    // the base link's box on the rail, placed by the mount
    COMPARE(links[0]["joint"].get<std::string>(), std::string("x_b"));
    COMPARE(links[0]["shape"].get<std::string>(), std::string("box"));
    VERIFY(std::fabs(links[0]["center"][2].get<double>() - 0.45) < 1e-15);
    VERIFY(std::fabs(links[0]["half_extents"][0].get<double>() - 0.2) < 1e-15);
    // the cylinder along the arm's x (its axis z turned by pi/2 about y): from x = 0 to 0.4
    COMPARE(links[1]["joint"].get<std::string>(), std::string("j"));
    VERIFY(std::fabs(links[1]["from"][0].get<double>() - 0.0) < 1e-15);
    VERIFY(std::fabs(links[1]["to"][0].get<double>() - 0.4) < 1e-15);
    COMPARE(links[1]["radius"].get<double>(), 0.05);
    // the hand's sphere through the fixed joint, on j; its mesh, not there, the stand-in
    // capsule of j's body from the joint to the tool point (tst_meshes)
    COMPARE(links[2]["joint"].get<std::string>(), std::string("j"));
    VERIFY(std::fabs(links[2]["from"][0].get<double>() - 0.4) < 1e-15 &&
           links[2]["from"] == links[2]["to"]);
    COMPARE(links[3]["joint"].get<std::string>(), std::string("j"));
    VERIFY(std::fabs(links[3]["to"][0].get<double>() - 0.4) < 1e-15);
    bool noted = false, warned = false;
    for (const auto& w : sd.warnings) {
        noted = noted || contains(w.message, "1 box(es), 1 sphere(s), 1 cylinder(s) (as their "
                                             "bounding capsules) and 0 mesh(es)");
        warned = warned || contains(w.message, "<collision> mesh 'hand.stl' of link 'hand': not "
                                               "found");
    }
    VERIFY(noted && warned);
}

// The crate scene from the URDF: scenes/puma_tracked.urdf's <collision> box and cylinders
// ("collision": true) are the crate scene's carriage box and link capsules, so the result is
// the crate scene's, to the ILP's 1e-9 of this issue.
MAXLOAD_TEST(crateSceneFromTheUrdfsCollisionShapes) {
    const Scenario a = loadScenarioFile(scene("puma_tracked_obstacle_urdf.json")).scenario;
    const Scenario b = loadScenarioFile(scene("puma_tracked_obstacle.json")).scenario;
    std::string where;
    VERIFY2(modelDifference(a.model, b.model, where) == 0.0, where);
    COMPARE(a.geometry.links.size(), b.geometry.links.size());
    for (size_t k = 0; k < a.geometry.links.size(); ++k) {
        const LinkGeometry &x = a.geometry.links[k], &y = b.geometry.links[k];
        VERIFY2(x.joint == y.joint && x.shape == y.shape && x.radius == y.radius,
                argf("body %1", k));
        VERIFY2((x.from - y.from).norm() < 1e-15 && (x.to - y.to).norm() < 1e-15 &&
                    (x.center - y.center).norm() < 1e-15 &&
                    (x.halfExtents - y.halfExtents).norm() < 1e-15,
                argf("body %1", k));
    }
    const IlpResult ra = IlpSolver(a).solve(), rb = IlpSolver(b).solve();
    VERIFY(ra.status == IlpStatus::Converged && rb.status == IlpStatus::Converged);
    VERIFY2(std::fabs(ra.loadMass - rb.loadMass) <= 1e-9 * rb.loadMass,
            argf("m_L %1 from the URDF, %2 from the scene", ra.loadMass, rb.loadMass));
}

// The UR5 of ../shared/robots with "collision": true: its seven <collision> meshes are not
// beside it (the example-robot-data package is not there), so each link gets its stand-in
// capsule (wrist_3's merged into wrist_2's: one for both), each mesh a warning naming its file;
// the forearm's and wrist_2's capsules meet with every joint at 0 and are not checked against
// each other. The task stays clear of every other pair, so m_L is the scene's without bodies.
MAXLOAD_TEST(ur5WithoutItsMeshesGetsStandInCapsules) {
    REQUIRE_SHARED_ROBOT("ur5_robot.urdf");
    Json doc = readSceneFile(scene("ur5_rail.json"));
    doc["robot"]["collision"] = true;
    const SceneDocument sd = expandRobot(doc, MAXLOAD_SCENES_DIR);
    int warned = 0;
    for (const char* mesh :
         {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"})
        for (const auto& w : sd.warnings)
            warned += contains(w.message, std::string("ur5/collision/") + mesh + ".stl' of link") &&
                      contains(w.message, "not found");
    COMPARE(warned, 7);
    const Json& links = sd.doc["geometry"]["links"];
    int capsules = 0;
    for (const auto& l : links) capsules += l.contains("radius");
    COMPARE(capsules, 6); // (and ee_link's box)
    COMPARE(sd.doc["geometry"]["ignore_pairs"],
            Json::parse(R"([["elbow_joint", "wrist_2_joint"]])"));
    const Scenario withBodies = scenarioFromDocument(sd).scenario;
    const Scenario plain = loadScenarioFile(scene("ur5_rail.json")).scenario;
    const IlpResult a = IlpSolver(withBodies).solve(), b = IlpSolver(plain).solve();
    COMPARE(a.status, IlpStatus::Converged);
    const ClearanceReport c = clearanceAlong(withBodies, a.optimal);
    VERIFY2(c.minimum >= 0 && c.fineMinimum >= 0,
            argf("clearance %1 m at the nodes, %2 m between", c.minimum, c.fineMinimum));
    VERIFY2(std::fabs(a.loadMass - b.loadMass) <= 1e-9 * b.loadMass,
            argf("m_L %1 with the bodies, %2 without", a.loadMass, b.loadMass));
    INFOF("m_L %.9g kg; smallest clearance %.4g m (%s)", a.loadMass, c.fineMinimum,
          c.finePair.c_str());
}

MAXLOAD_TEST_MAIN("TstUrdf")
