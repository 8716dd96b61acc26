#include "ilp/IlpSolver.h"
#include "ilp/IlpWorkspace.h"

#include "support/Parallel.h"
#include "support/Profile.h"

#include "dynamics/Dynamics.h"
#include "ilp/Refinement.h"
#include "ilp/TranscribedNlp.h"
#include "kinematics/Kinematics.h"
#include "lp/LpPolicy.h"
#include "support/Format.h"
#include "support/SceneError.h"
#include "transcription/Transcription.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

namespace maxload {

const char* ilpStatusName(IlpStatus s) {
    switch (s) {
    case IlpStatus::Converged:
        return "converged";
    case IlpStatus::NotConverged:
        return "not converged";
    case IlpStatus::Cancelled:
        return "cancelled";
    case IlpStatus::Infeasible:
        return "infeasible";
    case IlpStatus::Failed:
        return "failed";
    }
    return "?";
}

const char* ilpPhaseName(IlpPhase p) {
    switch (p) {
    case IlpPhase::Ascent:
        return "ascent";
    case IlpPhase::Polish:
        return "polish";
    case IlpPhase::Refine:
        return "refine";
    }
    return "?";
}

const char* resultSourceName(ResultSource s) {
    return s == ResultSource::Ilp ? "ilp" : "initial trajectory";
}

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The oracle (SolverSettings::checkLps): the very LP the answer came from (with or without the
/// slacks, as its last backend had it) solved again by Clp, its status and objective in `rep`.
void checkWithClp(const Scenario& sc, const LinearizedProblem& p, bool tight,
                  const std::atomic<bool>* cancel, IterationReport& rep) {
    const LpOptions o = ilpLpOptions(sc.solver, LpMethod::Clp, tight);
    LinearizedSolution c;
    if (sc.solver.lp == LpForm::Condensed) {
        c = solveCondensedForm(p, o, cancel);
    } else {
        LinearizedProblem q = p;
        if (!rep.lpAttempts.empty() && !rep.lpAttempts.back().slacks) q.elasticWeight = 0.0;
        c = solveSparseForm(q, o, cancel);
    }
    rep.oracleStatus = c.lp.status;
    rep.oracleObjective = c.lp.objective;
    rep.oracleCertificate = c.lp.certificate;
}

/// Which constraint groups make an LP infeasible: each group of node rows is dropped in turn,
/// and the groups whose removal makes the LP feasible are named; failing that, the end state.
std::vector<std::string> infeasibleGroups(const LinearizedProblem& p, const LpOptions& o,
                                          const std::atomic<bool>* cancel) {
    LinearizedProblem q = p;
    q.elasticWeight = 0.0;
    std::vector<std::string> out;
    // 1) relax the windows one group at a time and see which relaxations restore feasibility
    const int ng = static_cast<int>(p.groups.size());
    for (int g = 0; g < ng; ++g) {
        LinearizedProblem r = q;
        for (auto& row : r.nodeRows)
            if (row.group == g) row.lower = -kInf, row.upper = kInf;
        if (cancel && cancel->load()) return out;
        if (solveSparseForm(r, o, cancel).lp.ok()) out.push_back(p.groups[static_cast<size_t>(g)]);
    }
    if (out.empty()) {
        LinearizedProblem r = q;
        r.eMax = VecX::Constant(p.nx, kInf);
        if (solveSparseForm(r, o, cancel).lp.ok()) out.push_back("end state (eqs. 32-33)");
    }
    if (out.empty()) out.push_back("the torque windows together with the joint limits");
    return out;
}
} // namespace

IlpSolver::IlpSolver(const Scenario& scenario) : sc_(scenario) {}

namespace {
/// The initial trajectory carrying its fixed-path capacity (0 when no load fits).
Trajectory initialAtCapacity(const Scenario& sc, FixedPathCapacity& cap) {
    ScopedPhase phase(ProfilePhase::Initial);
    Trajectory t0 = initialTrajectory(sc, 0.0);
    cap = fixedPathCapacity(sc, t0);
    t0.loadMass = cap.feasible ? cap.capacity : 0.0;
    t0.tau = trajectoryTorques(sc, t0, t0.loadMass);
    return t0;
}
} // namespace

LinearizedProblem IlpSolver::firstLinearization(double radius, bool elastic) {
    IlpWorkspace ws(sc_);
    FixedPathCapacity cap;
    const Iterate z = ws.start(initialAtCapacity(sc_, cap));
    return ws.linearize(z, radius, elastic);
}

namespace {
/// How a phase of the run ended: go on, or the run is over (its result set), or cancelled.
enum class Phase { Continue, Done, Cancelled };

/// One run of the ILP (IlpSolver::solve): the iterate, the trust radius and the best consistent
/// iterate so far, and the phases that move them: the ascent (eqs. 42-45 within a trust region),
/// the diagnosis of an infeasible LP, and the polish (minimum-norm Newton steps at fixed m_L).
class IlpRun {
public:
    IlpRun(const Scenario& sc, const IlpProgress& progress, const std::atomic<bool>* cancel,
           const Trajectory* warm, double warmLoad)
        : sc_(sc), S(sc.solver), T(sc.solver.tunables), progress_(progress), cancel_(cancel),
          ws(sc), warm_(warm), warmLoad_(warmLoad) {}

