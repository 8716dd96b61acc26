#pragma once
// The immutable description of a mobile manipulator: a tree of 1-DOF joints, one rigid body
// behind each joint, DC motors, the tool point that carries the load m_L, and the redundancy
// function X_z = g(q) of eq. (6). Nothing in here is specific to the paper's PUMA: that robot
// is one scene file. Units: m, kg, s, rad, N, N·m.

#include "support/Numbers.h"

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace maxload {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

enum class JointType { Revolute, Prismatic };

/// DC-motor torque-speed line (eqs. 36-37): tau_min = -K1 - K2 qd, tau_max = K1 - K2 qd.
struct TorqueSpeedLimits {
    double K1 = 0.0; ///< stall torque [N·m] or force [N]
    double K2 = 0.0; ///< slope [N·m·s/rad] or [N·s/m]
    /// The window at speed qd, less a reserve r of K1 (the plan's window; r = 0: the motor's).
    double lower(double qd, double reserve = 0.0) const { return -(1 - reserve) * K1 - K2 * qd; }
    double upper(double qd, double reserve = 0.0) const { return (1 - reserve) * K1 - K2 * qd; }
};

struct RigidBody {
    std::string name;
    double mass = 0.0;           ///< kg
    Vec3 com = Vec3::Zero();     ///< centre of mass in the joint frame (after the joint motion), m
    Mat3 inertia = Mat3::Zero(); ///< inertia about the COM, joint-frame axes, kg·m^2
};

struct Joint {
    std::string name;
    JointType type = JointType::Revolute;
    int parent = -1;                  ///< index of the parent joint, -1 for the world
    Vec3 origin = Vec3::Zero();       ///< joint frame origin in the parent joint frame, m
    Mat3 rotation = Mat3::Identity(); ///< joint frame orientation in the parent frame (q = 0)
    Vec3 axis = Vec3::UnitZ();        ///< unit axis in the joint frame
    double lower = -kInf;             ///< joint limit (rad or m)
    double upper = kInf;
    TorqueSpeedLimits motor;
    RigidBody body; ///< the body this joint moves
    bool hasLimits() const { return std::isfinite(lower) || std::isfinite(upper); }
};

/// Redundancy function, affine in q: X_z = offset + sum_i c_i q_i (eq. 6). J_z = c (eq. 4).
/// When `prescribed` is set, X_z follows a time law and the joint it names is removed from the
/// decision variables (the paper's theta2 through beta = pi + theta2, eq. 50).
struct RedundancyFunction {
    std::string name; ///< e.g. "beta"
    double offset = 0.0;
    VecX coefficients;   ///< one per joint
    int prescribed = -1; ///< joint index that the function prescribes, or -1
};

/// What carries the arm (docs/model.md, "The base"). Fixed: nothing moves the arm's root. Rail:
/// prismatic joints at the root of the tree, each with a motor of its own (the paper's linear
/// track, or a track on a cross slide). Differential drive: a wheeled base whose pose x_b, y_b,
/// phi_b are joints without motors, driven by two wheels that cannot slip sideways (the
/// nonholonomic constraint J_c qd = 0 of eq. 3).
enum class BaseKind { Fixed, Rail, DifferentialDrive };
const char* baseKindName(BaseKind kind);

/// A differential-drive base (docs/model.md, "The base"). Its pose is three joints of the tree:
/// x_b (prismatic along world x, at the root), y_b (prismatic along world y, on x_b) and phi_b
/// (revolute about world z, on y_b), whose body is the chassis with the arm on it. The axle
/// midpoint lies `axleOffset` behind the base reference point (x_b, y_b) along the heading, so
/// the no-slip constraint is -x' sin(phi) + y' cos(phi) - d phi' = 0. The wheels' speeds
/// relative to the chassis are omega = (v -/+ b/2 phi') / r (left, right; v = x' cos(phi) +
/// y' sin(phi)); each wheel's motor drives its spin, with its torque-speed lines on the wheel
/// torque and wheel speed. Units: m, kg·m^2, N·m, rad/s.
struct DifferentialDrive {
    int x = -1, y = -1, phi = -1; ///< the pose joints, model indices
    double wheelRadius = 0.0;     ///< r, m
    double trackWidth = 0.0;      ///< b: the distance between the wheels' contacts, m
    double axleOffset = 0.0;      ///< d: the axle midpoint's distance behind (x_b, y_b), m
    double wheelInertia = 0.0;    ///< I_w: each wheel's (and its motor's) spin inertia, kg·m^2
    TorqueSpeedLimits leftMotor, rightMotor; ///< on the wheel torque and wheel speed
    /// The passive casters' floor contacts in the chassis frame (x along the heading from the
    /// reference point, y to the left), m.
    std::vector<Eigen::Vector2d> casters;
    /// The no-slip rows between the nodes hold |J_c q'| within this, m/s (<= 0: no rows;
    /// constraints/NoSlipRows.h).
    double slipTolerance = 5e-5;
    /// The wheels' floor contacts in the chassis frame: the axle midpoint (-d, 0) -/+ b/2 to the
    /// sides (left at +y).
    Eigen::Vector2d wheelContact(int side) const { ///< 0: left, 1: right
        return {-axleOffset, (side == 0 ? 0.5 : -0.5) * trackWidth};
    }
    /// The convex hull of the casters' and the wheels' contacts: the drive's support polygon.
    std::vector<Eigen::Vector2d> contactHull() const;
};

/// The convex hull of points in the plane, counter-clockwise without repeated or collinear
/// vertices (fewer than three points, or all on a line: what is left of the hull).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);
/// The area of a convex polygon listed counter-clockwise, m^2 (0 for fewer than three points).
double polygonArea(const std::vector<Eigen::Vector2d>& polygon);

/// The base: its kind and its joints. Every place that treats the base apart (the singular
/// kind of J_a, the carriage that rides the track, the base's path in the charts, the track in
/// the 3D view) asks this, not the shape of the joint tree.
struct BaseDescription {
    BaseKind kind = BaseKind::Fixed;
    std::vector<int> joints; ///< the base's joints, model indices (a rail: its prismatic joint)
    DifferentialDrive drive; ///< kind DifferentialDrive: its wheels (joints = x, y, phi)
    bool contains(int joint) const;
    /// c: the rows of J_c (1 for a differential drive, 0 for a rail or a fixed base).
    int constraintCount() const { return kind == BaseKind::DifferentialDrive ? 1 : 0; }
    /// Whether joint i has a motor of its own (not a wheeled base's pose joint).
    bool jointHasMotor(int joint) const {
        return kind != BaseKind::DifferentialDrive || !contains(joint);
    }
};
/// The actuators, in the order of the controls u and of a wheeled base's velocity coordinates
/// nu: a differential drive's left and right wheel, then every joint with a motor of its own,
/// in model order (a rail or a fixed base: every joint). The actuation map from their torques
/// to generalized forces is dynamics/ConstrainedDynamics.h's B(q).
struct Actuators {
    int wheels = 0;          ///< 2 for a differential drive, else 0
    std::vector<int> joints; ///< the joints driven directly, after the wheels
    int count() const { return wheels + static_cast<int>(joints.size()); }
};

/// The base a joint tree implies when its scene names none: the prismatic joints at its root,
/// and the prismatic joints they carry (a cross slide under a track), are a rail; else the robot
/// stands fixed.
BaseDescription impliedBase(const std::vector<Joint>& joints);

class RobotModel {
public:
    RobotModel() = default;
    /// `base` defaults to impliedBase(joints).
    RobotModel(std::vector<Joint> joints, int toolParent, Vec3 toolPoint, Vec3 gravity,
               std::vector<RedundancyFunction> redundancy,
               std::optional<BaseDescription> base = std::nullopt);

    int dof() const { return static_cast<int>(joints_.size()); }
    const std::vector<Joint>& joints() const { return joints_; }
    const Joint& joint(int i) const { return joints_[static_cast<size_t>(i)]; }
    int jointIndex(const std::string& name) const; ///< -1 if absent
    /// The far end of joint i's link in its frame, as the kinematic chain draws it: its first
    /// child's origin, or the tool point on the tool's link, or the origin (a link of no
    /// length, such as a waist or a track frame at the shoulder). m.
    Vec3 linkEnd(int i) const;
    /// Joint indices ordered so that every parent precedes its children.
    const std::vector<int>& topologicalOrder() const { return order_; }
    int toolParent() const { return toolParent_; }
    const Vec3& toolPoint() const { return toolPoint_; }
    const Vec3& gravity() const { return gravity_; }
    const std::vector<RedundancyFunction>& redundancy() const { return redundancy_; }
    const BaseDescription& base() const { return base_; }
    const Actuators& actuators() const { return actuators_; }
    /// Actuator k's name ("wheel_left", "wheel_right", or its joint's) and motor.
    std::string actuatorName(int k) const;
    const TorqueSpeedLimits& actuatorMotor(int k) const;
    /// The actuator that drives joint i directly, or -1 (a wheeled base's pose joint).
    int actuatorOfJoint(int i) const { return actuatorOf_[static_cast<size_t>(i)]; }
    /// "N·m" or "N": the unit of actuator k's torque (a wheel's is N·m).
    const char* actuatorUnit(int k) const;
    /// Joints that are decision variables (not prescribed), in scene order.
    const std::vector<int>& freeJoints() const { return free_; }
    const std::vector<int>& prescribedJoints() const { return prescribed_; }
    bool isPrescribed(int i) const;
    /// Is joint `j` the tool's parent or one of its ancestors?
    bool supportsTool(int j) const;

private:
    std::vector<Joint> joints_;
    std::vector<int> order_;
    int toolParent_ = -1;
    Vec3 toolPoint_ = Vec3::Zero();
    Vec3 gravity_ = Vec3(0, 0, -9.81);
    std::vector<RedundancyFunction> redundancy_;
    BaseDescription base_;
    Actuators actuators_;
    std::vector<int> actuatorOf_;
    std::vector<int> free_, prescribed_;
};

} // namespace maxload
