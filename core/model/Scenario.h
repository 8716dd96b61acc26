#pragma once
// A scenario: the robot, the point-to-point task and the solver settings, as one value.

#include "model/Methods.h"
#include "model/RobotModel.h"
#include "model/Shape.h"

#include <algorithm>
#include <string>
#include <vector>

namespace maxload {

enum class TimeLaw { Cubic, Quintic };

/// s(u), s'(u), s''(u) of a rest-to-rest law on u in [0, 1].
struct TimeLawValue {
    double s, ds, dds;
};
TimeLawValue evaluateTimeLaw(TimeLaw law, double u);
const char* timeLawName(TimeLaw law);
/// Whether s'' is linear in u (the cubic law): the trapezoidal rule then integrates the law's
/// own velocities and positions from its accelerations exactly, as nodes hold them.
bool accelerationIsLinear(TimeLaw law);

struct Task {
    Vec3 start = Vec3::Zero(); ///< tool point at t = 0, m
    Vec3 goal = Vec3::Zero();  ///< tool point at t = T, m
    double duration = 1.0;     ///< T, s
    int points = 50;           ///< m: intervals, nodes j = 0..m
    TimeLaw timeLaw = TimeLaw::Cubic;
    std::vector<double> redundancyStart; ///< X_z at t = 0, one per redundancy function
    std::vector<double> redundancyEnd;   ///< X_z at t = T
    VecX ikSeed;     ///< starting guess for the IK at the start point (the branch)
    int detSign = 0; ///< required sign of det(J_a) at the start (0: either)
    double endTolerancePosition = 0.0;  ///< e bound for end positions (eqs. 32-33), m or rad
    double endToleranceVelocity = 0.0;  ///< e bound for end velocities, m/s or rad/s
    double endErrorWeight = 10.0;       ///< W of eq. (46), per unit of error
    bool limitPrescribedTorque = false; ///< also hold prescribed joints to their motor window
    /// r, 0 <= r < 0.5: the plan keeps each actuated joint within (1 - r) of its motor's window,
    /// -(1 - r) K1 <= tau + K2 qd <= (1 - r) K1, leaving r K1 for a controller's feedback.
    double torqueReserve = 0.05;
    double maxLoad = 1000.0; ///< m_max of eq. (45), kg
};

/// The ILP's LP algorithm: interior point with the simplex as fallback, or the simplex alone.
using LpAlgorithm = LpMethod;

/// The default torque-rate weight of the interior point's LPs (the simplex's is 0).
constexpr double kDefaultTorqueRateWeight = 1e-3;

/// The ILP's inner constants: not scene keys (their values follow from the method, and each
/// says why), but named in one place with their meaning, as an options table is. The values
/// are the ones every figure of docs/benchmarks.md was measured with.
struct IlpTunables {
    /// An iterate whose Euler defect is at most this may be returned as the best one.
    double consistentDefect = 1e-6;
    /// The trust radius after an LP that failed numerically (not infeasible): a quarter.
    double failureShrink = 0.25;
    /// After a rejected step: half, and less by sqrt(accept_defect / defect) past it.
    double rejectShrink = 0.5;
    /// After an accepted step whose merit fell: half (the linearization was too optimistic).
    double fallShrink = 0.5;
    /// The radius's largest growth per accepted step, before and after the first fall (after
    /// a fall at most 1.5, so that a zig-zag between two linearizations still shrinks it).
    double growth = 2.0, growthAfterFall = 1.5;
    /// The polish's back-offs of m_L below the ascent's, tried in turn.
    std::vector<double> polishBackoffs{2e-5, 1e-4, 5e-4};
    /// Two more with clearance rows: at the ascent's m_L a consistent trajectory may need the
    /// path to cut into d_min, and a little less load frees the torque to go round.
    std::vector<double> clearanceBackoffs{2e-3, 1e-2};
    /// Newton steps per back-off: after a converged ascent, and when the LP cap ended it; on to
    /// the most while each step cuts the defect tenfold.
    int polishSteps = 3, polishStepsAfterCap = 8, polishMostSteps = 8;
    /// A polish step is kept if it brings the defect below this share of it (a Newton step
    /// halves it at least; one that does not traded the defect for a clearance violation),
    /// and counts as converging below the second share.
    double newtonKeep = 0.5, newtonConverging = 0.1;
    /// The polish LP's trust box with clearance rows: it has flat directions along an obstacle,
    /// where an interior-point answer can carry the states far; Newton steps that remove a
    /// defect of 1e-3 or less stay well inside it.
    double polishBoxWithClearance = 0.05;
    /// The refinement (ilp/Refinement.h): Ipopt's tol and constr_viol_tol (its scaled KKT
    /// error and the rows' violation), its iteration cap, and the barrier parameter it starts
    /// at (small: the start is the ILP's optimum, already near the bounds it holds).
    double refineTolerance = 1e-11;
    int refineMaxIterations = 100;
    double refineMuInit = 1e-8;
    /// The refinement's Hessian of the Lagrangian: differences of the exact first derivatives
    /// (true) or Ipopt's limited-memory quasi-Newton update (false).
    bool refineExactHessian = true;
    /// ... computed anew at every this many Ipopt iterations, kept in between (3: each costs
    /// 3 (n_x + n_u) + 1 evaluations of the rows; near the optimum it changes little).
    int refineHessianEvery = 3;
    /// A result whose KKT residual (ilp/Optimality.h) is at most this is certified a local
    /// optimum of the transcribed problem.
    double kktTolerance = 1e-8;
    /// The trust radius of an ILP started from another run's optimum (IlpSolver::setWarmStart):
    /// the optimum of a changed scene is near, and a wide first step would leave it.
    double warmRadius = 0.05;
};

struct SolverSettings {
    /// The ILP's inner constants (not scene keys).
    IlpTunables tunables;
    LpForm lp = LpForm::Sparse;
    Transcription transcription = Transcription::Trapezoidal; ///< condensed form: euler only
    LpAlgorithm lpMethod = LpAlgorithm::InteriorPoint; ///< sparse form only; condensed: simplex
    int maxIterations = 100;                           ///< cap on LP solves of the main loop
    double initialRadius = 0.2;                        ///< trust radius r at the start
    double minRadius = 1e-6;                           ///< below this the loop stops as stalled
    double acceptDefect = 0.1;    ///< reject a step whose true Euler defect exceeds this
    double targetDefect = 0.02;   ///< radius growth aims at this defect
    double stopDefect = 1e-3;     ///< stop test: defect below this ...
    double stopLoadChange = 2e-4; ///< ... and |dm_L| below this fraction of m_L
    double polishDefect = 1e-10;  ///< the returned trajectory's Euler defect target
    double elasticWeight = 1e4;   ///< weight of the safeguard slacks on the dynamics
    /// weight of sum |tau_i(j+1) - tau_i(j)| / K1_i in the objective, kg per unit (0: none).
    /// It removes the node-to-node chatter of torques wherever the load does not bind them (the
    /// LP optimum is not unique there and a vertex jumps between the limits). lp_solve's simplex
    /// slows badly on it, so a scene that sends its LPs to the simplex defaults to 0.
    double torqueRateWeight = kDefaultTorqueRateWeight;
    double singularityThreshold = 1e-3; ///< |det J_a| below this is flagged near-singular
    double lpTimeLimit = 60.0;          ///< seconds per LP solve; a timed-out LP shrinks the radius
    /// The ILP's last step (solver.refine): Ipopt from the ILP's optimum to a KKT point.
    RefineMethod refine = RefineMethod::None;
    /// Each LP's candidate as a trajectory in its IterationReport (not a scene key: the app's
    /// iteration inspector sets it; up to kMaxKeptIteratePoints intervals).
    bool keepIterates = false;
    /// Re-solve every LP with Clp and report the disagreement (maxload-cli solve --check-lps;
    /// not a scene key): the Clp oracle of the LPs. It does not change the run.
    bool checkLps = false;
    /// Threads for a solve's inner work, the per-node linearization and the result's
    /// simulations (not a scene key; 0: one per hardware thread, at most 4; a sweep runs each
    /// point on 1, its points being its parallel work). Results do not depend on it.
    int threads = 0;
};

/// A hull body's points: at least 4, at most kMaxHullPoints (a hull of a mesh keeps its
/// corners only: a few hundred), spread at least kMinHullThickness m across their flattest
/// direction (a volume).
constexpr size_t kMinHullPoints = 4, kMaxHullPoints = 10000;
constexpr double kMinHullThickness = 1e-6;

/// A link's collision body, in its joint frame: a capsule (the segment from..to with a radius,
/// m), a box (half extents about a centre, with a rotation), or the convex hull of points (a
/// mesh's, in the mesh's frame, placed at center with rotation).
struct LinkGeometry {
    enum class Shape { Capsule, Box, Hull };
    int joint = -1;
    Shape shape = Shape::Capsule;
    double radius = 0.0;
    Vec3 from = Vec3::Zero(), to = Vec3::Zero();
    Vec3 halfExtents = Vec3::Zero();
    Vec3 center = Vec3::Zero(); ///< a box's centre; a hull's frame origin
    Mat3 rotation = Mat3::Identity();
    std::shared_ptr<const HullPoints> points; ///< hull
    std::string source;                       ///< hull: the mesh file it came from, as given
};

/// An obstacle in the world: a shape with a pose.
struct Obstacle {
    std::string name;
    ShapeSpec shape;
    Vec3 position = Vec3::Zero();
    Mat3 rotation = Mat3::Identity();
};

/// The scene's geometry: link capsules, the floor, the load sphere and obstacles.
/// Empty (no links, no obstacles, no floor) when the scene has no "geometry" section.
struct SceneGeometry {
    double clearance = 0.0; ///< d_min, m: the required distance of every checked pair
    /// The ILP checks the clearance at the nodes and at samplesPerInterval - 1 points evenly
    /// inside every interval (1: nodes only).
    int samplesPerInterval = 4;
    bool hasFloor = false;
    double floorHeight = 0.0; ///< z of the floor's top, m
    std::vector<LinkGeometry> links;
    /// Pairs of joints whose link bodies are not checked against each other (joint indices,
    /// the smaller first): bodies that overlap by construction, as an SRDF's
    /// <disable_collisions> says of a robot's links.
    std::vector<std::pair<int, int>> ignoredPairs;
    bool ignored(int jointA, int jointB) const {
        const auto p = std::minmax(jointA, jointB);
        return std::find(ignoredPairs.begin(), ignoredPairs.end(), std::pair(p.first, p.second)) !=
               ignoredPairs.end();
    }
    double loadRadius = 0.0; ///< m; 0: the load has no body (unless loadDensity > 0)
    /// kg/m^3; > 0: the load sphere's radius follows m_L, r = (3 m_L / (4 pi rho))^(1/3)
    double loadDensity = 0.0;
    std::vector<Obstacle> obstacles;
    /// The track the base rides on: a fixed box, not checked against the links of the base's
    /// joints (the carriage that slides on it; RobotModel::base()).
    bool hasTrack = false;
    Obstacle track;
    bool empty() const { return links.empty() && obstacles.empty() && !hasFloor && !hasTrack; }
    bool hasLoad() const { return loadRadius > 0 || loadDensity > 0; }
    /// The load sphere's radius at m_L (kg), m.
    double loadRadiusAt(double loadMass) const;
    /// The sphere the app draws for the load: the load body (hasLoad()), else a sphere of
    /// aluminium (2700 kg/m^3) of mass m_L, so that its size shows the load; m.
    double displayedLoadRadius(double loadMass) const;
};

/// The tip-over constraint (constraints/StabilityRows.h, scene section "stability"): the
/// zero-moment point of the ground's reaction stays inside the support polygon shrunk by a
/// margin. The polygon is in the base frame (a differential drive's chassis, a rail's carriage;
/// the world for a fixed base) projected on the floor.
struct StabilitySettings {
    bool enabled = false;     ///< the LP's rows (the check is reported whenever a polygon is known)
    double margin = 0.0;      ///< m: the polygon shrunk by this on every side
    double floorHeight = 0.0; ///< z of the floor the robot stands on, m
    /// vertices, counter-clockwise (convexHull), m; empty: a differential drive's contacts
    std::vector<Eigen::Vector2d> polygon;
    bool known() const { return !polygon.empty(); }
};

/// The closed-loop execution check (checks/Tracking.h): computed-torque PD feedback on the plan.
struct TrackingSettings {
    double naturalFrequency = 20.0; ///< omega_n of the error dynamics, rad/s
    double damping = 1.0;           ///< zeta
    double tolerance = 5e-3;        ///< executable: the tool stays within this of the plan, m
    int substeps = 20;              ///< RK4 steps per interval (h/20 or finer)
};

struct Scenario {
    std::string name;
    std::string description;
    RobotModel model;
    Task task;
    SolverSettings solver;
    SceneGeometry geometry;
    TrackingSettings tracking;
    StabilitySettings stability;
};

/// A torque window at one instant, N·m (revolute) or N (prismatic): lower <= tau <= upper.
struct TorqueWindow {
    double lower = 0.0, upper = 0.0;
    /// How far tau lies above or below it; negative inside.
    double excess(double tau) const { return std::max(tau - upper, lower - tau); }
};
/// The window the plan keeps actuator k's torque in at its speed (rad/s or m/s; a wheel's:
/// the wheel's speed relative to the chassis): its motor's lines (eqs. 36-37) less the task's
/// torque reserve r K1. The one owner of "the plan window", asked by the LP's rows, the
/// fixed-path capacity, the checks, the charts and the 3D view. Actuators are
/// RobotModel::actuators(): for a rail or a fixed base actuator i is joint i.
TorqueWindow planWindow(const Scenario& sc, int actuator, double speed);
/// The actuators held to a torque window: those of the free joints (and a differential
/// drive's wheels), and those of the prescribed joints if the task says so.
std::vector<int> limitedActuators(const Scenario& sc);
/// The motor's full window of actuator k at its speed (no reserve): what a controller can use,
/// and what the closed-loop check clips to.
TorqueWindow motorWindow(const Scenario& sc, int actuator, double speed);

/// The largest m accepted (nodes); sizes beyond it are refused as absurd.
constexpr int kMaxPoints = 20000;
/// The largest m for the condensed LP form, whose rows are dense.
constexpr int kMaxCondensedPoints = 400;
/// The largest number of joints (the automatic differentiation uses fixed-capacity vectors).
constexpr int kMaxJoints = 16;

} // namespace maxload