    IlpResult run() {
        t0 = initialAtCapacity(sc_, res.initialCapacity);
        res.initial = t0;
        res.initialSingularities = singularityReport(sc_, t0);
        z = ws.start(t0);
        if (endPosesTooClose()) return std::move(res);
        // An initial trajectory that no load fits (not even m_L = 0) does not make the task
        // infeasible: the ILP starts from it at m_L = 0 and either finds a feasible trajectory
        // or an infeasible LP, whose constraints it names.
        initialNote =
            res.initialCapacity.feasible ? std::string() : res.initialCapacity.message + "; ";
        r = S.initialRadius;
        const bool warmed = warm_ && warm_->points == ws.m && warm_->q.rows() == sc_.model.dof() &&
                            warm_->tau.cols() == ws.nc && warm_->tau.rows() == t0.tau.rows();
        if (warmed) {
            const VecX x0 = z.X.col(0); // the start state is the task's
            z = ws.fromTrajectory(*warm_);
            // another T: the same path at the same share of the time, its speeds scaled
            if (warm_->duration > 0 && warm_->duration != sc_.task.duration)
                z.X.bottomRows(ws.nv) *= warm_->duration / sc_.task.duration;
            z.X.col(0) = x0;
            if (std::isfinite(warmLoad_) && warmLoad_ >= 0) z.m = warmLoad_;
            r = T.warmRadius;
        }
        zDefect = ws.defect(z);
        if (!res.initialCapacity.feasible && !warmed) z.m = 0.0;
        zMerit = ws.merit(z);
        Phase phase = warmed ? polishWarmStart() : Phase::Continue;
        if (phase == Phase::Continue) phase = ascend();
        if (phase == Phase::Continue) phase = polish();
        if (phase == Phase::Cancelled)
            finishWith(IlpStatus::Cancelled, bestTrajectory(), bestSource(), "cancelled");
        else if (phase == Phase::Continue)
            finishUnconverged();
        return std::move(res);
    }

private:
    bool cancelled() const { return cancel_ && cancel_->load(); }
    Trajectory bestTrajectory() const { return haveBest ? ws.toTrajectory(best) : t0; }
    ResultSource bestSource() const {
        return haveBest ? ResultSource::Ilp : ResultSource::InitialTrajectory;
    }
    void report(const IterationReport& rep) {
        res.iterations.push_back(rep);
        if (progress_) progress_(rep);
    }

