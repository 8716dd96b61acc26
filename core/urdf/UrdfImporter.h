#pragma once
// The URDF importer (liburdfdom): a robot description as robot vendors publish it, turned into
// the joints, bodies and motors of the model (model/RobotModel.h), in the spirit of
// Pinocchio's parsers/urdf. What it merges, refuses and defaults is docs/urdf.md.
//
// - Revolute, continuous (revolute without limits) and prismatic joints become joints of the
//   tree, in the order the file lists them (the order of q and of the CSV's columns).
// - Fixed joints, and the joints the caller locks at a value, are merged: the links they carry
//   join the body of the nearest moving joint above them (mass, centre of mass and inertia
//   combined, eq. of the parallel-axis theorem), their frames kept for the tool point and the
//   shapes.
// - <inertial>: its origin's xyz is the centre of mass and its rpy turns the tensor, R I R^T.
// - Motors: K1 = <limit effort>, K2 = effort / velocity (the line from stall torque to no-load
//   speed), unless the caller gives K1 and K2 for the joint.
// Everything the engine cannot model is refused with a UrdfError naming the element and its
// line: mimic joints (unless locked), planar and floating joints, closed loops, xacro files,
// a moving link without mass, negative masses, inertias that are not positive semi-definite or
// break the triangle inequality, values that are not finite. Units: m, kg, s, rad, N, N·m.

#include "model/RobotModel.h"

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace maxload {

/// A URDF that cannot be imported: the message names the element ("joint 'elbow' (line 42)")
/// and what is wrong with it.
class UrdfError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct UrdfImportOptions {
    std::string baseLink; ///< the link the robot is mounted by ("": the URDF's root link)
    std::string toolLink; ///< the link that carries the tool point ("": the deepest leaf link
                          ///< named as a tool, tcp, flange or ee, else the deepest leaf)
    Vec3 toolPoint = Vec3::Zero();                   ///< in the tool link's frame, m
    std::map<std::string, TorqueSpeedLimits> motors; ///< K1, K2 by joint name, over the URDF's
    std::map<std::string, double> locked;            ///< joints held at a value (rad or m)
};

/// A collision shape of a link, placed in the frame of the joint whose body it moves with.
struct UrdfShape {
    enum class Kind { Box, Cylinder, Sphere, Mesh };
    Kind kind = Kind::Box;
    std::string link;                  ///< the URDF link it belongs to
    int joint = -1;                    ///< UrdfRobot::joints index; -1: the base link's group
    Vec3 position = Vec3::Zero();      ///< its centre in that joint's frame, m
    Mat3 rotation = Mat3::Identity();  ///< its axes in that frame (a cylinder's axis: its z)
    Vec3 halfExtents = Vec3::Zero();   ///< box, m
    double radius = 0.0, length = 0.0; ///< cylinder (length along z) and sphere, m
    std::string mesh;                  ///< mesh: the filename as the URDF gives it
    Vec3 meshScale = Vec3::Ones();
};

struct UrdfRobot {
    std::string name;          ///< <robot name>
    std::string baseLink;      ///< the link the robot is mounted by
    std::vector<Joint> joints; ///< the moving joints; parent -1: the base link
    /// The base link and the links fixed to it: mass, centre of mass and inertia in the base
    /// link's frame (what a rail under the robot carries besides its own carriage).
    RigidBody baseBody;
    int toolJoint = -1;             ///< joints index of the tool's joint
    Vec3 toolPoint = Vec3::Zero();  ///< the tool point in that joint's frame, m
    std::vector<UrdfShape> shapes;  ///< the links' <collision> shapes
    std::vector<std::string> notes; ///< what was merged, locked, ignored or defaulted
};

/// Import a URDF document (its text); `label` names it in errors (a file name).
UrdfRobot importUrdf(const std::string& xml, const UrdfImportOptions& options,
                     const std::string& label = "the URDF");
/// Read and import a URDF file (at most kMaxUrdfBytes); a missing, unreadable or too large
/// file, or a .xacro, is a UrdfError too.
UrdfRobot importUrdfFile(const std::string& path, const UrdfImportOptions& options);

constexpr size_t kMaxUrdfBytes = size_t(64) << 20;

/// What an import dialog offers before importing: the links, and the joints that could move
/// (revolute, continuous, prismatic) with their limits and whether they mimic another, in the
/// file's order; the root link and the tool link the importer takes when none is named.
struct UrdfSummary {
    struct MovingJoint {
        std::string name;
        JointType type = JointType::Revolute;
        double lower = -kInf, upper = kInf; ///< rad or m (continuous: none)
        std::string mimics;                 ///< the joint it mimics ("": none)
    };
    std::string name, rootLink, defaultToolLink;
    std::vector<std::string> links; ///< in the file's order
    std::vector<MovingJoint> joints;
    int collisionShapes = 0, collisionMeshes = 0; ///< the links' <collision> elements
};
/// Throws UrdfError for a file urdfdom cannot read (a robot it reads may still be refused by
/// importUrdf: a planar joint, an inertia).
UrdfSummary summarizeUrdfFile(const std::string& path);

/// The combined body of two bodies in one frame: masses summed, centre of mass the weighted
/// mean, inertias about it by the parallel-axis theorem. kg, m, kg·m^2.
RigidBody combinedBody(const RigidBody& a, const RigidBody& b);

} // namespace maxload
