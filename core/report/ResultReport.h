#pragma once
// One result, stated once for every output: ResultReport is built from a scenario and its ILP
// result in core, and each writer renders it (the CLI's text, the app's summary panel, the JSON
// summary); the CSV writer renders its trajectory. A statement or a figure is therefore worded
// and computed in one place, so the CLI and the app cannot disagree on what a result says.

#include "ilp/IlpSolver.h"
#include "sensitivity/Sensitivity.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace maxload {

/// How a renderer may colour a statement.
enum class ReportTone {
    Plain,
    Good,    ///< a verdict that holds (e.g. "executable")
    Bad,     ///< a verdict that fails, or a constraint the result violates
    Warning, ///< information the user must not miss (near a singularity)
};

struct ReportLine {
    std::string text;
    ReportTone tone = ReportTone::Plain;
    std::string help = {}; ///< what this statement means, where it is one of several (a badge)
};

/// A titled group of statements, e.g. "checks" with one line per check. Untitled: free-standing
/// lines (the m_L headline). `list`: the lines are items (the infeasible constraint groups).
struct ReportSection {
    std::string title;
    std::vector<ReportLine> lines;
    bool topLevel = false; ///< the outline's first level ("initial trajectory", "result")
    bool list = false;
    bool badges = false; ///< short verdicts, one per line, each with its tone (the "verdict" line)
    /// What the section's checks measure and how to read them (the app's tooltip on its title);
    /// not part of the printed summary.
    std::string help = {};
};

struct ResultReport {
    std::string scene;                   ///< the scenario's name
    std::string setup;                   ///< m, T, transcription, reserve, LP form (scenarioSetup)
    std::vector<ReportSection> sections; ///< the summary, in reading order
    nlohmann::ordered_json json;         ///< the figures: the JSON summary (docs/cli.md)
};

/// The report of a finished solve (converged or not, cancelled included).
ResultReport makeResultReport(const Scenario& sc, const IlpResult& r);

/// maxload-cli solve --explain: why the result is what it is, so far each motor's utilization
/// (checks/Utilization.h) and the constraints the optimum holds with equality, node by node
/// (checks/ActiveSet.h), of the result; list sections.
/// With `sens`: first the optimality and the sensitivities (sensitivity/Sensitivity.h).
ResultReport makeExplanationReport(const Scenario& sc, const IlpResult& r,
                                   const SensitivityReport* sens = nullptr);
/// The JSON "sensitivity" (docs/cli.md): null where not computed (with "why"), else one object
/// per parameter: its path and JSON pointer in `doc`, value, unit, kind, derivative.
nlohmann::ordered_json sensitivityJson(const Json& doc, const SensitivityReport& s);

/// Solve > Step: what LP `it` of the ILP did and why, in the method's words with the paper's
/// equation numbers (docs/method.md, "One ILP iteration"): what it was linearized about (the
/// trajectory accepted after `previous`, or the initial one), the LP's objective, rows and
/// size, the backend, the candidate's load, its true defect and the verdict on it, the trust
/// radius. A section of one line per statement.
ReportSection iterationExplanation(const Scenario& sc, const IterationReport& it,
                                   const IterationReport* previous);

/// What a scene says before any solve, in milliseconds (the app shows it as the scene is
/// edited): its initial trajectory's fixed-path capacity and limiting joint, or why it cannot be
/// built, and the singularities on it. Scenes of more than kPreviewPoints intervals are only
/// announced (their initial trajectory takes longer than an edit should wait).
ResultReport makePreviewReport(const Scenario& sc);
/// The same from an initial trajectory already built (or the reason it could not be).
ResultReport makePreviewReport(const Scenario& sc, const InitialOutcome& initial);
constexpr int kPreviewPoints = 2000;

/// "m = 50 intervals, T = 2.4 s, transcription: trapezoidal, torque reserve 5 %, LP form:
/// sparse": the set-up line both faces print above a run.
std::string scenarioSetup(const Scenario& sc);

/// The summary as plain text, as maxload-cli prints it: a top-level section starts a line with
/// "title: ", the others are indented by two, a section's further lines by ten, list items
/// under their title as "    - item", badges on one line separated by "; ".
std::string reportText(const ResultReport& report);

} // namespace maxload
