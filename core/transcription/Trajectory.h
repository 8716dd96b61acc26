#pragma once
// A discretized trajectory (nodes j = 0..m, h = T/m) as a value that can cross threads; the
// transcription's defect of it; and the smooth motion through its node positions that the
// checks on the fine grid use (checks/SolutionChecks.h says why).

#include "model/Scenario.h"

namespace maxload {

struct Trajectory {
    double duration = 0.0; ///< T, s
    int points = 0;        ///< m
    double loadMass = 0.0; ///< m_L carried, kg
    /// What the nodes stand for between them (transcription/Transcription.h).
    Transcription transcription = Transcription::Euler;
    MatX q, qd, qdd; ///< n x (m+1), all joints; euler: qdd column m is the held end acceleration
    /// n x controlCount(transcription, m): euler tau(j) held on [t_j, t_j+1), j < m;
    /// trapezoidal tau(j) at every node, linear in between. Prescribed joints: the torque they
    /// need.
    MatX tau;
    double h() const { return duration / points; }
    double time(int j) const { return duration * j / points; }
    /// The time node j stands for, s: trapezoidal h (h/2 at the ends); a control node of euler
    /// (its torque held over the interval after it) h. `controlNode` false: the states' nodes
    /// 0..m, by the trapezoid.
    double nodeSeconds(int j, bool controlNode = true) const {
        const bool trapezoid = !controlNode || tau.cols() == points + 1;
        return trapezoid && (j == 0 || j == points) ? 0.5 * h() : h();
    }
};

/// The transcription's defect of a trajectory, all joints: max over intervals and rows of
/// |q(j+1) - q(j) - h qd(j)| and |qd(j+1) - qd(j) - h qdd(j)| (euler), or the same with the
/// trapezoid's h/2 (y'(j) + y'(j+1)).
double trajectoryDefect(const Trajectory& t);
/// The same in the state's own coordinates: a differential drive's velocity rows are those of
/// its velocity coordinates nu = B^T qd (the wheels' speeds, the joints' rates), against
/// nu' = B^T qdd + Bdot^T qd, as the transcription integrates them; a rail's are qd's.
double trajectoryDefect(const RobotModel& model, const Trajectory& t);
/// A differential drive's motion start to goal: the heading's change (rad) and the reference
/// point's distance (m); zeros for a rail or a fixed base.
struct BaseMotion {
    double headingChange = 0.0, distance = 0.0;
};
BaseMotion baseMotion(const RobotModel& model, const Trajectory& t);
/// The no-slip residual of a differential drive, max |J_c(q) qd| (m/s): at the nodes, and on
/// a grid `refine` times finer of the transcription's interpolant of the positions
/// (positionAt) with its own time derivative (trapezoidal: qd linear between the nodes; euler:
/// held), the rolling a base that follows the interpolated poses needs; 0 for a rail or a
/// fixed base.
struct NonholonomicResidual {
    double nodes = 0.0, fine = 0.0;
    double fineTime = 0.0; ///< s
};
NonholonomicResidual nonholonomicResidual(const RobotModel& model, const Trajectory& t,
                                          int refine = 20);

/// How the nodes' qd and qdd relate to q: samples of a smooth motion (the initial trajectory or
/// a trapezoidal result), or explicit Euler's forward differences (an euler ILP result), which
/// are interpolated through the node positions with central differences instead.
enum class NodeRates { Exact, EulerForward };

/// The smooth motion through a trajectory's node positions used by the checks: node positions
/// with central-difference velocities and accelerations (see above).
Trajectory smoothedNodes(const Trajectory& t);
/// q, qd, qdd at time t by quintic Hermite interpolation of the nodes' q, qd, qdd.
void interpolateTrajectory(const Trajectory& t, double time, VecX& q, VecX& qd, VecX& qdd);

} // namespace maxload