    /// The result: the trajectory and its checks (a cancel skips the simulations, seconds at
    /// large m: it asks for the result now).
    void finishWith(IlpStatus st, const Trajectory& best, ResultSource source,
                    const std::string& msg) {
        res.status = st;
        res.message = msg;
        res.optimal = best;
        res.optimalSource = source;
        res.loadMass = best.loadMass;
        const bool eulerNodes =
            source == ResultSource::Ilp && best.transcription == Transcription::Euler;
        const bool simulate = !cancelled();
        ScopedPhase phase(ProfilePhase::Checks);
        const NodeRates rates = eulerNodes ? NodeRates::EulerForward : NodeRates::Exact;
        // the two simulations apart from the rest: each job writes its own part of res, and
        // none touches the families' collision world but the last
        runJobs({[&] { res.checks = checkSolution(sc_, best, rates, 20, 20, simulate); },
                 [&] {
                     if (simulate) res.tracking = checkTracking(sc_, best);
                 },
                 [&] {
                     res.stability = stabilityAlong(sc_, best, 20, simulate);
                     res.constraints =
                         checkFamilies(ws.families, best, {simulate, rates, 20, &res.stability});
                     res.singularities = singularityReport(sc_, best);
                     res.clearance = clearanceAlong(sc_, best);
                     res.initialClearance = clearanceAlong(sc_, res.initial);
                 }},
                innerThreads(S.threads));
        const Iterate zb = ws.fromTrajectory(best);
        res.endError = (zb.X.col(ws.m) - ws.xTarget).cwiseAbs().maxCoeff();
        res.solveSeconds = since(tStart);
    }

    /// The start and goal poses are fixed by the task: a pair closer than d_min there cannot be
    /// mended by any trajectory (a load sized by its density is checked at its smallest).
    bool endPosesTooClose() {
        if (!ws.hasClearanceRows()) return false;
        const double dMin = sc_.geometry.clearance;
        ws.geometry->setLoadMass(0.0);
        for (int j : {0, ws.m}) {
            const ClearanceSample c = ws.geometry->closestAt(t0.q.col(j));
            if (c.distance >= dMin - 1e-6) continue;
            const std::string pose = j == 0 ? "start" : "goal";
            res.infeasibleGroups = {"clearance at the " + pose + " pose: " + c.pair};
            finishWith(IlpStatus::Infeasible, t0, ResultSource::InitialTrajectory,
                       "at the " + pose + " pose (t = " + numberText(t0.time(j), 5) + " s) " +
                           c.pair +
                           (c.distance < 0 ? " overlap by " + numberText(-c.distance, 5) + " m"
                                           : " are " + numberText(c.distance, 5) + " m apart") +
                           ", closer than d_min = " + numberText(dMin, 5) +
                           " m: no trajectory between these end points keeps the "
                           "clearance (move the obstacle or task." +
                           pose + ", or lower geometry.clearance)");
            return true;
        }
        return false;
    }

    LinearizedSolution runLp(const LinearizedProblem& p, IlpPhase phase, IterationReport& rep,
                             double buildSeconds) {
        const bool polish = phase == IlpPhase::Polish; // tight tolerances
        LpOutcome out = solveIlpLp(S, p, polish, cancel_, &warm);
        LinearizedSolution sol = std::move(out.solution);
        rep.lpMethod = out.method;
        rep.lpIterations = sol.lp.iterations;
        rep.lpObjective = sol.lp.objective;
        rep.lpCertificate = sol.lp.certificate;
        res.lpFallbacks += out.fellBack();
        rep.lpAttempts = std::move(out.attempts);
        if (S.checkLps) checkWithClp(sc_, p, polish, cancel_, rep);
        ++res.lpSolves;
        res.lpCertificateFailures += certificateFailures(rep.lpAttempts);
        rep.index = res.lpSolves;
        rep.phase = phase;
        rep.lpRows = sol.rows, rep.lpCols = sol.cols, rep.lpNonZeros = sol.nonZeros;
        rep.lpSeconds = sol.lp.seconds;
        rep.buildSeconds = buildSeconds + sol.buildSeconds;
        rep.lpStatus = sol.lp.status;
        return sol;
    }

