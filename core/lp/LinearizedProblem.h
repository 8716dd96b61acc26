#pragma once
// The LP of one ILP iteration, built from the dynamics linearized about the current trajectory
// (eqs. 14-19), in two equivalent forms:
//  - condensed (the paper's eq. 45): the states are eliminated by the recursions of eqs. 20-26,
//    X(j) = X_h(j) + beta_j m_L + sum_i alpha_ji tau(i), leaving m_L, tau and e as variables;
//  - sparse (the default): the states stay LP variables and the linearized steps of the
//    transcription, E_j X(j+1) = G_j X(j) + H_j tau(j) + Hn_j tau(j+1) + B_j m_L + D_j, are
//    equality rows (euler: E = I, Hn = 0). Same LP, far fewer non-zeros: O(m) instead of O(m^2).
//    The condensed form is the paper's, written for euler; it refuses E and Hn.
// Constraints on states (joint limits, trust-region box, torque-speed windows eqs. 34-37,
// end-state tolerances eqs. 32-33) are written once, on X(j), and each form places them.

#include "lp/LinearProgram.h"
#include "model/RobotModel.h"

#include <atomic>
#include <string>
#include <vector>

namespace maxload {

struct LinearizedProblem {
    int m = 0;              ///< intervals
    int nx = 0;             ///< state size 2 n_f
    int nu = 0;             ///< controls n_f
    int controlNodes = 0;   ///< torque nodes: m (euler) or m + 1 (trapezoidal)
    VecX x0;                ///< X(0), fixed
    std::vector<MatX> G, H; ///< eq. (15) nx x nx, eq. (16) nx x nu; j = 0..m-1
    std::vector<VecX> B, D; ///< eq. (17), eq. (18); j = 0..m-1
    std::vector<MatX> E;    ///< nx x nx on X(j+1) (empty: the identity)
    std::vector<MatX> Hn;   ///< nx x nu on tau(j+1) (empty: none)

    MatX xLower, xUpper; ///< nx x (m+1): bounds on X(j), j = 1..m (column 0 unused)
    MatX uLower, uUpper; ///< nu x controlNodes: bounds on tau(j)
    double mLower = 0.0, mUpper = kInf;

    /// lower <= ax . X(node) + axNext . X(node+1) + au . tau(node) + am m_L <= upper
    /// (au empty or node >= controlNodes: none; axNext empty: none, sparse form only)
    struct NodeRow {
        int node = 0;
        VecX ax, au, axNext;
        double am = 0.0;
        double lower = -kInf, upper = kInf;
        int group = 0;
        /// > 0 (sparse form): a slack s >= 0 at this cost per unit relaxes the lower bound, so
        /// a row the current trajectory violates (a clearance) cannot make the LP infeasible.
        double elastic = 0.0;
    };
    std::vector<NodeRow> nodeRows;
    std::vector<std::string> groups; ///< names of NodeRow groups

    /// The linearization point (the current iterate); empty if unknown. Passed to the LP as its
    /// reference point.
    MatX Xlin, ulin;
    double mlin = 0.0;

    VecX xTarget; ///< X_f
    VecX eMax;    ///< bound on each end error e (>= 0)
    VecX eWeight; ///< W of eq. (46)

    double loadWeight = 1.0;    ///< objective coefficient of m_L
    double elasticWeight = 0.0; ///< > 0: slacks on every linearized Euler step, at this cost
    MatX uRef;                  ///< polish: minimize sum uWeight_i |tau_i(j) - uRef_i(j)|
    VecX uWeight;               ///< (empty: no such term)
    /// Torque-rate regularization: subtract sum_j,i rateWeight_i |tau_i(j+1) - tau_i(j)| from
    /// the objective (empty: none). Without it the simplex returns a vertex, and wherever the
    /// load is not limited the torques chatter between their limits from node to node.
    VecX rateWeight;
};

struct LinearizedSolution {
    LpSolution lp;
    MatX X; ///< nx x (m+1), X(0) = x0
    MatX u; ///< nu x controlNodes
    double m = 0.0;
    VecX e;             ///< end errors
    double slack = 0.0; ///< largest elastic slack used
    int rows = 0, cols = 0;
    size_t nonZeros = 0;
    double buildSeconds = 0.0;
};

/// Where each variable of a LinearizedProblem sits among its LP's columns (both forms; the
/// states are columns of the sparse form only).
struct LpColumns {
    int mL = 0;
    int x0 = -1; ///< first state column (sparse only): X(j)_r at x0 + (j-1) nx + r
    int u0 = 0;  ///< tau(j)_c at u0 + j nu + c
    int e0 = 0;  ///< e_r at e0 + r
    int s0 = -1; ///< slacks: s+(j)_r at s0 + 2 j nx + r, s-(j)_r at s0 + (2j+1) nx + r
    /// polish: tau - uRef = a+ - a-, a+ at a0 + 2 (j nu + k), a- after it
    int a0 = -1;
    /// torque rates: tau(j+1) - tau(j) = v+ - v-, j = 0..controlNodes-2, laid out as a0's
    int v0 = -1;
    /// The column of state r at node j >= 1 (node 0 is fixed), sparse form.
    int stateColumn(int j, int r, int nx) const { return x0 + (j - 1) * nx + r; }
    int controlColumn(int j, int k, int nu) const { return u0 + j * nu + k; }
};

/// The sparse form's LP, built and not solved: its rows are the linearized steps (eq. 14, nx
/// per interval in order), then the node rows in p.nodeRows' order, then the end state's two
/// rows per state (eqs. 32-33), then the torque-rate rows; `c` gets its columns, `rowSlacks`
/// the columns of the elastic node rows' slacks.
LinearProgram sparseFormProgram(const LinearizedProblem& p, LpColumns& c,
                                std::vector<int>* rowSlacks = nullptr);

/// max_j |E_j X(j+1) - (G_j X(j) + H_j tau(j) + Hn_j tau(j+1) + B_j m_L + D_j)|: how far
/// (X, tau, m_L) is from satisfying the linearized steps (eq. 14).
double linearizedStepResidual(const LinearizedProblem& p, const MatX& X, const MatX& u, double mL);

LinearizedSolution solveSparseForm(const LinearizedProblem& p, const LpOptions& o = {},
                                   const std::atomic<bool>* cancel = nullptr);
LinearizedSolution solveCondensedForm(const LinearizedProblem& p, const LpOptions& o = {},
                                      const std::atomic<bool>* cancel = nullptr);

} // namespace maxload
