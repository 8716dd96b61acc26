#pragma once
// Clearance of the robot, its load and its surroundings along a trajectory: the
// scene's link capsules and boxes, load sphere, floor, track and obstacles in one
// CollisionWorld, posed at each node, and the closest distance of every checked pair:
//   link - obstacle, load - obstacle, link - floor, load - floor, link - track except the links
//   of the base's joints (the carriage rides on it), load - track, and link - link for links that
//   are not parent and child (their bodies meet at the joint by construction) nor a pair the
//   scene's ignore_pairs names.
// The load is not checked against the link that carries it. Units: m.

#include "geometry/CollisionWorld.h"
#include "model/Scenario.h"
#include "transcription/Trajectory.h"

#include <string>
#include <vector>

namespace maxload {

struct ClearanceSample {
    bool any = false;       ///< false: no pair to check (the scene has no geometry)
    double distance = kInf; ///< m, smallest over the checked pairs; negative: penetration
    std::string pair;       ///< "link theta1 - obstacle crate"
    Eigen::Vector3d onA = Eigen::Vector3d::Zero(), onB = Eigen::Vector3d::Zero();
};

class RobotGeometry {
public:
    /// Builds the collision world from the scene; throws std::invalid_argument for a bad shape.
    explicit RobotGeometry(const Scenario& sc);
    RobotGeometry(Scenario&&) = delete; ///< it keeps a reference: the scenario must outlive it
    bool empty() const { return pairs_.empty(); }
    int pairCount() const { return static_cast<int>(pairs_.size()); }
    /// The load sphere's radius for this m_L (kg), when the scene gives the load's density.
    void setLoadMass(double loadMass);
    /// d(distance of pair k)/d m_L: minus the load radius' growth for pairs with the load.
    double distanceLoadDerivative(int k) const;
    /// Pose the links and the load at q (all joints) and return the closest checked pair. A
    /// pair whose bounding spheres are `exactBelow` or more apart is not measured: its distance
    /// is that lower bound, it has no witness points, and it is not in the returned sample
    /// (the LP rows and the merit ask only for pairs closer than their activation distance).
    ClearanceSample closestAt(const VecX& q, double exactBelow = kInf);
    /// Every checked pair's distance at the last closestAt() (a lower bound for a pair it did
    /// not measure).
    const std::vector<double>& pairDistances() const { return last_; }
    std::string pairName(int k) const;
    /// Per body of world(): its smallest distance over the checked pairs at the last
    /// closestAt() (kInf for a body in no pair). The app colours a body by it.
    std::vector<double> bodyDistances() const;

    enum class BodyKind { Link, Load, Obstacle, Floor, Track };
    BodyKind bodyKind(int body) const { return bodies_.at(static_cast<size_t>(body)).kind; }
    /// The bodies with their shapes and, after closestAt(), their poses.
    const CollisionWorld& world() const { return world_; }
    /// d(distance of pair k)/dq at the last closestAt(), from the witness points and normal:
    /// n . (J_A(p_A) - J_B(p_B)), J the Jacobian of the witness point on its body (zero for the
    /// floor and the obstacles). Exact where the closest points are unique and move smoothly.
    VecX distanceGradient(int k) const;

private:
    const Scenario& sc_;
    CollisionWorld world_;
    struct LinkBody {
        int body, joint;
        Eigen::Isometry3d local; ///< capsule frame in the joint frame
    };
    std::vector<LinkBody> links_;
    int load_ = -1;
    double loadMass_ = 0.0;
    std::vector<std::pair<int, int>> pairs_;
    std::vector<double> last_;
    std::vector<ClosestPoints> lastPoints_;
    struct BodyInfo {
        BodyKind kind;
        int joint; ///< the joint that carries it, -1 for fixed ones
    };
    std::vector<BodyInfo> bodies_; ///< per body of world_
    int addBody(const std::string& name, const ShapeSpec& shape, BodyKind kind, int joint,
                const Eigen::Isometry3d& at = Eigen::Isometry3d::Identity());
    int addSceneBody(const std::string& pointer, const std::string& name, const ShapeSpec& shape,
                     BodyKind kind, int joint,
                     const Eigen::Isometry3d& at = Eigen::Isometry3d::Identity());
    std::vector<Eigen::Isometry3d> lastFrames_; ///< joint frames at the last closestAt()
};

struct ClearanceReport {
    std::vector<ClearanceSample> nodes; ///< j = 0..m
    double minimum = kInf;              ///< m, over the nodes
    int minNode = -1;
    std::string minPair;
    int collidingNodes = 0; ///< nodes with a pair at distance < 0
    int closeNodes = 0;     ///< nodes with a pair closer than the scene's clearance
    /// Between the nodes: the smallest distance on a grid kFineGrid times finer than the nodes,
    /// the joints moving as the trajectory's transcription interpolates them (positionAt), its
    /// time (s) and pair.
    std::vector<double> fine; ///< m, at t = i h / kFineGrid, i = 0..kFineGrid m
    double fineMinimum = kInf;
    double fineTime = 0.0;
    std::string finePair;
};

/// Subdivisions per interval of ClearanceReport's fine grid.
inline constexpr int kFineGrid = 20;

/// The clearance at every node of a trajectory (the load body follows the tool point), and on
/// a grid kFineGrid times finer.
ClearanceReport clearanceAlong(const Scenario& sc, const Trajectory& t);

} // namespace maxload