    /// A warm start near the optimum of its problem: polish it at its load and end there (with
    /// the refinement); Continue (to the ascent from it) if the polish cannot make it
    /// consistent at that load.
    Phase polishWarmStart() {
        converged = fell = true;
        const Phase phase = polish();
        if (phase != Phase::Continue) return phase;
        converged = fell = false;
        return Phase::Continue;
    }

    /// The candidate in its report, for the app's iteration inspector (SolverSettings::
    /// keepIterates).
    void keepCandidate(const Iterate& cand, IterationReport& rep) const {
        if (S.keepIterates && ws.m <= kMaxKeptIteratePoints)
            rep.candidate = std::make_shared<const Trajectory>(ws.toTrajectory(cand));
    }

    /// The ascent: an LP per step about the current iterate within the trust radius, until
    /// m_L and the trajectory stop changing, the radius collapses or the LP cap is reached.
    Phase ascend() {
        while (res.lpSolves < S.maxIterations) {
            if (cancelled()) return Phase::Cancelled;
            const Phase step = ascentStep();
            if (step != Phase::Continue) return step;
            if (converged || r < S.minRadius) break;
        }
        return Phase::Continue;
    }

    /// The ascent's LP about z within radius r, without the trust region once if that is
    /// infeasible; NOT optimal: numerical trouble shrinks r, infeasibility ends the run
    /// (diagnose).
    Phase ascentStep() {
        const auto tb = Clock::now();
        const LinearizedProblem p = ws.linearize(z, r, true);
        IterationReport rep;
        rep.radius = r;
        LinearizedSolution sol = runLp(p, IlpPhase::Ascent, rep, since(tb));
        if (sol.lp.status == LpStatus::Cancelled || cancelled()) return Phase::Cancelled;
        if (sol.lp.status == LpStatus::Infeasible && res.lpSolves < S.maxIterations) {
            // Infeasible within the trust region; try once without it before concluding.
            report(rep);
            const auto tw = Clock::now();
            const LinearizedProblem wide = ws.linearize(z, -1.0, true);
            rep = IterationReport{};
            rep.radius = 0.0; // no trust box
            sol = runLp(wide, IlpPhase::Ascent, rep, since(tw));
            if (sol.lp.status == LpStatus::Cancelled || cancelled()) return Phase::Cancelled;
        }
        if (!sol.lp.ok()) {
            if (sol.lp.status == LpStatus::Infeasible) return diagnose(rep);
            // numerical trouble: shrink and retry
            r *= T.failureShrink;
            rep.acceptedLoad = z.m;
            report(rep);
            return Phase::Continue;
        }
        takeStep(sol, rep);
        report(rep);
        return Phase::Continue;
    }

    /// An LP infeasible even without the trust region: Clp, which certifies infeasibility as
    /// the interior point cannot, names the constraint groups that cannot all hold.
    Phase diagnose(IterationReport& rep) {
        const LpOptions o = ilpLpOptions(S, LpMethod::Clp, false);
        res.infeasibleGroups = infeasibleGroups(ws.linearize(z, -1.0, true), o, cancel_);
        if (cancelled()) return Phase::Cancelled;
        std::string groups;
        for (const auto& g : res.infeasibleGroups) groups += (groups.empty() ? "" : "; ") + g;
        report(rep);
        finishWith(IlpStatus::Infeasible, bestTrajectory(), bestSource(),
                   initialNote + "the LP about the " +
                       (res.history.empty() ? std::string("initial") : std::string("current")) +
                       " trajectory is infeasible, even without a trust region; the "
                       "constraints that cannot all hold: " +
                       groups);
        return Phase::Done;
    }

