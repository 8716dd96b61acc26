#include "lp/LpPolicy.h"

#include <algorithm>

namespace maxload {

const char* lpMethodName(LpMethod m) {
    switch (m) {
    case LpMethod::InteriorPoint:
        return "interior point";
    case LpMethod::Clp:
        return "clp";
    case LpMethod::Simplex:
        return "simplex";
    }
    return "?";
}

int certificateFailures(const std::vector<LpAttempt>& attempts) {
    return static_cast<int>(std::count_if(attempts.begin(), attempts.end(), [](const auto& a) {
        return a.status == LpStatus::Uncertified;
    }));
}

LpOptions ilpLpOptions(const SolverSettings& settings, LpMethod method, bool tight) {
    LpOptions o;
    o.method = method;
    o.tight = tight;
    o.timeLimitSeconds = settings.lpTimeLimit;
    return o;
}

namespace {

/// The answer is final: optimal and certified, or cancelled.
bool settled(const LinearizedSolution& s) {
    return s.lp.ok() || s.lp.status == LpStatus::Cancelled;
}

/// An answer a simplex fallback cannot improve: Clp proved the LP infeasible or unbounded.
bool proved(const LinearizedSolution& s) {
    return s.lp.status == LpStatus::Infeasible || s.lp.status == LpStatus::Unbounded;
}

/// Whether a family's rows carry their own elastic slacks (the clearance rows).
bool hasElasticRows(const LinearizedProblem& p) {
    return std::any_of(p.nodeRows.begin(), p.nodeRows.end(),
                       [](const LinearizedProblem::NodeRow& r) { return r.elastic > 0; });
}

class Chain {
public:
    Chain(const SolverSettings& settings, bool tight, const std::atomic<bool>* cancel,
          LpWarmStarts* warm)
        : settings_(settings), tight_(tight), cancel_(cancel), warm_(warm) {}

    /// Solve `p` by `method`; the LP carries the elastic slacks iff p.elasticWeight > 0.
    const LinearizedSolution& attempt(const LinearizedProblem& p, LpMethod method, const char* name,
                                      const LpSolution* crossoverFrom = nullptr) {
        LpOptions o = options(method);
        o.crossoverFrom = crossoverFrom;
        const bool slacks = p.elasticWeight > 0;
        if (warm_ && method == LpMethod::Clp) o.startBasis = warm_->basis(tight_, slacks);
        if (warm_ && method == LpMethod::InteriorPoint)
            o.interiorPointCache = warm_->interiorPoint();
        LinearizedSolution s = settings_.lp == LpForm::Condensed ? solveCondensedForm(p, o, cancel_)
                                                                 : solveSparseForm(p, o, cancel_);
        if (warm_ && !s.lp.basis.empty()) warm_->keep(tight_, slacks, std::move(s.lp.basis));
        out_.attempts.push_back({method, slacks, s.lp.status, s.lp.seconds, s.lp.certificate,
                                 s.lp.ok() ? std::string() : s.lp.message});
        seconds_ += s.lp.seconds;
        build_ += s.buildSeconds;
        if (!out_.solution.lp.message.empty() && s.lp.message.empty() && !s.lp.ok())
            s.lp.message = out_.solution.lp.message; // keep the first failure's reason
        out_.solution = std::move(s);
        out_.method = name;
        return out_.solution;
    }
    LpOptions options(LpMethod method) const { return ilpLpOptions(settings_, method, tight_); }
    LpOutcome finish() {
        out_.solution.lp.seconds = seconds_;
        out_.solution.buildSeconds = build_;
        return std::move(out_);
    }

private:
    const SolverSettings& settings_;
    bool tight_;
    const std::atomic<bool>* cancel_;
    LpWarmStarts* warm_;
    LpOutcome out_;
    double seconds_ = 0.0, build_ = 0.0;
};

/// The sparse form's default: the interior point WITHOUT the elastic slacks (they are a
/// safeguard for LPs infeasible as linearized, and their 1e4 cost against m_L's 1 costs the
/// interior point its accuracy: m_L off by 1e-4 relative with them, 2e-9 without). Should it
/// fail or its certificate not pass, Clp solves the LP with the slacks, so the ILP behaves as
/// with a simplex alone; lp_solve is the last resort if Clp fails numerically.
void interiorPointFirst(Chain& chain, const LinearizedProblem& p, bool tight) {
    // A polish LP with elastic rows (the clearance rows) keeps the dynamics' slacks too: at its
    // fixed m_L the linearized rows need not all hold together (the crate scene's polish LPs
    // stalled at a primal residual of 1e-3 to 4e-2 without them, and Clp answered), and with
    // m_L fixed their cost does not cost the load its accuracy as it does in the ascent.
    if (tight && p.elasticWeight > 0 && hasElasticRows(p) &&
        settled(chain.attempt(p, LpMethod::InteriorPoint, "interior point (slacks)")))
        return;
    LinearizedProblem q = p;
    q.elasticWeight = 0.0;
    const LinearizedSolution& s = chain.attempt(q, LpMethod::InteriorPoint, "interior point");
    if (settled(s)) return;
    // An uncertified answer is primal feasible (its residual passed): the LP needs no slacks,
    // and Clp solves it as the interior point did, with fewer columns.
    if (s.lp.status == LpStatus::Uncertified &&
        s.lp.certificate.primalResidual <=
            chain.options(LpMethod::Clp).certificatePrimalTolerance) {
        // A polish step is small, so the interior point's answer lies near the optimum and
        // identifies most of its basis: Clp crosses over from it (ClpModel.cpp crossOver; the
        // previous polish LP's basis was a start anywhere from 42 to 28,800 pivots). An ascent
        // answer that fails its certificate is further off (its gap), and the basis it
        // identifies was no better a start than the last ascent LP's (LpWarmStarts) or none.
        const LpSolution answer = tight ? s.lp : LpSolution{}; // (attempt() replaces s)
        const LinearizedSolution& c =
            chain.attempt(q, LpMethod::Clp, "clp (fallback)", tight ? &answer : nullptr);
        if (settled(c)) return;
    }
    const LinearizedSolution& c = chain.attempt(p, LpMethod::Clp, "clp (fallback)");
    if (settled(c) || proved(c)) return;
    chain.attempt(p, LpMethod::Simplex, "simplex (fallback)");
}
} // namespace

LpOutcome solveIlpLp(const SolverSettings& settings, const LinearizedProblem& p, bool tight,
                     const std::atomic<bool>* cancel, LpWarmStarts* warm) {
    Chain chain(settings, tight, cancel, warm);
    if (settings.lp == LpForm::Condensed) // the paper's form: lp_solve's simplex only
        chain.attempt(p, LpMethod::Simplex, "simplex");
    else if (settings.lpMethod == LpMethod::InteriorPoint)
        interiorPointFirst(chain, p, tight);
    else
        chain.attempt(p, settings.lpMethod, lpMethodName(settings.lpMethod));
    return chain.finish();
}

} // namespace maxload
