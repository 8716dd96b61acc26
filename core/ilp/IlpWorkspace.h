#pragma once
// The per-run workspace of the ILP (ilp/IlpSolver.h) and of its refinement
// (ilp/Refinement.h): the state-space dynamics of one scenario, their transcription, the
// constraint families and the fixed data of the run (X_f, the trust-region scales), and the
// LP of one step about an iterate.

#include "constraints/ConstraintFamily.h"
#include "dynamics/Dynamics.h"
#include "geometry/Clearance.h"
#include "lp/LinearizedProblem.h"
#include "model/Scenario.h"
#include "support/Parallel.h"
#include "support/Profile.h"
#include "transcription/Trajectory.h"
#include "transcription/Transcription.h"

#include <algorithm>
#include <memory>

namespace maxload {

/// Per-run workspace: the state-space dynamics, their transcription and the fixed data.
class IlpWorkspace {
public:
    explicit IlpWorkspace(const Scenario& sc)
        : sc(sc), dyn(sc.model), tr(sc, dyn), nf(dyn.freeCount()), nv(dyn.velocityCount()),
          nx(dyn.stateSize()), m(sc.task.points), nc(tr.controls()) {
        tr.setThreads(innerThreads(sc.solver.threads));
    }

    const Scenario& sc;
    StateSpaceDynamics dyn;
    TranscribedDynamics tr;
    int nf; ///< n_q: the free joints' positions in X
    int nv; ///< n_v: the velocity coordinates in X, and the controls (a rail's: n_f)
    int nx, m;
    int nc; ///< torque nodes
    /// The scene's collision geometry (null without a "geometry" section); posed per node.
    std::unique_ptr<RobotGeometry> geometry =
        sc.geometry.empty() ? nullptr : std::make_unique<RobotGeometry>(sc);
    VecX xTarget;
    VecX scale; ///< per-state trust-region scale
    double loadScale = 1.0;
    /// The constraints of every LP (constraints/ConstraintFamily.h), built by start() once X_f
    /// is known.
    ConstraintFamilies families;

    PrescribedSample sample(int j) const { return tr.sample(j); }
    /// The motor of control k (its actuator's): the scale of its torque-rate and polish weights.
    const TorqueSpeedLimits& controlMotor(int k) const {
        return sc.model.actuatorMotor(dyn.controlActuators()[static_cast<size_t>(k)]);
    }

    Iterate fromTrajectory(const Trajectory& t) const {
        Iterate z;
        z.X.resize(nx, m + 1);
        z.u.resize(nv, nc);
        for (int j = 0; j <= m; ++j) {
            z.X.col(j) = dyn.stateOf(t.q.col(j), t.qd.col(j));
            if (j < nc) z.u.col(j) = dyn.controlPart(t.tau.col(j));
        }
        z.m = t.loadMass;
        return z;
    }

    /// The ILP's first iterate from the initial trajectory; fixes X_f (the goal at rest) and the
    /// trust-region scales (each state's range on the initial trajectory, at least 0.1).
    Iterate start(const Trajectory& t0) {
        Iterate z = fromTrajectory(t0);
        xTarget = z.X.col(m);
        xTarget.tail(nv).setZero();
        scale.resize(nx);
        for (int r = 0; r < nx; ++r)
            scale(r) = std::max(0.1, z.X.row(r).maxCoeff() - z.X.row(r).minCoeff());
        loadScale = std::max(1.0, z.m);
        families = constraintFamilies(sc, dyn, tr, geometry.get(), xTarget);
        return z;
    }

    /// The fixed data of another run's workspace (X_f, the trust scales), and this scenario's
    /// families: the same problem's rows under a changed parameter (sensitivity/Sensitivity.h).
    void adopt(const IlpWorkspace& other) {
        xTarget = other.xTarget;
        scale = other.scale;
        loadScale = other.loadScale;
        families = constraintFamilies(sc, dyn, tr, geometry.get(), xTarget);
    }

    /// The transcription's defect (eq. 13 for euler).
    double defect(const Iterate& z) const { return tr.defect(z.X, z.u, z.m); }