    /// The ascent's candidate: accepted if its defect is small enough (the radius then grows,
    /// or halves where the merit fell), else rejected with a smaller radius; sets `converged`.
    void takeStep(const LinearizedSolution& sol, IterationReport& rep) {
        Iterate cand{sol.X, sol.u, sol.m};
        const double e = ws.defect(cand);
        keepCandidate(cand, rep);
        rep.loadMass = cand.m;
        rep.defect = e;
        rep.endError = sol.e.size() ? sol.e.maxCoeff() : 0.0;
        rep.slack = sol.slack;
        rep.stateChange = (cand.X - z.X).cwiseAbs().maxCoeff();
        rep.loadChange = std::fabs(cand.m - z.m);
        if (!(e <= S.acceptDefect)) {
            rep.accepted = false;
            r *= T.rejectShrink * std::min(1.0, std::sqrt(S.acceptDefect / e));
        } else {
            rep.accepted = true;
            const double dm = cand.m - z.m;
            // A fall of the merit shrinks the radius. Without geometry the merit is m_L; with
            // it, a step that gives up load to get out of an obstacle is progress.
            const double candMerit = ws.merit(cand);
            const double dMerit = candMerit - zMerit;
            zMerit = candMerit;
            if (dMerit < 0) {
                fell = true;
                r *= T.fallShrink;
            } else {
                // After a fall, grow by at most 1.5: a fall halves r, so a zig-zag between two
                // linearizations (the faces and edges of a box obstacle take turns) still
                // shrinks r.
                r *= std::min(fell ? T.growthAfterFall : T.growth,
                              std::sqrt(S.targetDefect / std::max(e, 1e-300)));
            }
            z = cand;
            zDefect = e;
            res.history.push_back(z.m);
            if (e <= T.consistentDefect && (!haveBest || zMerit > bestMerit))
                best = z, bestMerit = zMerit, haveBest = true;
            // Stop on an accepted, consistent-enough step after at least one fall. When m_L sits
            // at one of its bounds (max_load, or 0) no fall comes and the LP's objective no
            // longer steers the states: stop there and let the polish's minimum-norm Newton
            // steps make the trajectory consistent.
            // The merit must settle too (a path still leaving an obstacle is not done): to the
            // load's tolerance, or 1e-4 kg, which is 0.1 µm of summed violation at 1e3 kg/m.
            const double tol = std::max(S.stopLoadChange * z.m, 1e-9);
            const double meritTol = std::max(tol, 1e-4);
            const bool settled = std::fabs(dm) < tol && std::fabs(dMerit) < meritTol;
            const bool atBound = z.m >= sc_.task.maxLoad * (1 - 1e-12) || z.m <= 1e-12;
            if (fell && settled && e < S.stopDefect) converged = true;
            if (atBound && settled) converged = true;
        }
        rep.acceptedLoad = z.m;
    }

    /// The polish LP about w: minimum sum |tau - tau(w)| / K1 at m_L = w.m, no torque-rate term.
    LinearizedProblem polishLp(const Iterate& w) {
        // With clearance rows the polish LP has flat directions (along an obstacle) where an
        // interior-point solution can carry the states far: a box keeps the Newton steps, which
        // correct a defect of 1e-3 or less, local.
        LinearizedProblem p =
            ws.linearize(w, ws.hasClearanceRows() ? T.polishBoxWithClearance : -1.0, true);
        p.mLower = p.mUpper = w.m;
        p.loadWeight = 0.0;
        p.rateWeight.resize(0);
        p.uRef = w.u;
        p.uWeight.resize(ws.nv);
        for (int i = 0; i < ws.nv; ++i) p.uWeight(i) = 1.0 / ws.controlMotor(i).K1;
        return p;
    }

