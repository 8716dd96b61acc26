#pragma once
// Iterative Linear Programming (section 6 of the paper), globalized: the paper's plain iteration
// does not converge on its example (docs/model.md).
//
// Each LP maximizes m_L about the current trajectory with the LINEARIZED EULER STEPS AS
// EQUALITIES (eq. 14), so every LP is also a Newton correction of the dynamics (Newton-SLP).
// The torque-speed windows (eqs. 34-37) and joint limits (eq. 29) enter exactly; a trust-region
// box of radius r bounds the state changes (scaled per state) and the change of m_L. After each
// LP the true Euler defect e of the candidate decides: reject if e > accept_defect, else accept
// and resize r. The main loop stops once m_L has fallen at least once, |dm_L| is small and e is
// small; a polish of minimum-norm Newton steps at m_L fixed a hair below then drives the defect
// to ~1e-10. Convergence is judged on accepted, dynamically consistent trajectories only.
//
// The solver is a per-run workspace over an immutable scenario; results are values.

#include "checks/SolutionChecks.h"
#include "checks/Tracking.h"
#include "constraints/ConstraintFamily.h"
#include "constraints/StabilityRows.h"
#include "geometry/Clearance.h"
#include "ilp/Optimality.h"
#include "lp/LinearizedProblem.h"
#include "lp/LpPolicy.h"
#include "model/Scenario.h"
#include "trajectory/InitialTrajectory.h"

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace maxload {

/// The ILP's phases: the ascent maximizes m_L within the trust radius; the polish fixes m_L a
/// hair below and drives the Euler defect to ~1e-10 with minimum-norm Newton steps; the
/// refinement (solver.refine, ilp/Refinement.h) takes the polished optimum to a KKT point
/// of the transcribed problem (one report: Ipopt's run, not an LP).
enum class IlpPhase { Ascent, Polish, Refine };
const char* ilpPhaseName(IlpPhase p); ///< "ascent", "polish", "refine"

struct IterationReport {
    int index = 0; ///< LP solve number, 1-based (the refinement: one past the last LP)
    IlpPhase phase = IlpPhase::Ascent;
    double loadMass = 0.0;     ///< m_L of the LP's candidate, kg
    double acceptedLoad = 0.0; ///< m_L of the current accepted trajectory after this LP, kg
    bool accepted = false;
    double radius = 0.0;      ///< trust radius used by this LP
    double endError = 0.0;    ///< max end error e of the LP (eq. 47)
    double stateChange = 0.0; ///< max |X^{k+1}(j) - X^k(j)| (eq. 48)
    double loadChange = 0.0;  ///< |m_L^{k+1} - m_L^k| (eq. 49), kg
    double defect = 0.0;      ///< true Euler defect of the candidate
    double slack = 0.0;       ///< largest elastic slack the LP used
    int lpRows = 0, lpCols = 0;
    size_t lpNonZeros = 0;
    double lpSeconds = 0.0;            ///< LP solver time (all attempts)
    long long lpIterations = 0;        ///< interior-point iterations or simplex pivots
    std::string lpMethod;              ///< the backend that answered (LpOutcome::method)
    std::vector<LpAttempt> lpAttempts; ///< the backends asked, in order (LpPolicy.h)
    LpCertificate lpCertificate;       ///< of the answer used (computed: false for lp_solve)
    double buildSeconds = 0.0;         ///< linearization and LP assembly time
    LpStatus lpStatus = LpStatus::Failed;
    double lpObjective = 0.0; ///< the LP's optimal objective (when optimal)
    /// SolverSettings::checkLps: the same LP solved again by Clp (none: not checked)
    std::optional<LpStatus> oracleStatus;
    double oracleObjective = 0.0;
    LpCertificate oracleCertificate; ///< of Clp's answer, against the LP's own data
    /// The LP's candidate (the polish's, the refinement's point), accepted or not, as a
    /// trajectory: with SolverSettings::keepIterates at m <= kMaxKeptIteratePoints (null else)
    std::shared_ptr<const Trajectory> candidate;
};

/// The largest m whose iterates SolverSettings::keepIterates keeps (a 100-LP run at m = 2000
/// keeps about 40 MB of them).
constexpr int kMaxKeptIteratePoints = 2000;

enum class IlpStatus { Converged, NotConverged, Cancelled, Infeasible, Failed };
const char* ilpStatusName(IlpStatus s);

/// Where the returned trajectory comes from: an ILP iterate, or the initial trajectory at its
/// fixed-path capacity (no consistent iterate was found).
enum class ResultSource { Ilp, InitialTrajectory };
const char* resultSourceName(ResultSource s); ///< "ilp", "initial trajectory"

struct IlpResult {
    IlpStatus status = IlpStatus::Failed;
    std::string message;
    Trajectory initial; ///< the initial trajectory at its fixed-path capacity
    FixedPathCapacity initialCapacity;
    SingularityReport initialSingularities;
    Trajectory optimal; ///< the best dynamically consistent trajectory found
    ResultSource optimalSource = ResultSource::InitialTrajectory;
    double loadMass = 0.0;       ///< m_L of `optimal`
    std::vector<double> history; ///< m_L of every accepted iterate (Fig. 3)
    std::vector<IterationReport> iterations;
    int lpSolves = 0;
    /// LPs the first backend did not answer: solved again with the slacks or by the fallback
    /// (0 with lp_method simplex or clp)
    int lpFallbacks = 0;
    /// Interior-point (or Clp) "optimal" answers whose certificate failed, each then solved by
    /// the fallback (LpPolicy.h)
    int lpCertificateFailures = 0;
    double solveSeconds = 0.0;
    SolutionChecks checks;                     ///< of `optimal`
    std::vector<FamilyCheck> constraints;      ///< of `optimal`, one per constraint family
    SingularityReport singularities;           ///< of `optimal`
    double endError = 0.0;                     ///< max |X(m) - X_f| of `optimal`
    std::vector<std::string> infeasibleGroups; ///< when infeasible: which constraints
    ClearanceReport clearance;                 ///< of `optimal` (empty: the scene has no geometry)
    ClearanceReport initialClearance;          ///< of the initial trajectory
    TrackingReport tracking;                   ///< closed-loop execution of `optimal`
    /// the ZMP against the support polygon along `optimal` (known: a polygon is; with or
    /// without the tip-over rows)
    StabilityReport stability;
    /// Whether `optimal` is a KKT point of the transcribed problem (a converged ILP only)
    OptimalityReport optimality;
};

using IlpProgress = std::function<void(const IterationReport&)>;

class IlpSolver {
public:
    explicit IlpSolver(const Scenario& scenario);
    IlpSolver(Scenario&&) = delete; ///< it keeps a reference: the scenario must outlive it
    /// Run to convergence, the iteration cap, infeasibility or cancellation. `cancel` is
    /// polled before each LP and inside lp_solve, so a cancel returns within one LP solve.
    /// Throws ScenarioError for a scenario whose initial trajectory cannot be built.
    IlpResult solve(const IlpProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

    /// Start from this trajectory (another run's optimum, e.g. before a parameter changed:
    /// maxload-cli whatif) instead of the initial trajectory at its capacity, carrying `load`
    /// (kg; NaN: the trajectory's own m_L), e.g. the sensitivities' prediction. The run first
    /// polishes it at that load (the Newton steps of the polish, with their back-offs) and,
    /// with solver.refine, refines it; only if the polish fails does the ascent start from it,
    /// with trust radius IlpTunables::warmRadius. The initial trajectory is still built: it
    /// fixes X_f and the trust scales and is the result's reference. A trajectory of another
    /// grid is ignored (the ILP from the initial trajectory).
    void setWarmStart(const Trajectory& t, double load = std::numeric_limits<double>::quiet_NaN()) {
        warm_ = t;
        warmLoad_ = load;
    }

    /// The LP of the first iteration (about the initial trajectory at its capacity) with radius
    /// r, for verifying the two forms against each other.
    LinearizedProblem firstLinearization(double radius, bool elastic);

private:
    const Scenario& sc_;
    std::optional<Trajectory> warm_;
    double warmLoad_ = 0.0;
};

} // namespace maxload
