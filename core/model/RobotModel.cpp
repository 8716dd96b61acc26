#include "model/RobotModel.h"

#include <algorithm>
#include <stdexcept>

namespace maxload {

const char* baseKindName(BaseKind kind) {
    switch (kind) {
    case BaseKind::Fixed:
        return "fixed";
    case BaseKind::Rail:
        return "rail";
    case BaseKind::DifferentialDrive:
        return "differential_drive";
    }
    return "?";
}

std::vector<Eigen::Vector2d> DifferentialDrive::contactHull() const {
    std::vector<Eigen::Vector2d> contacts = casters;
    contacts.push_back(wheelContact(0)), contacts.push_back(wheelContact(1));
    return convexHull(contacts);
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
    // Andrew's monotone chain
    std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3) return points;
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    };
    std::vector<Eigen::Vector2d> hull(2 * points.size());
    size_t k = 0;
    for (size_t i = 0; i < points.size(); ++i) { // lower chain
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
        hull[k++] = points[i];
    }
    for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) { // upper chain
        while (k >= t && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
        hull[k++] = points[i];
    }
    hull.resize(k - 1);
    return hull;
}

double polygonArea(const std::vector<Eigen::Vector2d>& polygon) {
    double a = 0.0;
    for (size_t i = 0; i < polygon.size(); ++i) {
        const auto& p = polygon[i];
        const auto& q = polygon[(i + 1) % polygon.size()];
        a += p.x() * q.y() - q.x() * p.y();
    }
    return polygon.size() < 3 ? 0.0 : 0.5 * a;
}

bool BaseDescription::contains(int joint) const {
    return std::find(joints.begin(), joints.end(), joint) != joints.end();
}

BaseDescription impliedBase(const std::vector<Joint>& joints) {
    BaseDescription b;
    // the prismatic joints at the root and the prismatic joints they carry (a cross slide under
    // a track), parents first
    for (bool grew = true; grew;) {
        grew = false;
        for (size_t i = 0; i < joints.size(); ++i) {
            const Joint& J = joints[i];
            if (J.type != JointType::Prismatic || b.contains(static_cast<int>(i))) continue;
            if (J.parent < 0 || b.contains(J.parent)) {
                b.joints.push_back(static_cast<int>(i));
                grew = true;
            }
        }
    }
    if (!b.joints.empty()) b.kind = BaseKind::Rail;
    return b;
}

RobotModel::RobotModel(std::vector<Joint> joints, int toolParent, Vec3 toolPoint, Vec3 gravity,
                       std::vector<RedundancyFunction> redundancy,
                       std::optional<BaseDescription> base)
    : joints_(std::move(joints)), toolParent_(toolParent), toolPoint_(std::move(toolPoint)),
      gravity_(std::move(gravity)), redundancy_(std::move(redundancy)),
      base_(base ? std::move(*base) : impliedBase(joints_)) {
    const int n = dof();
    // Kahn-style ordering; the scene loader has already rejected cycles and bad parents.
    std::vector<bool> placed(static_cast<size_t>(n), false);
    while (static_cast<int>(order_.size()) < n) {
        bool progress = false;
        for (int i = 0; i < n; ++i) {
            const int p = joints_[static_cast<size_t>(i)].parent;
            if (!placed[static_cast<size_t>(i)] && (p < 0 || placed[static_cast<size_t>(p)])) {
                order_.push_back(i);
                placed[static_cast<size_t>(i)] = true;
                progress = true;
            }
        }
        if (!progress) throw std::invalid_argument("joint tree has a cycle");
    }
    for (int i = 0; i < n; ++i) (isPrescribed(i) ? prescribed_ : free_).push_back(i);
    actuators_.wheels = base_.kind == BaseKind::DifferentialDrive ? 2 : 0;
    actuatorOf_.assign(static_cast<size_t>(n), -1);
    for (int i = 0; i < n; ++i)
        if (base_.jointHasMotor(i)) {
            actuatorOf_[static_cast<size_t>(i)] = actuators_.count();
            actuators_.joints.push_back(i);
        }
}

std::string RobotModel::actuatorName(int k) const {
    if (k < actuators_.wheels) return k == 0 ? "wheel_left" : "wheel_right";
    return joint(actuators_.joints[static_cast<size_t>(k - actuators_.wheels)]).name;
}

const TorqueSpeedLimits& RobotModel::actuatorMotor(int k) const {
    if (k < actuators_.wheels) return k == 0 ? base_.drive.leftMotor : base_.drive.rightMotor;
    return joint(actuators_.joints[static_cast<size_t>(k - actuators_.wheels)]).motor;
}

const char* RobotModel::actuatorUnit(int k) const {
    if (k < actuators_.wheels) return "N·m";
    const Joint& J = joint(actuators_.joints[static_cast<size_t>(k - actuators_.wheels)]);
    return J.type == JointType::Revolute ? "N·m" : "N";
}

int RobotModel::jointIndex(const std::string& name) const {
    for (int i = 0; i < dof(); ++i)
        if (joints_[static_cast<size_t>(i)].name == name) return i;
    return -1;
}

Vec3 RobotModel::linkEnd(int i) const {
    for (const Joint& c : joints_)
        if (c.parent == i) return c.origin;
    return i == toolParent_ ? toolPoint_ : Vec3::Zero();
}

bool RobotModel::isPrescribed(int i) const {
    return std::any_of(redundancy_.begin(), redundancy_.end(),
                       [i](const RedundancyFunction& r) { return r.prescribed == i; });
}

bool RobotModel::supportsTool(int j) const {
    for (int k = toolParent_; k >= 0; k = joints_[static_cast<size_t>(k)].parent)
        if (k == j) return true;
    return false;
}

} // namespace maxload