    Trajectory toTrajectory(const Iterate& z) const {
        Trajectory t;
        t.duration = sc.task.duration;
        t.points = m;
        t.loadMass = z.m;
        t.transcription = tr.kind();
        const int n = sc.model.dof(), na = sc.model.actuators().count();
        t.q.resize(n, m + 1), t.qd.resize(n, m + 1), t.qdd.resize(n, m + 1), t.tau.resize(na, nc);
        const auto& actuator = dyn.controlActuators();
        for (int j = 0; j <= m; ++j) {
            const PrescribedSample p = sample(j);
            const VecX uj = z.u.col(TranscribedDynamics::controlAt(tr.kind(), j, m));
            const VecX f = dyn.acceleration(z.X.col(j), uj, z.m, p);
            t.q.col(j) = dyn.assemble(z.X.col(j).head(nf), p.q);
            t.qd.col(j) = dyn.jointRates(z.X.col(j), p);
            t.qdd.col(j) = dyn.jointAccelerations(z.X.col(j), f, p);
            if (j < nc) {
                VecX tau = dyn.jointTorques(z.X.col(j), f, z.m, p); // the actuators'
                // the controls themselves (equal to the inverse dynamics up to rounding)
                for (int k = 0; k < nv; ++k) tau(actuator[static_cast<size_t>(k)]) = z.u(k, j);
                t.tau.col(j) = tau;
            }
        }
        return t;
    }

    /// The scene has geometry with at least one checked pair: the LPs get clearance rows.
    bool hasClearanceRows() const { return geometry && !geometry->empty(); }

    /// The ascent's merit: m_L less what the families' elastic slacks would cost (the clearance
    /// violation), the same trade the LP's objective makes. Without geometry it is m_L.
    double merit(const Iterate& z) const {
        double merit = z.m;
        for (const auto& f : families) merit -= f->meritPenalty(z);
        return merit;
    }

    /// The trust box of radius r about z (r <= 0: none) on the states at nodes 1..m,
    /// intersected with the bounds the families set (the joint limits); and m_L within
    /// [0, max_load], likewise.
    void applyTrustRegion(const Iterate& z, double r, LinearizedProblem& p) const {
        if (r > 0)
            for (int j = 1; j <= m; ++j)
                for (int r2 = 0; r2 < nx; ++r2) {
                    double lo = std::max(p.xLower(r2, j), z.X(r2, j) - r * scale(r2));
                    double hi = std::min(p.xUpper(r2, j), z.X(r2, j) + r * scale(r2));
                    if (lo > hi) lo = hi = (z.X(r2, j) > hi ? hi : lo); // box outside the limits
                    p.xLower(r2, j) = lo, p.xUpper(r2, j) = hi;
                }
        p.mLower = 0.0, p.mUpper = sc.task.maxLoad;
        if (r > 0) {
            p.mLower = std::max(0.0, z.m - r * loadScale);
            p.mUpper = std::min(sc.task.maxLoad, z.m + r * loadScale);
        }
    }

    /// The objective's weights beyond m_L and the families' (the end errors' W): the elastic
    /// slacks and the torque-rate smoothing (per joint, relative to its K1).
    void setObjective(bool elastic, LinearizedProblem& p) const {
        p.elasticWeight = elastic ? sc.solver.elasticWeight : 0.0;
        if (sc.solver.torqueRateWeight > 0) {
            p.rateWeight.resize(nv);
            for (int k = 0; k < nv; ++k)
                p.rateWeight(k) = sc.solver.torqueRateWeight / controlMotor(k).K1;
        }
    }

    /// The LP of one ILP step about z (eqs. 42-45 in the sparse form's terms), trust radius r
    /// (r <= 0: none). everyRow: each family writes every row it can have, active or not, so
    /// that the rows are the same at every z (the refinement's NLP, ilp/TranscribedNlp.h).
    LinearizedProblem linearize(const Iterate& z, double r, bool elastic,
                                bool everyRow = false) const {
        LinearizedProblem p;
        p.m = m, p.nx = nx, p.nu = nv, p.controlNodes = nc;
        p.x0 = z.X.col(0);
        p.Xlin = z.X, p.ulin = z.u, p.mlin = z.m;
        const auto lin = [&] {
            ScopedPhase phase(ProfilePhase::Linearization);
            return tr.linearize(z.X, z.u, z.m, p);
        }();
        ScopedPhase phase(ProfilePhase::LpRows);
        for (const auto& family : families) family->addTo({z, lin, everyRow}, p);
        applyTrustRegion(z, r, p);
        setObjective(elastic, p);
        return p;
    }
};

} // namespace maxload
