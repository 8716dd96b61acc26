#pragma once
// The fallback policy: which LP solvers answer one LP of the ILP, in which order, and what
// counts as an answer. It is the one place that knows the three backends' roles:
//  - the interior point (InteriorPoint.cpp), the main solver of the sparse form: O(m) per LP;
//    its "optimal" counts only with a passed certificate (LpCertificate);
//  - Clp's dual simplex (ClpModel.cpp), the fallback and the infeasibility certifier, and the
//    whole ILP's solver with solver.lp_method = "clp";
//  - lp_solve's simplex (LpSolveModel.cpp): the paper's condensed form, solver.lp_method =
//    "simplex", and the last resort should Clp fail numerically.

#include "lp/LinearizedProblem.h"
#include "model/Scenario.h"

#include <atomic>
#include <string>
#include <vector>

namespace maxload {

/// One solve of one LP by one backend.
struct LpAttempt {
    LpMethod method = LpMethod::InteriorPoint;
    bool slacks = false; ///< the elastic slacks on the linearized steps were in the LP
    LpStatus status = LpStatus::Failed;
    double seconds = 0.0;
    LpCertificate certificate;
    std::string message; ///< the backend's reason where it gave no optimum
};

struct LpOutcome {
    LinearizedSolution solution; ///< the answer used (seconds: all attempts)
    std::vector<LpAttempt> attempts;
    /// "interior point", "interior point (slacks)", "clp", "clp (fallback)", "simplex",
    /// "simplex (fallback)"
    std::string method;
    bool fellBack() const { return attempts.size() > 1; }
};

/// Clp's optimal bases of a run's previous LPs, one per kind (ascent or polish, with or without
/// the elastic slacks), so that Clp starts the next LP of that kind from one: the ILP's LPs
/// differ from one iteration to the next in their data, rarely in their shape (a basis of
/// another shape is not used). One per run, like the ILP's workspace.
class LpWarmStarts {
public:
    const std::vector<unsigned char>* basis(bool tight, bool slacks) const {
        const auto& b = bases_[index(tight, slacks)];
        return b.empty() ? nullptr : &b;
    }
    void keep(bool tight, bool slacks, std::vector<unsigned char> basis) {
        bases_[index(tight, slacks)] = std::move(basis);
    }
    /// The interior point's orderings and symbolic factorizations, by pattern.
    const std::shared_ptr<InteriorPointCache>& interiorPoint() const { return interiorPoint_; }

private:
    std::shared_ptr<InteriorPointCache> interiorPoint_ = newInteriorPointCache();
    static int index(bool tight, bool slacks) { return (tight ? 2 : 0) + (slacks ? 1 : 0); }
    std::vector<unsigned char> bases_[4];
};

/// Attempts whose solver said optimal and whose certificate failed (status Uncertified).
int certificateFailures(const std::vector<LpAttempt>& attempts);

/// The backend's name as the reports print it ("interior point", "clp", "simplex").
const char* lpMethodName(LpMethod m);

/// Solve one LP of the ILP by the scenario's LP form and method, falling back as above.
/// `tight`: a polish LP (tight tolerances). `warm` (may be null): Clp starts from the basis of
/// the previous LP of the kind and keeps its own there.
LpOutcome solveIlpLp(const SolverSettings& settings, const LinearizedProblem& p, bool tight,
                     const std::atomic<bool>* cancel, LpWarmStarts* warm = nullptr);

/// The LP options of one ILP LP for a backend (tolerances, time limit, method).
LpOptions ilpLpOptions(const SolverSettings& settings, LpMethod method, bool tight);

} // namespace maxload
