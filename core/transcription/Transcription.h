#pragma once
// How continuous time becomes nodes: one named choice that the defect, its linearization, the
// LP, the clearance sampling, the checks and the exports all ask.
//
//  - euler (the paper's eq. 13): X(j+1) = X(j) + h F(X(j), tau(j), m_L), the torque tau(j) held
//    over [t_j, t_j+1), j = 0..m-1. Between nodes the state moves on the straight line of the
//    step: y(t_j + s h) = y_j + s h ydot_j.
//  - trapezoidal: X(j+1) = X(j) + h/2 (F(j) + F(j+1)), torques at every node j = 0..m and
//    linear in between. Between nodes each state is the integral of its linearly interpolated
//    derivative, y(t_j + s h) = y_j + s h ydot_j + s^2 h/2 (ydot_j+1 - ydot_j), which meets the
//    next node exactly (that is the trapezoidal rule). Second order: the node values are those
//    of the continuous motion to O(h^2), against euler's O(h).
//
// The state is X = (q_f, qd_f) of the free joints (eq. 12; a differential drive's: (q_f, nu_f),
// dynamics/Dynamics.h); the prescribed joints are given at
// every node in the transcription's own discrete form of their law (prescribedMotion), so they
// satisfy the same rule as the free ones.

#include "dynamics/Dynamics.h"
#include "model/Scenario.h"

#include <vector>

namespace maxload {

struct LinearizedProblem;
struct Trajectory;

const char* transcriptionName(Transcription tr);
/// Torque nodes of a trajectory of m intervals: m (euler) or m + 1 (trapezoidal).
int controlCount(Transcription tr, int m);

/// The interpolant inside interval j at t = t_j + s h, 0 <= s <= 1, as weights on node values:
/// a state y with derivative ydot is y_j + a0 ydot_j + a1 ydot_j+1, a torque c0 tau_j +
/// c1 tau_j+1 (c1 = 0 for euler, whose tau_j+1 may not exist).
struct IntervalWeights {
    double a0 = 0.0, a1 = 0.0; ///< s
    double c0 = 1.0, c1 = 0.0; ///< 1
};
IntervalWeights intervalWeights(Transcription tr, double s, double h);

/// A trajectory's q, qd (all joints) and torques at time `time` (s) by its transcription's
/// interpolant: the motion the plan itself stands for between its nodes.
struct TrajectorySample {
    VecX q, qd, tau;
    VecX qdd; ///< the rates' own interpolant: linear (trapezoidal) or held (euler)
};
TrajectorySample sampleTrajectory(const Trajectory& t, double time);
/// The same inside interval j at fraction s (0..1): s = 1 is the end of interval j, where an
/// euler torque is still tau(j).
TrajectorySample sampleTrajectory(const Trajectory& t, int j, double s);
/// q of all joints at t_j + s h by the transcription's interpolant.
VecX positionAt(const Trajectory& t, int j, double s);

/// The prescribed joints' motion at the nodes, in the transcription's discrete form of their
/// time law, scaled so that the positions end exactly at the end value. euler: the law's
/// velocities at the nodes, q(j+1) = q(j) + h qd(j) and qdd(j) = (qd(j+1) - qd(j))/h;
/// trapezoidal: q(j+1) = q(j) + h/2 (qd(j) + qd(j+1)) and qd(j+1) = qd(j) + h/2 (qdd(j) +
/// qdd(j+1)) with qdd the law's accelerations and qd the law's velocities where its
/// acceleration is linear (the cubic law: the rule is exact for it), else the velocities the
/// rule integrates from the accelerations (the quintic). So every law satisfies the
/// transcription's rule exactly, as the free joints do, and the prescribed joints start and
/// end at rest and reach their end values exactly (the law's own values to O(h^2)).
struct PrescribedMotion {
    MatX q, qd, qdd; ///< n_p x (m+1)
};
PrescribedMotion prescribedMotion(const Scenario& sc);
/// The prescribed joints' continuous law at time `time` (s): what their own controllers follow.
PrescribedSample prescribedLaw(const Scenario& sc, double time);

/// The transcribed state-space dynamics of one scenario: defects and their linearization.
class TranscribedDynamics {
public:
    TranscribedDynamics(const Scenario& sc, const StateSpaceDynamics& dyn);

    Transcription kind() const { return kind_; }
    const StateSpaceDynamics& dynamics() const { return dyn_; }
    int intervals() const { return m_; }
    int controls() const { return controlCount(kind_, m_); }
    double h() const { return h_; }
    const PrescribedMotion& prescribed() const { return pm_; }
    PrescribedSample sample(int j) const { return {pm_.q.col(j), pm_.qd.col(j), pm_.qdd.col(j)}; }

    /// F(X, tau_f, m_L) = (qd_f, f) at node j (eq. 12).
    VecX derivative(int j, const VecX& x, const VecX& tauFree, double loadMass) const;
    /// The torque that acts at node j: tau(j), or for euler's last node the held tau(m-1).
    static int controlAt(Transcription tr, int j, int m) {
        return tr == Transcription::Euler ? std::min(j, m - 1) : j;
    }

    /// max over intervals of |X(j+1) - X(j) - h F(j)| (euler) or |... - h/2 (F(j) + F(j+1))|
    /// (trapezoidal); infinity if any is not finite. X: nx x (m+1), u: nf x controls().
    double defect(const MatX& X, const MatX& u, double loadMass) const;

    /// Linearizes every interval's rule about (X, u, m_L) into the LP's equality rows
    /// E_j X(j+1) = G_j X(j) + H_j tau(j) + Hn_j tau(j+1) + B_j m_L + D_j (eqs. 14-19 for
    /// euler, where E = I and Hn = 0). Fills p.G, p.H, p.B, p.D and, for trapezoidal, p.E and
    /// p.Hn; returns the dynamics' linearization at each control node (for rows on the
    /// prescribed joints' torques).
    std::vector<StateSpaceDynamics::Linearization>
    linearize(const MatX& X, const MatX& u, double loadMass, LinearizedProblem& p) const;
    /// The nodes' linearizations split over this many threads (1: on the caller's; the
    /// results do not depend on it).
    void setThreads(int threads) { threads_ = std::max(1, threads); }

private:
    const StateSpaceDynamics& dyn_;
    Transcription kind_;
    int m_, nf_, nv_; ///< intervals, n_q and n_v of the state X = (q_f, v_f)
    double h_;
    PrescribedMotion pm_;
    int threads_ = 1;
};

} // namespace maxload
