#include "model/RobotModel.h"

#include <algorithm>
#include <stdexcept>

namespace maxload {

RobotModel::RobotModel(std::vector<Joint> joints, int toolParent, Vec3 toolPoint, Vec3 gravity,
                       std::vector<RedundancyFunction> redundancy)
    : joints_(std::move(joints)), toolParent_(toolParent), toolPoint_(std::move(toolPoint)),
      gravity_(std::move(gravity)), redundancy_(std::move(redundancy)) {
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