    /// Newton steps from w at its m_L until the defect reaches polish_defect, a step fails to
    /// cut it enough (IlpTunables::newtonKeep), or the step count runs out (polishSteps, and on
    /// to polishMostSteps while Newton is converging: stopping one step short would cost a
    /// larger back-off). The defect reached is left in e.
    Phase newtonSteps(Iterate& w, double& e, int polishSteps) {
        double ePrev = kInf;
        for (int k = 0;
             (k < polishSteps || (k < T.polishMostSteps && e < T.newtonConverging * ePrev)) &&
             e > S.polishDefect;
             ++k) {
            ePrev = e;
            if (cancelled()) return Phase::Cancelled;
            const auto tb = Clock::now();
            const LinearizedProblem p = polishLp(w);
            IterationReport rep;
            rep.radius = 0.0;
            LinearizedSolution sol = runLp(p, IlpPhase::Polish, rep, since(tb));
            if (sol.lp.status == LpStatus::Cancelled || cancelled()) return Phase::Cancelled;
            if (!sol.lp.ok()) {
                report(rep);
                break;
            }
            Iterate cand{sol.X, sol.u, w.m};
            const double ec = ws.defect(cand);
            keepCandidate(cand, rep);
            rep.loadMass = cand.m;
            rep.defect = ec;
            rep.slack = sol.slack;
            rep.endError = sol.e.size() ? sol.e.maxCoeff() : 0.0;
            rep.stateChange = (cand.X - w.X).cwiseAbs().maxCoeff();
            // A Newton step halves the defect at least; one that does not (the LP could only
            // trade the defect for a clearance violation: its slacks took it) ends this
            // back-off.
            rep.accepted = ec < T.newtonKeep * e;
            if (rep.accepted) w = cand, e = ec;
            rep.acceptedLoad = w.m;
            report(rep);
            if (!rep.accepted) break;
        }
        return Phase::Continue;
    }

    /// The polish: minimum-norm Newton steps at m_L fixed a hair below, until the defect is
    /// ~1e-10. Also run when the cap was hit, so that the best consistent result is as good as
    /// it can be.
    Phase polish() {
        if (!(zDefect < S.stopDefect || converged)) return Phase::Continue;
        const int polishSteps = zDefect < S.stopDefect ? T.polishSteps : T.polishStepsAfterCap;
        const Iterate start = z;
        bool polished = false;
        // (with clearance rows, larger back-offs follow: IlpTunables::clearanceBackoffs)
        std::vector<double> backoffs = T.polishBackoffs;
        if (ws.hasClearanceRows())
            backoffs.insert(backoffs.end(), T.clearanceBackoffs.begin(), T.clearanceBackoffs.end());
        for (double backoff : backoffs) {
            Iterate w = start;
            w.m = start.m * (1.0 - backoff);
            double e = ws.defect(w);
            if (newtonSteps(w, e, polishSteps) == Phase::Cancelled) return Phase::Cancelled;
            if (e <= S.polishDefect || (e <= T.consistentDefect && backoff == backoffs.back())) {
                // converged: the polished iterate is the answer; otherwise keep the better one
                // (by the merit: heavier, unless it is closer to an obstacle)
                const double wMerit = ws.merit(w);
                if (converged || !haveBest || wMerit > bestMerit)
                    best = w, bestMerit = wMerit, haveBest = true;
                polished = e <= T.consistentDefect;
                if (e <= S.polishDefect) break;
            }
        }
        if (!(converged && polished)) return Phase::Continue;
        res.history.push_back(best.m);
        std::optional<ScopedPhase> judging;
        judging.emplace(ProfilePhase::Optimality);
        multipliersAboutBest();
        if (S.refine == RefineMethod::Ipopt && refine() == Phase::Cancelled) {
            finishWith(IlpStatus::Cancelled, ws.toTrajectory(best), ResultSource::Ilp,
                       "cancelled during the refinement; the ILP's optimum");
            return Phase::Done;
        }
        judgeOptimality();
        judging.reset();
        finishWith(IlpStatus::Converged, ws.toTrajectory(best), ResultSource::Ilp,
                   // the defect itself is the result's check (SolutionChecks::defect), of
                   // every joint: printed once, there
                   std::string("m_L and the trajectory stopped changing; its ") +
                       transcriptionName(ws.tr.kind()) + " defect polished (see the checks)" +
                       (res.optimality.refined ? "; refined to a KKT point" : ""));
        return Phase::Done;
    }

    /// The last step (solver.refine = ipopt): Ipopt from the polished optimum. Its point
    /// replaces the ILP's if Ipopt converged, the point is as consistent as a polished one,
    /// every family holds at the nodes and the stated objective did not fall.
    Phase refine() {
        OptimalityReport& o = res.optimality;
        const TranscribedNlp nlp(ws, best);
        o.loadBeforeRefine = best.m;
        o.objectiveBeforeRefine = nlp.objective(nlp.point(best).data());
        const Refinement rf = refineWithIpopt(nlp, best, lpMultipliers_, S, cancel_);
        o.refineStatus = rf.status;
        o.refineIterations = rf.iterations;
        o.refineSeconds = rf.seconds;
        IterationReport rep;
        rep.index = res.lpSolves + 1;
        rep.phase = IlpPhase::Refine;
        rep.lpMethod = "ipopt";
        rep.lpIterations = rf.iterations;
        rep.lpSeconds = rf.seconds;
        rep.lpRows = nlp.constraints(), rep.lpCols = nlp.variables();
        rep.lpNonZeros = nlp.jacobianRows().size();
        rep.lpStatus = rf.converged ? LpStatus::Optimal : LpStatus::Failed;
        rep.lpObjective = rf.objectiveEnd;
        rep.acceptedLoad = best.m;
        if (cancelled()) {
            report(rep);
            return Phase::Cancelled;
        }
        const std::string why = refinementRejection(rf, nlp);
        rep.accepted = why.empty();
        if (rf.z.X.size()) {
            keepCandidate(rf.z, rep);
            rep.loadMass = rf.z.m;
            rep.defect = ws.defect(rf.z);
            rep.stateChange = (rf.z.X - best.X).cwiseAbs().maxCoeff();
            rep.loadChange = std::fabs(rf.z.m - best.m);
        }
        if (rep.accepted) {
            best = rf.z, bestMerit = ws.merit(best);
            o.refined = true;
            o.x = nlp.point(best);
            o.lambda = rf.lambda;
            o.multipliers = "the refinement's (Ipopt's at its end point)";
            res.history.push_back(best.m);
        } else {
            o.note = "the refinement's point was not taken: " + why;
        }
        rep.acceptedLoad = best.m;
        report(rep);
        return Phase::Continue;
    }

    /// Why a refinement's point cannot replace the ILP's ("" if it can).
    std::string refinementRejection(const Refinement& rf, const TranscribedNlp& nlp) const {
        if (!rf.converged) return "Ipopt ended with " + rf.status;
        if (!rf.z.X.size()) return "Ipopt returned no point";
        const double e = ws.defect(rf.z);
        if (!(e <= T.consistentDefect))
            return "its " + std::string(transcriptionName(ws.tr.kind())) + " defect is " +
                   numberText(e, 3);
        const double before = nlp.objective(nlp.point(best).data());
        const double after = nlp.objective(nlp.point(rf.z).data());
        if (after < before - 1e-9 * std::max(1.0, std::fabs(before)))
            return "its objective " + numberText(after, 10) + " kg is below the ILP's " +
                   numberText(before, 10) + " kg";
        const auto checks = checkFamilies(ws.families, ws.toTrajectory(rf.z),
                                          {false, NodeRates::Exact, 20, nullptr});
        for (const auto& c : checks)
            if (!c.passed)
                return c.family + " violated by " + numberText(c.atNodes, 3) + " " + c.unit +
                       (c.where.empty() ? "" : " (" + c.where + ")");
        return {};
    }

    /// The multipliers of the LP about the polished optimum within the last trust radius
    /// (Clp: a vertex's exact duals), in the NLP's rows and columns (the LP without slacks has
    /// the NLP's rows and columns, ilp/TranscribedNlp.h): the ILP's own KKT residual, and
    /// the refinement's warm start.
    void multipliersAboutBest() {
        const LinearizedProblem p = ws.linearize(best, std::max(r, S.minRadius), false, true);
        const LinearizedSolution sol =
            solveSparseForm(p, ilpLpOptions(S, LpMethod::InteriorPoint, true));
        lpStatus_ = sol.lp.status;
        if (!sol.lp.ok()) return;
        lpMultipliers_.rows = sol.lp.rowDuals;
        lpMultipliers_.columns = sol.lp.reducedCosts;
        lpStepEndsOnBox_ = (sol.X - best.X).cwiseAbs().maxCoeff() > 1e-9;
    }

    /// The result's KKT residual (ilp/Optimality.h): with the refinement's multipliers, or
    /// else with those of the LP about the result within the last trust radius.
    void judgeOptimality() {
        OptimalityReport& o = res.optimality;
        const TranscribedNlp nlp(ws, best);
        const std::vector<double> x = nlp.point(best);
        if (!o.refined) {
            if (lpMultipliers_.rows.size() != size_t(nlp.constraints())) {
                o.note += std::string(o.note.empty() ? "" : "; ") +
                          "no multipliers: the LP about the result is " + lpStatusName(lpStatus_);
                return;
            }
            o.lambda = lpMultipliers_.rows;
            o.x = x;
            o.multipliers = "the LP's about the result (trust radius " + numberText(r, 3) + ")";
            o.trustRegionActive = lpStepEndsOnBox_;
        }
        const TranscribedNlp::Evaluation ev = nlp.evaluate(x.data());
        o.kkt = kktResidual(nlp, x.data(), ev, o.lambda);
        o.tolerance = T.kktTolerance;
        o.certified = o.kkt.residual() <= T.kktTolerance;
        o.objective = nlp.objective(x.data());
        o.endErrorCost = 0.0;
        for (int k = 0; k < ws.nx; ++k)
            o.endErrorCost -=
                nlp.cost()[size_t(nlp.layout().e0 + k)] * x[size_t(nlp.layout().e0 + k)];
        o.smoothing = best.m - o.objective - o.endErrorCost;
        o.computed = true;
    }

    /// No convergence: the best consistent trajectory, and why.
    void finishUnconverged() {
        if (!res.initialCapacity.feasible && !haveBest) {
            finishWith(IlpStatus::Infeasible, t0, ResultSource::InitialTrajectory,
                       initialNote + "and the ILP found no feasible trajectory");
            return;
        }
        std::string why =
            converged
                ? "the polish did not reach a consistent trajectory"
                : (res.lpSolves >= S.maxIterations
                       ? "no convergence within " + std::to_string(S.maxIterations) + " LP solves"
                       : "the trust radius collapsed (r = " + numberText(r, 5) + ")");
        finishWith(IlpStatus::NotConverged, bestTrajectory(), bestSource(),
                   why + "; returning the best dynamically consistent trajectory (" +
                       resultSourceName(bestSource()) + ")");
    }

    const Scenario& sc_;
    const SolverSettings& S;
    const IlpTunables& T;
    const IlpProgress& progress_;
    const std::atomic<bool>* cancel_;
    const Clock::time_point tStart = Clock::now();
    IlpResult res;
    IlpWorkspace ws;
    LpWarmStarts warm;
    Trajectory t0;
    std::string initialNote;
    Iterate z;      ///< the current iterate
    double r = 0.0; ///< the trust radius
    double zDefect = 0.0, zMerit = 0.0;
    bool fell = false, converged = false;
    const Trajectory* warm_;    ///< the start instead of the initial trajectory (null: none)
    double warmLoad_;           ///< its m_L (NaN: its own)
    Multipliers lpMultipliers_; ///< of the LP about the polished optimum (multipliersAboutBest)
    LpStatus lpStatus_ = LpStatus::Failed;
    bool lpStepEndsOnBox_ = false;
    Iterate best; ///< best dynamically consistent iterate so far (by the merit)
    double bestMerit = -kInf;
    bool haveBest = false;
};
} // namespace

IlpResult IlpSolver::solve(const IlpProgress& progress, const std::atomic<bool>* cancel) {
    return IlpRun(sc_, progress, cancel, warm_ ? &*warm_ : nullptr, warmLoad_).run();
}

} // namespace maxload
