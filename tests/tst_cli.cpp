// maxload-cli as a user runs it: the paper scene solves, and its CSV is checked column by
// column against the problem it claims to solve (torque windows, end state, Euler steps);
// bad input exits 2 naming the field; infeasible or capped runs exit 3 and still write results.

#include "CoreTest.h"
#include "Process.h"
#include "TestSupport.h"

#include "dynamics/Dynamics.h"
#include "scene/Expression.h"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <sys/stat.h>

using namespace maxload::test;
using JsonObject = nlohmann::json; // keys sorted, as a reader compares them

namespace {
using Args = std::vector<std::string>;
struct Run {
    int exitCode = -1; ///< -1: a signal or the timeout ended it
    std::string out, err;
};
Run runCli(const Args& args, double timeoutSeconds = 300) {
    Args argv{MAXLOAD_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv);
    const bool ended = p.wait(timeoutSeconds);
    return {ended && p.normalExit() ? p.exitCode() : -1, p.out(), p.err()};
}
Args operator+(Args a, const Args& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
std::string readText(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}
bool exists(const std::string& path) {
    return std::filesystem::exists(path);
}
/// The JSON file, or null if it is missing or unreadable.
JsonObject readJson(const std::string& path) {
    return JsonObject::parse(readText(path), nullptr, false, false);
}
std::string paperScene() {
    return scenePath("puma_tracked.json");
}

std::vector<std::string> split(const std::string& text, char sep, bool skipEmpty) {
    std::vector<std::string> parts;
    std::string cur;
    std::istringstream in(text);
    while (std::getline(in, cur, sep))
        if (!(skipEmpty && cur.empty())) parts.push_back(cur);
    if (!text.empty() && text.back() == sep && !skipEmpty) parts.push_back("");
    return parts;
}

struct Csv {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    int col(const std::string& name) const {
        const auto it = std::find(header.begin(), header.end(), name);
        return it == header.end() ? -1 : static_cast<int>(it - header.begin());
    }
    double at(size_t row, const std::string& name) const {
        return std::strtod(text(row, name).c_str(), nullptr);
    }
    std::string text(size_t row, const std::string& name) const {
        const auto k = static_cast<size_t>(col(name));
        return k < rows[row].size() ? rows[row][k] : std::string();
    }
};
Csv readCsv(const std::string& path) {
    Csv c;
    const std::vector<std::string> lines = split(readText(path), '\n', true);
    if (lines.empty()) return c;
    c.header = split(lines.front(), ',', false);
    for (size_t i = 1; i < lines.size(); ++i) c.rows.push_back(split(lines[i], ',', false));
    return c;
}
} // namespace

MAXLOAD_TEST(help) {
    const Run r = runCli({"--help"});
    COMPARE(r.exitCode, 0);
    VERIFY(contains(r.out, "--set KEY=VALUE"));
    VERIFY(contains(r.out, "--lp condensed|sparse"));
}

// Each command's --help prints that command's usage and every one of its options, and none of
// the other commands' (not the general help); exit 0, before anything is checked.
namespace {
struct CommandHelpRow {
    Args args;
    Args own;    ///< the usage line and every option of the command
    Args others; ///< options of the other commands only
};
std::vector<Named<CommandHelpRow>> commandHelpRows() {
    const Args solveOwn{"Usage: maxload-cli solve SCENE [options]",
                        "--points M",
                        "--duration T",
                        "--start X,Y,Z",
                        "--goal X,Y,Z",
                        "--set KEY=VALUE",
                        "--lp condensed|sparse",
                        "--max-iterations N",
                        "--csv FILE",
                        "--json FILE",
                        "-q, --quiet",
                        "-v, --verbose",
                        "--check-lps",
                        "-h, --help",
                        "4 converged, but"};
    const Args sweepOwn{"Usage: maxload-cli sweep SCENE --param PATH --from A --to B --steps N",
                        "--param PATH",
                        "--from A",
                        "--to B",
                        "--steps N",
                        "--jobs N",
                        "--set KEY=VALUE",
                        "--csv FILE",
                        "-q, --quiet",
                        "-h, --help"};
    const Args benchOwn{"Usage: maxload-cli bench SCENE",
                        "--points LIST",
                        "--condensed LIST|none",
                        "--condensed-iterations N",
                        "--sweep-steps N",
                        "--jobs LIST",
                        "--json FILE",
                        "--lp-backends LIST|none",
                        "-h, --help"};
    const Args importOwn{"Usage: maxload-cli import-urdf FILE.urdf -o SCENE.json",
                         "-o, --output FILE",
                         "--scene FILE",
                         "--base-link LINK",
                         "--tool-link LINK",
                         "--tool-point X,Y,Z",
                         "--lock JOINT=VALUE",
                         "--motor JOINT=K1,K2",
                         "-h, --help"};
    const Args solveOnly{"--check-lps", "--verbose", "--max-iterations", "--duration"};
    const Args sweepOnly{"--param", "--from", "--steps"};
    const Args benchOnly{"--points 50,100", "--lp-backends", "--sweep-steps", "--condensed"};
    const Args importOnly{"--tool-link", "--lock JOINT", "--base-link"};
    std::vector<Named<CommandHelpRow>> rows;
    for (const char* h : {"--help", "-h"}) {
        rows.push_back(
            {argf("solve %1", h), {{"solve", h}, solveOwn, sweepOnly + benchOnly + importOnly}});
        rows.push_back(
            {argf("sweep %1", h), {{"sweep", h}, sweepOwn, solveOnly + benchOnly + importOnly}});
        rows.push_back(
            {argf("bench %1", h), {{"bench", h}, benchOwn, solveOnly + sweepOnly + importOnly}});
        rows.push_back({argf("import-urdf %1", h),
                        {{"import-urdf", h}, importOwn, solveOnly + sweepOnly + benchOnly}});
    }
    // after a scene and other options too, even a bad one: the help is all that is done
    rows.push_back({"solve SCENE --points 0 --help",
                    {{"solve", paperScene(), "--points", "0", "--help"}, solveOwn, sweepOnly}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(commandHelp, CommandHelpRow, (commandHelpRows())) {
    const Run r = runCli(row.args);
    COMPARE(r.exitCode, 0);
    COMPARE(r.err, std::string());
    VERIFY2(!contains(r.out, "the heaviest load a mobile manipulator can carry"), r.out);
    for (const auto& o : row.own) VERIFY2(contains(r.out, o), o + " missing in:\n" + r.out);
    for (const auto& o : row.others) VERIFY2(!contains(r.out, o), o + " in:\n" + r.out);
}

// Every sweep parameter that --help and sweep --help give as an example is a path of the
// bundled scene that a sweep accepts (at its own value, one point: it converges).
MAXLOAD_TEST(sweepExamplesInHelpAccepted) {
    std::set<std::string> paths;
    for (const Args& a : {Args{"--help"}, Args{"sweep", "--help"}}) {
        const Run r = runCli(a);
        COMPARE(r.exitCode, 0);
        const auto from = r.out.find("any numeric scene value:");
        VERIFY2(from != std::string::npos, r.out);
        const auto to = r.out.find("...", from);
        VERIFY2(to != std::string::npos, r.out);
        const std::string list = r.out.substr(from, to - from);
        const std::regex path("[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z0-9_]+)+");
        for (auto it = std::sregex_iterator(list.begin(), list.end(), path);
             it != std::sregex_iterator(); ++it)
            paths.insert(it->str());
    }
    VERIFY2(paths.size() >= 4, str(paths.size(), " examples"));
    const maxload::Json doc = maxload::readSceneFile(paperScene());
    for (const std::string& p : paths) {
        const std::string ptr = maxload::pointerOfPath(doc, p);
        VERIFY2(!ptr.empty(), p + " is not in " + paperScene());
        const maxload::Json& v = doc.at(maxload::Json::json_pointer(ptr));
        const std::optional<double> value = v.is_string()
                                                ? maxload::evaluateExpression(v.get<std::string>())
                                                : std::optional<double>(v.get<double>());
        VERIFY2(value, p);
        const Run r = runCli({"sweep", paperScene(), "--param", p, "--from", str(*value), "--to",
                              str(*value), "--steps", "1", "--jobs", "1", "--quiet"});
        VERIFY2(r.exitCode == 0, argf("--param %1: exit %2: %3", p, r.exitCode, r.err));
        VERIFY2(contains(r.out, "sweep: 1 points"), r.out);
    }
}

// Both bundled scenes of the paper's task: the engineering defaults (trapezoidal, 5 % reserve,
// smoothed torques) and the paper's method (euler, no reserve, no smoothing).
namespace {
struct SceneSolvesRow {
    std::string file;
    bool trapezoidal;
    double reserve;
    bool executable;
    Args extra = {};
};
std::vector<Named<SceneSolvesRow>> sceneSolvesRows() {
    std::vector<Named<SceneSolvesRow>> rows;
    rows.push_back({"defaults (puma_tracked.json)", {"puma_tracked.json", true, 0.05, true}});
    rows.push_back({"paper's method (puma_tracked_paper.json)",
                    {"puma_tracked_paper.json", false, 0.0, false}});
    // the prescribed elbow on the quintic law: its CSV rows satisfy the rule as the free ones
    rows.push_back({"defaults, quintic law",
                    {"puma_tracked.json", true, 0.05, true, {"--set", "task.time_law=quintic"}}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(sceneSolves, SceneSolvesRow, (sceneSolvesRows())) {
    TemporaryDir dir;
    const std::string csv = dir.filePath("out.csv"), json = dir.filePath("out.json");
    const Run r =
        runCli(Args{"solve", scenePath(row.file), "--json", json, "--csv", csv} + row.extra);
    VERIFY2(r.exitCode == 0, r.out + r.err);
    VERIFY(contains(r.out, "result: converged"));
    VERIFY(std::regex_search(r.out, std::regex("m_L = 3\\.\\d+ kg")));

    // JSON summary
    const JsonObject j = readJson(json);
    VERIFY(j.is_object());
    for (const char* key :
         {"m_load_initial", "m_load", "converged", "iterations", "history",
          "limiting_joint_initial", "max_torque_violation_fine", "defect", "transcription",
          "torque_reserve", "torque_reversals", "tracking", "rk4_tip_error", "solve_seconds"})
        VERIFY2(j.contains(key), key);
    VERIFY(j["converged"].get<bool>());
    COMPARE(j.value("lp_fallbacks", -1), 0); // every LP answered by the interior point
    COMPARE(j["transcription"].get<std::string>(),
            std::string(row.trapezoidal ? "trapezoidal" : "euler"));
    COMPARE(j["torque_reserve"].get<double>(), row.reserve);
    COMPARE(j["limiting_joint_initial"].get<std::string>(), std::string("theta1"));
    const double mL = j["m_load"].get<double>();
    VERIFY(mL > 1.4 * j["m_load_initial"].get<double>());
    VERIFY(j["history"].size() >= 2);
    COMPARE(j["history"].back().get<double>(), mL);
    VERIFY(j["defect"].get<double>() <= 1e-10);
    VERIFY(contains(r.out, std::to_string(mL)));
    const JsonObject tr = j["tracking"];
    for (const char* key : {"executable", "max_deviation", "final_error", "saturated_fraction",
                            "saturated_fraction_per_joint"})
        VERIFY2(tr.contains(key), key);
    COMPARE(tr["executable"].get<bool>(), row.executable);
    if (row.executable) {
        VERIFY(tr["max_deviation"].get<double>() <= 5e-3);
        VERIFY(tr["final_error"].get<double>() <= 2e-3);
        VERIFY(j["torque_reversals"].get<int>() <= 4);
    } else {
        VERIFY(tr["max_deviation"].get<double>() > 5e-2);
    }
    const JsonObject perJoint = tr["saturated_fraction_per_joint"];
    Args keys;
    for (const auto& [k, v] : perJoint.items()) keys.push_back(k);
    COMPARE(keys, (Args{"theta0", "theta1", "x_b"}));

    // CSV, column by column
    const Csv c = readCsv(csv);
    const Args joints{"theta0", "theta1", "theta2", "x_b"};
    Args expect{"t"};
    for (const auto& n : joints)
        for (const char* column : {"q_", "qd_", "qdd_", "tau_", "tau_min_", "tau_max_"})
            expect.push_back(column + n);
    for (const char* column : {"x_e", "y_e", "z_e", "det_Ja", "min_clearance"})
        expect.push_back(column);
    COMPARE(c.header, expect);
    const size_t m = 50;
    COMPARE(c.rows.size(), m + 1);
    const double h = 2.4 / 50;
    double defect = 0.0, window = 0.0;
    for (size_t j = 0; j <= m; ++j) {
        COMPARE(c.rows[j].size(), expect.size());
        VERIFY(std::fabs(c.at(j, "t") - h * j) < 1e-12);
        for (const auto& n : joints) {
            if (j == m && !row.trapezoidal) {
                VERIFY(c.rows[j][c.col("qdd_" + n)].empty()); // no control at the last node
                VERIFY(c.rows[j][c.col("tau_" + n)].empty());
                continue;
            }
            // the CSV's window is the motor's; the plan keeps the row.reserve r K1 inside it (an
            // unlimited joint's window cells are empty)
            const bool limited = !c.text(j, "tau_min_" + n).empty();
            VERIFY(limited == !c.text(j, "tau_max_" + n).empty());
            const double tau = c.at(j, "tau_" + n), lo = c.at(j, "tau_min_" + n),
                         hi = c.at(j, "tau_max_" + n);
            const double margin = row.reserve * (hi - lo) / 2;
            if (limited)
                window = std::max(window, std::max(tau - (hi - margin), (lo + margin) - tau));
            if (j == m) continue;
            // the transcription's step, every joint
            auto step = [&](const std::string& y, const std::string& yd) {
                const double slope = row.trapezoidal ? 0.5 * (c.at(j, yd + n) + c.at(j + 1, yd + n))
                                                     : c.at(j, yd + n);
                return std::fabs(c.at(j + 1, y + n) - c.at(j, y + n) - h * slope);
            };
            defect = std::max({defect, step("q_", "qd_"), step("qd_", "qdd_")});
        }
    }
    VERIFY2(window <= 1e-9, argf("torque outside its window by %1", window));
    // the result's own rule, every joint, prescribed or free (the CSV has 17 digits)
    VERIFY2(defect <= 1e-9, argf("defect %1", defect));
    // theta2 has no window (the paper leaves its torque unlimited): its cells are empty
    COMPARE(c.text(0, "tau_min_theta2"), std::string());
    COMPARE(c.text(0, "tau_max_theta2"), std::string());
    // end state: the goal at rest (scene tolerances are 0), start at rest at the start point
    VERIFY(std::fabs(c.at(m, "x_e") - 1.30) < 1e-9 && std::fabs(c.at(m, "y_e") - 0.40) < 1e-9 &&
           std::fabs(c.at(m, "z_e") - 0.30) < 1e-9);
    VERIFY(std::fabs(c.at(0, "x_e") - 0.50) < 1e-12 && std::fabs(c.at(0, "y_e") - 0.20) < 1e-12);
    for (const auto& n : joints) {
        VERIFY(std::fabs(c.at(m, "qd_" + n)) <= 1e-9);
        COMPARE(c.at(0, "qd_" + n), 0.0);
    }
    VERIFY(std::fabs(c.at(m, "q_theta2") - (2 * std::numbers::pi / 5 - std::numbers::pi)) < 1e-12);
    VERIFY(std::fabs(c.at(m, "q_x_b") - 0.99098) < 1e-5);
}

namespace {
struct BadInputExitsTwoRow {
    Args args;
    std::string message;
};
std::vector<Named<BadInputExitsTwoRow>> badInputExitsTwoRows() {
    std::vector<Named<BadInputExitsTwoRow>> rows;
    rows.push_back(
        {"negative K1", {Args{"--set", "joints.theta1.motor.K1=-3"}, "/joints/1/motor/K1"}});
    rows.push_back({"T = 0", {Args{"--duration", "0"}, "/task/duration"}});
    rows.push_back({"T = 1e-300",
                    {Args{"--duration", "1e-300"},
                     "/task/duration: duration T of 1e-300 s is below the supported"}});
    rows.push_back({"m = 1", {Args{"--points", "1"}, "/task/points"}});
    rows.push_back({"m = 2^64 - 1",
                    {Args{"--points", "18446744073709551615"},
                     "/task/points: is out of range (got 18446744073709551615)"}});
    rows.push_back({"unreachable start", {Args{"--start", "0.5,0.2,3"}, "/task/start"}});
    rows.push_back({"bad vector", {Args{"--goal", "1,2"}, "--goal needs X,Y,Z"}});
    rows.push_back(
        {"unknown path", {Args{"--set", "joints.elbow.motor.K1=3"}, "no element named 'elbow'"}});
    // what is there instead: the joints' names, the keys of the level where the path stopped
    rows.push_back(
        {"unknown joint lists the joints",
         {Args{"--set", "joints.elbow.motor.K1=3"},
          "  error: /joints: --set joints.elbow.motor.K1: /joints has no element named "
          "'elbow'; the joints are theta0, theta1, theta2, x_b (or 0 to 3 by index)\n"}});
    rows.push_back({"unknown key lists the keys",
                    {Args{"--set", "task.end_tolerence.position=0.01"},
                     "  error: /task: --set task.end_tolerence.position: /task has no key "
                     "'end_tolerence'; its keys: start, goal, duration, points, time_law, "
                     "redundancy, branch, end_tolerance, limit_prescribed_torque, max_load, "
                     "torque_reserve\n"}});
    // the whole scene is "the scene", as docs/cli.md writes it (not the pointer "/")
    rows.push_back({"unknown top-level key",
                    {Args{"--set", "tsk.points=3"},
                     "  error: the scene: --set tsk.points: the scene has no key 'tsk'; its keys: "
                     "format_version, name, description, gravity, joints, tool, redundancy, task, "
                     "solver, checks\n"}});
    rows.push_back({"bad lp", {Args{"--lp", "dense"}, "--lp must be"}});
    rows.push_back({"unknown option", {Args{"--fast"}, "unknown option '--fast'"}});
    // output paths are checked before the solve: a bad one loses no computed result
    rows.push_back(
        {"--csv a directory",
         {Args{"--points", "400", "--csv", std::filesystem::temp_directory_path().string()},
          "is a directory, not a file"}});
    rows.push_back({"--json in a missing folder",
                    {Args{"--json", std::filesystem::temp_directory_path().string() +
                                        "/no-such-folder-maxload/r.json"},
                     "does not exist"}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(badInputExitsTwo, BadInputExitsTwoRow, (badInputExitsTwoRows())) {
    Stopwatch t;
    const Run r = runCli(Args{"solve", paperScene()} + row.args);
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, row.message), r.err);
    VERIFY(!contains(r.out, "LP  phase")); // refused before any LP
    VERIFY(t.seconds() < 5.0);
}

// Outputs go where the user names them, as a shell's `>` would put them: through a symbolic
// link to its target (the link stays a link), to a device or an open descriptor in place (a
// link to /dev/null or to this run's own standard output stays a link, the text reaches it),
// "-" as standard output (no file named "-"; the report then goes to standard error), and a
// regular file replaced with its permissions kept. The links are made in a temporary folder:
// a test must never risk replacing the machine's own /dev/stdout.
MAXLOAD_TEST(outputsWhereNamed) {
    namespace fs = std::filesystem;
    TemporaryDir dir;
    const std::string target = dir.filePath("target.json"), link = dir.filePath("link.json");
    std::ofstream(target) << "old";
    ::chmod(target.c_str(), 0640);
    fs::create_symlink("target.json", link);
    const std::string dangling = dir.filePath("dangling.csv");
    fs::create_symlink("made-by-the-run.csv", dangling);
    const std::string toNull = dir.filePath("null.csv"), toOut = dir.filePath("stdout.csv");
    fs::create_symlink("/dev/null", toNull);
    fs::create_symlink("/proc/self/fd/1", toOut);

    Run r = runCli({"solve", paperScene(), "--quiet", "--json", link, "--csv", dangling});
    VERIFY2(r.exitCode == 0, r.err);
    VERIFY2(fs::is_symlink(fs::symlink_status(link)), "the link was replaced by a file");
    VERIFY(readJson(target).contains("m_load"));
    COMPARE(fs::status(target).permissions() & fs::perms::mask,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    VERIFY(fs::is_symlink(fs::symlink_status(dangling)));
    VERIFY(contains(readText(dir.filePath("made-by-the-run.csv")), "t,q_theta0"));

    r = runCli({"solve", paperScene(), "--quiet", "--csv", toNull, "--json", toOut});
    VERIFY2(r.exitCode == 0, r.err);
    VERIFY(fs::is_symlink(fs::symlink_status(toNull)) && fs::is_symlink(fs::symlink_status(toOut)));
    const auto brace = r.out.find("\n{");
    VERIFY2(brace != std::string::npos, r.out); // the report, then the JSON on the same stream
    VERIFY(JsonObject::parse(r.out.substr(brace + 1), nullptr, false).contains("m_load"));

    const bool dashBefore = fs::exists("-");
    r = runCli({"solve", paperScene(), "--quiet", "--json", "-"});
    VERIFY2(r.exitCode == 0, r.err);
    VERIFY2(JsonObject::parse(r.out, nullptr, false).contains("m_load"), r.out);
    VERIFY(contains(r.err, "m_L = ")); // the report, for the person watching
    VERIFY(dashBefore || !fs::exists("-"));
    r = runCli({"solve", paperScene(), "--quiet", "--csv", "-", "--json", "-"});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "--csv and --json cannot both be standard output"), r.err);
}

// A name typed with a broken UTF-8 byte (one of the hostile-input checks): the solve's JSON is
// still written, the byte replaced by U+FFFD.
MAXLOAD_TEST(brokenUtf8NameStillWritesJson) {
    TemporaryDir dir;
    const std::string json = dir.filePath("u.json");
    // the shell's printf passes the byte as it is
    ChildProcess p({"/bin/sh", "-c",
                    "exec \"$0\" solve \"$1\" --json \"$2\" --quiet --set \"$(printf "
                    "'name=caf\\303')\"",
                    MAXLOAD_CLI, paperScene(), json});
    VERIFY(p.wait(120));
    COMPARE(p.exitCode(), 0);
    const std::string text = readText(json);
    VERIFY(contains(text, "\"scene\": \"caf\xef\xbf\xbd\"")); // U+FFFD
    VERIFY(JsonObject::parse(text)["converged"].get<bool>());
}

// "5." and "+0.2" are numbers as a user types them (a hostile-input check): not refused as "a
// string".
MAXLOAD_TEST(vectorArgumentsAsTyped) {
    const Run r = runCli({"solve", paperScene(), "--start", "0.5,+0.2,.30", "--goal", "1.3,0.4,0.3",
                          "--points", "20", "--quiet"});
    VERIFY2(r.exitCode == 0, r.out + r.err);
    const Run bad = runCli({"solve", paperScene(), "--start", "0.5,0.2x,0.3"});
    COMPARE(bad.exitCode, 2);
    VERIFY2(contains(bad.err, "--start: '0.2x' is not a finite number"), bad.err);
}

// A misspelled --set key is created and then ignored: the warning says which key was meant.
MAXLOAD_TEST(misspelledSetKeyWarns) {
    const Run r = runCli({"solve", paperScene(), "--set", "solver.polish_defct=1e-10",
                          "--max-iterations", "1", "--quiet"});
    COMPARE(r.exitCode, 3);
    VERIFY2(contains(r.err, "  warning: /solver/polish_defct: unknown key, ignored; did you mean "
                            "'polish_defect'?\n"),
            r.err);
}

// A converged run whose result violates a constraint family beyond its tolerance exits 4, not
// 0: the report says "constraints violated", the files are written. The scene: a bracket on the
// upper arm (a 1 mm sphere in theta1's frame) just where the load (a 1 cm sphere) passes at
// t = T/2 as the prescribed elbow opens. Their distance depends on theta2 alone, which the
// task prescribes, so no trajectory the LP can choose keeps it; the start and goal poses are
// 11 cm clear of it, so the task sets up and the ILP converges as without the bracket.
MAXLOAD_TEST(violatedConstraintsExitFour) {
    TemporaryDir dir;
    const std::string json = dir.filePath("v.json"), csv = dir.filePath("v.csv");
    // the tool in theta1's frame at theta2 = -121.5 degrees (beta half way, pi/4 to 2 pi/5)
    const double th = (std::numbers::pi / 4 + 2 * std::numbers::pi / 5) / 2 - std::numbers::pi;
    const std::string at = argf("[%1, 0, %2]", 0.5 * std::sin(th), 0.5 + 0.5 * std::cos(th));
    const std::string geometry = "geometry={\"clearance\": 0, \"load\": 0.01, \"links\": "
                                 "[{\"joint\": \"theta1\", \"radius\": 0.001, \"from\": " +
                                 at + ", \"to\": " + at + "}]}";
    const Run r =
        runCli({"solve", paperScene(), "--set", geometry, "--quiet", "--json", json, "--csv", csv});
    VERIFY2(r.exitCode == 4, argf("exit %1: %2%3", r.exitCode, r.out, r.err));
    VERIFY2(contains(r.out, "result: converged"), r.out);
    VERIFY2(std::regex_search(r.out, std::regex("verdict: converged; [^;]*; constraints violated; "
                                                "collides")),
            r.out);
    // half way: the bracket's place, a grid point or two off between the nodes
    VERIFY2(std::regex_search(r.out, std::regex("clearance [^\n]*; worst: load - link theta1 at "
                                                "t = 1\\.2[0-9]* s; VIOLATED at the nodes")),
            r.out);
    const JsonObject j = readJson(json);
    COMPARE(j["status"].get<std::string>(), std::string("converged"));
    bool clearanceFailed = false;
    for (const auto& c : j["constraints"])
        if (c["family"].get<std::string>().starts_with("clearance"))
            clearanceFailed = !c["passed"].get<bool>();
    VERIFY(clearanceFailed);
    VERIFY(exists(csv));

    // a sweep's point that converged so is counted as such: exit 4, the CSV says which
    const std::string sweepCsv = dir.filePath("sweep.csv");
    const Run s =
        runCli({"sweep", paperScene(), "--param", "task.duration", "--from", "2.4", "--to", "2.4",
                "--steps", "1", "--jobs", "1", "--set", geometry, "--quiet", "--csv", sweepCsv});
    VERIFY2(s.exitCode == 4, argf("exit %1: %2%3", s.exitCode, s.out, s.err));
    VERIFY2(contains(s.out, "; 0 not converged; 1 converged with a constraint violated"), s.out);
    const Csv c = readCsv(sweepCsv);
    VERIFY(c.col("constraints_met") >= 0 && c.rows.size() == 1);
    COMPARE(c.rows[0][static_cast<size_t>(c.col("constraints_met"))], std::string("false"));
}

MAXLOAD_TEST(elbowSwitchExitsThree) {
    TemporaryDir dir;
    const std::string json = dir.filePath("s.json"), csv = dir.filePath("s.csv");
    const Run r = runCli({"solve", paperScene(), "--set", "task.limit_prescribed_torque=true",
                          "--json", json, "--csv", csv});
    COMPARE(r.exitCode, 3);
    VERIFY(contains(r.out, "infeasible even at m_L = 0: theta2 needs"));
    const JsonObject j = readJson(json);
    VERIFY(j.is_object());
    COMPARE(j["status"].get<std::string>(), std::string("infeasible"));
    VERIFY(!j["converged"].get<bool>());
    VERIFY(exists(csv));
}

MAXLOAD_TEST(iterationCapExitsThree) {
    TemporaryDir dir;
    const std::string json = dir.filePath("c.json");
    const Run r =
        runCli({"solve", paperScene(), "--max-iterations", "2", "--json", json, "--quiet"});
    COMPARE(r.exitCode, 3);
    VERIFY(contains(r.out, "not converged"));
    const JsonObject j = readJson(json);
    VERIFY(j.is_object());
    COMPARE(j["status"].get<std::string>(), std::string("not converged"));
    VERIFY(j.contains("result_source"));
}

// Hostile input as a stranger's file or arguments bring it: exit 2 with the field's pointer
// within seconds, never a signal, a hang or an output file.
namespace {
struct HostileInputClearAndFastRow {
    std::string scene;
    Args args;
    std::string message;
};
std::vector<Named<HostileInputClearAndFastRow>> hostileInputClearAndFastRows() {
    std::vector<Named<HostileInputClearAndFastRow>> rows;
    const std::string d = paperScene(), o = scenePath("puma_tracked_obstacle.json");
    rows.push_back({"K1 = 1e-9",
                    {d, Args{"--set", "joints.theta1.motor.K1=1e-9"},
                     "/joints/1/motor/K1: must be within 0.001 to 1000000"}});
    rows.push_back({"K2 = 1e18",
                    {d, Args{"--set", "joints.theta1.motor.K2=1e18"},
                     "/joints/1/motor/K2: must be within 0 to 1000000"}});
    rows.push_back({"tool point at 1e+300",
                    {d, Args{"--set", "tool.point=[0,0,1e+300]"},
                     "/tool/point/2: must be within -1000 to 1000 m"}});
    rows.push_back({"capsule end at 1e300",
                    {o, Args{"--set", "geometry.links.1.to=[0,0,1e300]"},
                     "/geometry/links/1/to/2: must be within"}});
    rows.push_back({"solver setting 1e+300",
                    {d, Args{"--set", "solver.elastic_weight=1e+300"},
                     "/solver/elastic_weight: must be within"}});
    rows.push_back({"a directory as SCENE", {"<dir>", Args{}, "is a directory"}});
    rows.push_back({"/dev/zero", {"/dev/zero", Args{}, "not a regular file"}});
    rows.push_back({"/dev/urandom", {"/dev/urandom", Args{}, "not a regular file"}});
    rows.push_back({"a FIFO", {"<fifo>", Args{}, "not a regular file"}});
    rows.push_back({"100,000 deep", {"<deep>", Args{}, "nested deeper than 64 levels"}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(hostileInputClearAndFast, HostileInputClearAndFastRow,
                  (hostileInputClearAndFastRows())) {
    std::string scene = row.scene;
    TemporaryDir dir;
    if (scene == "<dir>") {
        scene = dir.path();
    } else if (scene == "<fifo>") {
        scene = dir.filePath("fifo.json");
        VERIFY(::mkfifo(scene.c_str(), 0600) == 0);
    } else if (scene == "<deep>") {
        scene = dir.filePath("deep.json");
        std::ofstream(scene) << "{\"format_version\": 1, \"joints\": [{\"body\": {\"inertia\": "
                             << std::string(100000, '[') << std::string(100000, ']') << "}}]}";
    }
    const std::string json = dir.filePath("r.json"), csv = dir.filePath("r.csv");
    Stopwatch t;
    const Run r = runCli(Args{"solve", scene, "--json", json, "--csv", csv} + row.args);
    VERIFY2(r.exitCode == 2, argf("exit %1: %2", r.exitCode, r.err));
    VERIFY2(contains(r.err, row.message), r.err);
    VERIFY2(t.seconds() < 5.0, str(t.seconds(), " s"));
    VERIFY(!exists(json) && !exists(csv)); // no half-written result
}

// Values in range but absurd for the task (T = 5000 s: 100 s per interval) give a result
// within seconds with nothing infinite or NaN in the summary, the JSON or the CSV; the
// open-loop RK4, which diverges, says so in words.
MAXLOAD_TEST(absurdTaskOutputsFinite) {
    TemporaryDir dir;
    const std::string json = dir.filePath("a.json"), csv = dir.filePath("a.csv");
    Stopwatch t;
    const Run r =
        runCli({"solve", paperScene(), "--duration", "5000", "--json", json, "--csv", csv});
    VERIFY2(r.exitCode == 0 || r.exitCode == 3, r.err);
    VERIFY2(t.seconds() < 20.0, str(t.seconds(), " s"));
    const std::regex nonFinite("\\b(-?inf|nan)\\b", std::regex::icase);
    VERIFY2(!std::regex_search(r.out, nonFinite), r.out);
    VERIFY(!std::regex_search(readText(json), std::regex("\\b(Infinity|NaN)\\b")));
    const Csv c = readCsv(csv);
    COMPARE(c.rows.size(), size_t(51));
    for (const auto& row : c.rows)
        for (size_t k = 0; k < c.header.size(); ++k) {
            const std::string v = k < row.size() ? row[k] : std::string();
            VERIFY2(v.empty() || std::isfinite(std::strtod(v.c_str(), nullptr)),
                    c.header[k] + " = " + v);
        }
}

// SIGTERM at m = 20000 (once ignored for more than 5 s): the process ends within one LP,
// skipping the simulation checks, and writes the best consistent result.
MAXLOAD_TEST(sigtermEndsWithinOneLp) {
    TemporaryDir dir;
    const std::string json = dir.filePath("t.json");
    ChildProcess p({MAXLOAD_CLI, "solve", paperScene(), "--points", "20000", "--json", json});
    VERIFY(p.readUntil(20, [&] { return contains(p.out(), "m = 20000 intervals"); }));
    p.readUntil(3, [] { return false; }); // into the first LP
    Stopwatch t;
    p.signal(SIGTERM);
    VERIFY(p.wait(30));
    const long long ms = static_cast<long long>(t.seconds() * 1000);
    VERIFY(p.normalExit());
    COMPARE(p.exitCode(), 3);
    VERIFY2(ms < 5000, str(ms, " ms after SIGTERM"));
    INFOF("m = 20000: exit 3 %lld ms after SIGTERM", ms);
    const JsonObject j = readJson(json);
    VERIFY(j.is_object());
    COMPARE(j["status"].get<std::string>(), std::string("cancelled"));
    VERIFY(j["m_load"].get<double>() > 1.0); // the initial trajectory's capacity, at least
    COMPARE(j["checks_simulated"].get<bool>(), false);
    VERIFY(j["tracking"].is_null());
}

// The LP oracle (--check-lps): every LP the ILP solved (by the interior point, certified, or by a
// fallback) solved again by Clp, on the paper's scene and the crate scene at m = 50 and 200;
// the objectives agree to 1e-6 relative (to max(1, |Clp|)) or both say the same status. At
// m = 50 the run with the oracle is also the run without it (the oracle changes nothing).
namespace {
struct CheckLpsAgreesWithClpRow {
    std::string file;
    int points;
};
std::vector<Named<CheckLpsAgreesWithClpRow>> checkLpsAgreesWithClpRows() {
    std::vector<Named<CheckLpsAgreesWithClpRow>> rows;
    for (const char* f : {"puma_tracked_paper.json", "puma_tracked_obstacle.json"})
        for (int m : {50, 200}) rows.push_back({argf("%1, m = %2", f, m), {f, m}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(checkLpsAgreesWithClp, CheckLpsAgreesWithClpRow, (checkLpsAgreesWithClpRows())) {
    TemporaryDir dir;
    const std::string json = dir.filePath("k.json"), plain = dir.filePath("p.json");
    const std::string scene = scenePath(row.file);
    const std::string m = str(row.points);
    const Run r =
        runCli({"solve", scene, "--points", m, "--check-lps", "--quiet", "--json", json}, 600000);
    VERIFY2(r.exitCode == 0, r.out + r.err);
    VERIFY2(contains(r.out, "LP check (each LP solved again by Clp)"), r.out);
    const JsonObject j = readJson(json);
    const JsonObject c = j["lp_check"];
    COMPARE(c["lps"].get<int>(), j["iterations"].get<int>());
    COMPARE(c.value("status_mismatches", -1), 0);
    // Clp's own answer uncertified (a tolerance's worth infeasible against duals of 1e5-1e6)
    // leaves the oracle without a verdict on that LP: at most one LP in ten
    const int notCompared = c.value("oracle_uncertified", -1);
    VERIFY2(notCompared >= 0 && 10 * notCompared <= c["lps"].get<int>(), str(notCompared));
    const double worst = c.value("worst_relative_difference", 1.0);
    VERIFY2(worst <= 1e-6, argf("LP %1 (%2): %3", c["worst_lp"].get<int>(),
                                c["worst_phase"].get<std::string>(), worst));
    // no LP was answered by a failed certificate: each such answer went to the fallback
    for (const auto& v : j["iteration_log"]) {
        const JsonObject it = v;
        const JsonObject cert = it["lp_certificate"];
        if (it["lp_status"].get<std::string>() == "optimal" && !cert.empty())
            VERIFY2(cert["passed"].get<bool>(), str(it["lp"].get<int>()));
    }
    if (row.points == 50) {
        const Run p = runCli({"solve", scene, "--quiet", "--json", plain});
        COMPARE(p.exitCode, 0);
        COMPARE(readJson(plain)["m_load"].get<double>(), j["m_load"].get<double>());
    }
    INFOF("%s m = %d: %d LPs, worst difference %.3g (LP %d), %d not compared, %d fallbacks, %d "
          "certificate failures",
          row.file.c_str(), row.points, c["lps"].get<int>(), worst, c["worst_lp"].get<int>(),
          notCompared, j["lp_fallbacks"].get<int>(), j["lp_certificate_failures"].get<int>());
}

// import-urdf writes the URDF's robot as a scene that loads and solves: the paper's robot from
// scenes/puma_tracked.urdf into the paper scene as the template gives the paper scene's result;
// without a template a starter task that sets up.
MAXLOAD_TEST(importUrdfWritesAScene) {
    TemporaryDir dir;
    const std::string out = dir.filePath("imported.json");
    Run r = runCli({"import-urdf", scenePath("puma_tracked.urdf"), "--scene",
                    scenePath("puma_tracked_urdf.json"), "-o", out});
    COMPARE(r.exitCode, 0);
    VERIFY2(contains(r.err, "wrote " + out + " (4 joints, tool on 'theta2')"), r.err);
    const JsonObject doc = readJson(out);
    VERIFY(!doc.contains("robot") && doc["joints"].size() == 4);
    COMPARE(doc["joints"][3]["name"].get<std::string>(), std::string("x_b"));
    r = runCli({"solve", out, "--quiet"});
    COMPARE(r.exitCode, 0);
    VERIFY2(contains(r.out, "m_L = 3.084848 kg"), r.out);
    // --collision: the URDF's box and cylinders as link bodies, clear all the way (m_L kept)
    r = runCli({"import-urdf", scenePath("puma_tracked.urdf"), "--scene",
                scenePath("puma_tracked_urdf.json"), "--collision", "-o", out});
    COMPARE(r.exitCode, 0);
    VERIFY2(contains(r.err, "1 box(es), 0 sphere(s), 3 cylinder(s)"), r.err);
    COMPARE(readJson(out)["geometry"]["links"].size(), size_t(4));
    r = runCli({"solve", out, "--quiet"});
    COMPARE(r.exitCode, 0);
    VERIFY2(contains(r.out, "m_L = 3.084848 kg") && contains(r.out, "0 node(s) colliding"), r.out);
    // a starter scene
    r = runCli({"import-urdf", scenePath("puma_tracked.urdf"), "--tool-link", "tool", "-o", out});
    COMPARE(r.exitCode, 0);
    VERIFY2(contains(r.err, "note: /task: a starter task"), r.err);
    r = runCli({"solve", out, "--quiet"});
    VERIFY2(r.exitCode == 0 && contains(r.out, "result: converged"), r.out + r.err);
}

// A URDF that cannot be imported: exit 2, the element named, from import-urdf and from a scene
// that names the URDF; nothing written.
MAXLOAD_TEST(badUrdfExitsTwo) {
    TemporaryDir dir;
    const std::string urdf = dir.filePath("bad.urdf"), scene = dir.filePath("scene.json");
    std::ofstream(urdf) << R"(<robot name="r"><link name="a"/><link name="b"><inertial>)"
                           R"(<mass value="-1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0")"
                           R"( iyz="0"/></inertial></link><joint name="j" type="revolute">)"
                           R"(<parent link="a"/><child link="b"/><limit effort="1" )"
                           R"(velocity="1" lower="0" upper="1"/></joint></robot>)";
    Run r = runCli({"import-urdf", urdf, "--tool-link", "b", "-o", dir.filePath("out.json")});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "link 'b' (line 1): <mass value> must be >= 0 kg (got -1)"), r.err);
    VERIFY(!exists(dir.filePath("out.json")));
    JsonObject doc = readJson(paperScene());
    doc.erase("joints");
    doc.erase("tool");
    doc["robot"] = {{"urdf", "bad.urdf"}, {"tool_link", "b"}};
    std::ofstream(scene) << doc.dump();
    r = runCli({"solve", scene, "--json", dir.filePath("r.json")});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "error: /robot/urdf: " + urdf + ": link 'b' (line 1)"), r.err);
    VERIFY(!exists(dir.filePath("r.json")));
    r = runCli({"import-urdf", dir.filePath("none.urdf"), "-o", dir.filePath("out.json")});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "none.urdf: no such file"), r.err);
    r = runCli({"import-urdf", urdf, "--lock", "j"});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "--lock needs JOINT=VALUE, got 'j'"), r.err);
}

// The issue's export figures on the default paper scene at 1000 Hz: rows on the cycle; the
// positions, velocities and accelerations consistent to the transcription's interpolant (its q
// is quadratic and its qd quadratic between the nodes, so d/dt q differs from qd by at most
// h |qdd(j+1) - qdd(j)| / 8 in an interval, and d/dt qd is qdd exactly); the torques, linear
// between the nodes as the plan states them, equal to the inverse dynamics of the sampled
// states at m_L within the torque reserve the plan keeps for feedback (task.torque_reserve K1);
// the JointTrajectory YAML read back by yaml-cpp with the CSV's numbers.
MAXLOAD_TEST(controllerExportAt1000Hz) {
    TemporaryDir dir;
    const std::string csv = dir.filePath("1khz.csv"), yaml = dir.filePath("1khz.yaml"),
                      nodes = dir.filePath("nodes.csv"), json = dir.filePath("r.json");
    Run r = runCli(
        {"solve", paperScene(), "--quiet", "--csv", csv, "--sample-rate", "1000", "--json", json});
    COMPARE(r.exitCode, 0);
    r = runCli({"solve", paperScene(), "--quiet", "--csv", yaml, "--sample-rate", "1000",
                "--format", "joint-trajectory"});
    COMPARE(r.exitCode, 0);
    r = runCli({"solve", paperScene(), "--quiet", "--csv", nodes});
    COMPARE(r.exitCode, 0);
    const Csv c = readCsv(csv), nd = readCsv(nodes);
    const Args joints{"theta0", "theta1", "theta2", "x_b"};
    Args expect{"t"};
    for (const auto& n : joints)
        for (const char* column : {"q_", "qd_", "qdd_", "tau_"}) expect.push_back(column + n);
    COMPARE(c.header, expect);
    COMPARE(c.rows.size(), size_t(2401));
    const double dt = 1e-3, h = 2.4 / 50;
    for (size_t k = 0; k < c.rows.size(); ++k)
        VERIFY2(std::fabs(c.at(k, "t") - 0.001 * static_cast<double>(k)) < 1e-12,
                argf("row %1", k));
    const maxload::Scenario sc = maxload::loadScenarioFile(paperScene()).scenario;
    const double mL = readJson(json)["m_load"].get<double>();
    double worstQ = 0, worstQd = 0;
    for (int i = 0; i < 4; ++i) {
        const std::string n = joints[static_cast<size_t>(i)];
        double jump = 0; // max |qdd(j+1) - qdd(j)| over the nodes: the interpolant's own bound
        for (size_t j = 0; j + 1 < nd.rows.size(); ++j)
            jump = std::max(jump, std::fabs(nd.at(j + 1, "qdd_" + n) - nd.at(j, "qdd_" + n)));
        // q and qd are quadratic in each interval and C1 at the nodes, so the central
        // difference is exact inside one; where its stencil straddles node j it is off by dt/4
        // of the jump of the second derivative there: q'' jumps by (qdd(j+1) - qdd(j-1)) / 2,
        // at most the qdd jump, qd'' by at most twice the jump over h.
        auto straddles = [&](size_t k) {
            const double tk = c.at(k, "t");
            return std::fabs(tk / h - std::round(tk / h)) * h < dt;
        };
        for (size_t k = 1; k + 1 < c.rows.size(); ++k) {
            const double dq = (c.at(k + 1, "q_" + n) - c.at(k - 1, "q_" + n)) / (2 * dt);
            const double dqd = (c.at(k + 1, "qd_" + n) - c.at(k - 1, "qd_" + n)) / (2 * dt);
            const bool node = straddles(k);
            const double boundQ = h * jump / 8 + (node ? dt * jump / 4 : 0.0) + 1e-9;
            const double boundQd = (node ? dt * jump / (2 * h) : 0.0) + 1e-7;
            VERIFY2(std::fabs(dq - c.at(k, "qd_" + n)) <= boundQ,
                    argf("%1 at row %2: d/dt q %3 against qd %4 (bound %5)", n, k, dq,
                         c.at(k, "qd_" + n), boundQ));
            VERIFY2(std::fabs(dqd - c.at(k, "qdd_" + n)) <= boundQd,
                    argf("%1 at row %2: d/dt qd %3 against qdd %4 (bound %5)", n, k, dqd,
                         c.at(k, "qdd_" + n), boundQd));
            worstQ = std::max(worstQ, std::fabs(dq - c.at(k, "qd_" + n)) / boundQ);
            worstQd = std::max(worstQd, std::fabs(dqd - c.at(k, "qdd_" + n)) / boundQd);
        }
    }
    // the YAML, parsed
    const YAML::Node y = YAML::LoadFile(yaml);
    const YAML::Node names = y["joint_names"], points = y["points"];
    COMPARE(names.size(), size_t(4));
    for (size_t i = 0; i < 4; ++i) COMPARE(names[i].as<std::string>(), joints[i]);
    COMPARE(points.size(), c.rows.size());
    for (size_t k = 0; k < points.size(); ++k) {
        const YAML::Node p = points[k];
        const double t = p["time_from_start"]["sec"].as<long long>() +
                         1e-9 * p["time_from_start"]["nanosec"].as<long long>();
        VERIFY2(std::fabs(t - c.at(k, "t")) < 1e-9, argf("time of point %1", k));
        for (size_t i = 0; i < 4; ++i) {
            const std::string n = joints[i];
            COMPARE(p["positions"][i].as<double>(), c.at(k, "q_" + n));
            COMPARE(p["velocities"][i].as<double>(), c.at(k, "qd_" + n));
            COMPARE(p["accelerations"][i].as<double>(), c.at(k, "qdd_" + n));
            COMPARE(p["effort"][i].as<double>(), c.at(k, "tau_" + n));
        }
    }
    // a rate whose rows would not fit is refused before the solve; a rate needs a file
    r = runCli({"solve", paperScene(), "--csv", csv, "--sample-rate", "1e6", "--duration", "100"});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "gives more than 1000000 rows"), r.err);
    r = runCli({"solve", paperScene(), "--sample-rate", "100"});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "--sample-rate shapes the --csv file"), r.err);
    // the torques against the inverse dynamics of the sampled states, on the joints the plan
    // holds to a window (theta2 is prescribed, without one)
    std::vector<double> worst(4, 0.0), worstAt(4, 0.0);
    for (size_t k = 0; k < c.rows.size(); ++k) {
        maxload::VecX q(4), qd(4), qdd(4), tau(4);
        for (int i = 0; i < 4; ++i) {
            const std::string n = joints[static_cast<size_t>(i)];
            q(i) = c.at(k, "q_" + n), qd(i) = c.at(k, "qd_" + n), qdd(i) = c.at(k, "qdd_" + n);
            tau(i) = c.at(k, "tau_" + n);
        }
        const maxload::VecX id = maxload::inverseDynamics(sc.model, q, qd, qdd, mL);
        for (size_t i = 0; i < 4; ++i) {
            const double reserve =
                sc.task.torqueReserve * sc.model.joint(static_cast<int>(i)).motor.K1;
            const double d =
                std::fabs(tau(static_cast<int>(i)) - id(static_cast<int>(i))) / reserve;
            if (d > worst[i]) worst[i] = d, worstAt[i] = c.at(k, "t");
        }
    }
    std::printf("    (d/dt q at %.2f of its bound, d/dt qd at %.2f of its bound; |tau - inverse "
                "dynamics| / reserve: theta0 %.3f, theta1 %.3f, theta2 %.3f (prescribed), x_b "
                "%.3f at t = %.3f s)\n",
                worstQ, worstQd, worst[0], worst[1], worst[2], worst[3], worstAt[3]);
    for (size_t i : {size_t(0), size_t(1), size_t(3)}) {
        if (i == 3) // (theta0's and theta1's checks stand unmarked)
            EXPECT_FAIL("the issue's figure is not reached at m = 50: x_b's torque is 1.08 of the "
                        "reserve off the inverse dynamics of the interpolated states in the "
                        "interval after t = 0.24 s, where the plan's torques switch sides (0.58 "
                        "at m = 100, 0.18 at m = 200: the transcription's O(h^2) between the "
                        "nodes; docs/cli.md)");
        VERIFY2(worst[i] <= 1.0, argf("%1: |tau - inverse dynamics| %2 of the reserve at t = %3 s",
                                      joints[i], worst[i], worstAt[i]));
    }
}

// The wheeled scene as a user runs it: converged, executable, the base turning by more than
// 30 degrees; its CSV has the pose joints' q/qd/qdd (no torque: they have no motor) and the
// wheels' speed, torque and window; its JSON the no-slip residual.
MAXLOAD_TEST(diffDriveSolves) {
    const std::string dir = std::filesystem::temp_directory_path().string();
    const std::string csv = dir + "/maxload-diffdrive.csv", json = dir + "/maxload-diffdrive.json";
    const Run r = runCli({"solve", scenePath("puma_diffdrive.json"), "--csv", csv, "--json", json});
    COMPARE(r.exitCode, 0);
    VERIFY2(contains(r.out, "verdict: converged; executable"), r.out);
    VERIFY2(contains(r.out, "the base turns by 36.5 deg"), r.out);
    const Csv c = readCsv(csv);
    for (const char* col : {"q_x_b", "qd_phi_b", "qdd_y_b", "omega_wheel_left", "tau_wheel_left",
                            "tau_min_wheel_right", "tau_max_wheel_right", "tau_theta1"})
        VERIFY2(c.col(col) >= 0, col);
    VERIFY(c.col("tau_x_b") < 0 && c.col("tau_phi_b") < 0);
    // the ZMP of each node inside the support polygon: at rest at the start, the centre of
    // mass's projection, ahead of the axle (x_b = 0, heading 0: the axle at x = -0.25 m)
    VERIFY(c.col("zmp_x") >= 0 && c.col("zmp_y") >= 0);
    VERIFY(c.at(0, "zmp_x") > -0.25 && c.at(0, "zmp_x") < 0.45);
    VERIFY(std::fabs(c.at(0, "zmp_y")) < 0.25);
    const size_t m = 60;
    COMPARE(c.rows.size(), m + 1);
    const double turn = c.at(m, "q_phi_b") - c.at(0, "q_phi_b");
    VERIFY2(turn >= 30 * std::numbers::pi / 180, str(turn));
    for (size_t j = 0; j <= m; ++j) { // the wheels within their motors' windows, at rest at T
        const double tau = c.at(j, "tau_wheel_left");
        VERIFY(tau <= c.at(j, "tau_max_wheel_left") + 1e-9 &&
               tau >= c.at(j, "tau_min_wheel_left") - 1e-9);
    }
    VERIFY(std::fabs(c.at(m, "omega_wheel_right")) < 1e-12); // at rest (the end state)
    const JsonObject j = readJson(json);
    COMPARE(j["base_kind"].get<std::string>(), std::string("differential_drive"));
    VERIFY(j["nonholonomic_residual"]["nodes"].get<double>() <= 1e-9);
    VERIFY(j["nonholonomic_residual"]["fine"].get<double>() <= 1e-4);
    VERIFY(j["tracking"]["executable"].get<bool>());
    std::filesystem::remove(csv), std::filesystem::remove(json);
}

// A wheeled base's bad values are refused at their pointers before any LP, exit 2.
MAXLOAD_TEST(diffDriveBadInputExitsTwo) {
    const std::pair<const char*, const char*> bad[] = {
        {"base.wheel_radius=0", "/base/wheel_radius: must be > 0 (got 0 m)"},
        {"base.track_width=0", "/base/track_width: must be > 0 (got 0 m)"},
        {"base.casters=[[-0.25,0.3]]", "/base/casters: the casters and the two wheels' contacts "
                                       "leave no support polygon"},
    };
    for (const auto& [set, message] : bad) {
        const Run r = runCli({"solve", scenePath("puma_diffdrive.json"), "--set", set});
        COMPARE(r.exitCode, 2);
        VERIFY2(contains(r.err, message), r.err);
        VERIFY(!contains(r.out, "LP  phase"));
    }
    // casters behind the axle: the polygon does not hold the robot at rest (stability rows on)
    const Run r = runCli({"solve", scenePath("puma_diffdrive_tipover.json"), "--set",
                          "base.casters=[[-0.6,0.1],[-0.6,-0.1]]"});
    COMPARE(r.exitCode, 2);
    VERIFY2(contains(r.err, "/base/casters: the support polygon does not hold the robot at rest"),
            r.err);
    VERIFY(!contains(r.out, "LP  phase"));
}

// Why a backend gave no optimum reaches the user: each failed attempt of the tip-over scene's
// LPs (which fall back to Clp) carries its backend's message in the JSON, and --verbose prints it
// where the attempt has no certificate to show instead.
MAXLOAD_TEST(failedAttemptsSayWhy) {
    const std::string json = std::filesystem::temp_directory_path().string() + "/maxload-why.json";
    const Run r =
        runCli({"solve", scenePath("puma_diffdrive_tipover.json"), "--verbose", "--json", json});
    VERIFY2(r.exitCode == 0, r.out + r.err);
    const JsonObject j = readJson(json);
    int failed = 0, withoutCertificate = 0;
    for (const auto& it : j["iteration_log"])
        for (const auto& a : it["lp_attempts"]) {
            const std::string status = a["status"].get<std::string>();
            const std::string message = a["message"].get<std::string>();
            if (status == "optimal") {
                VERIFY2(message.empty(), message);
                continue;
            }
            ++failed;
            const std::string prefix = a["method"].get<std::string>() + ": ";
            VERIFY2(message.rfind(prefix, 0) == 0, message);
            if (a["certificate"].is_null()) { // printed without the backend's name again
                ++withoutCertificate;
                VERIFY2(contains(r.out, prefix + status + " (" + message.substr(prefix.size()) +
                                            "); then"),
                        message);
            }
        }
    VERIFY2(failed > 0 && withoutCertificate > 0,
            str(failed, " failed attempts, ", withoutCertificate, " without a certificate"));
    std::filesystem::remove(json);
}

// solve --profile: the phases in the printout and the JSON, adding up to the recorded time and
// within the process's; bench --profile: each m's column with the process's rest.
MAXLOAD_TEST(profileAddsUp) {
    const std::string json = std::filesystem::temp_directory_path().string() + "/maxload-prof.json";
    const auto t0 = std::chrono::steady_clock::now();
    const Run r = runCli({"solve", paperScene(), "--quiet", "--profile", "--json", json});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    COMPARE(r.exitCode, 0);
    VERIFY2(contains(r.out, "profile (") && contains(r.out, "IP factorization"), r.out);
    const JsonObject j = readJson(json);
    VERIFY(j.contains("profile"));
    double total = 0.0;
    for (const auto& [name, v] : j["profile"].items()) {
        VERIFY2(v["seconds"].get<double>() >= 0, name);
        total += v["seconds"].get<double>();
    }
    VERIFY2(total > 0 && total <= wall, str(total, " s recorded, ", wall, " s process"));
    // one entry per LP into the linearization, and four for the KKT judgement (the LP about the
    // result, the NLP's rows at the result and at a point beside it for their pattern, and its
    // evaluation); one set-up per interior-point LP (the judgement's too), and the
    // factorizations at least one per iteration
    const int lps = static_cast<int>(j["iteration_log"].size());
    COMPARE(j["profile"]["linearization"]["entries"].get<int>(), lps + 4);
    VERIFY(j["profile"].contains("optimality"));
    COMPARE(j["profile"]["IP set-up"]["entries"].get<int>(), lps + 1); // and the judgement's
    int iterations = 0;
    for (const auto& it : j["iteration_log"]) iterations += it["lp_iterations"].get<int>();
    VERIFY2(j["profile"]["IP factorization"]["entries"].get<int>() >= iterations, str(iterations));
    std::filesystem::remove(json);
    const Run b = runCli({"bench", paperScene(), "--profile", "--points", "20,30"});
    COMPARE(b.exitCode, 0);
    VERIFY2(contains(b.out, "m = 20") && contains(b.out, "m = 30") &&
                contains(b.out, "process (rest)") && contains(b.out, "IP solves"),
            b.out);
    VERIFY2(!contains(b.out, "Sweep of task.duration"), b.out); // the profile alone
}

namespace {
struct UtilizationRow {
    std::string scene;
};
} // namespace

// Issue 27's figure: each actuator's utilization peak in the JSON equals the max over the CSV's
// control nodes of |tau + K2 v| / K1 (v its speed: qd, a wheel's omega) to 1e-9, on a rail
// (trapezoidal), the paper's method (euler: the CSV's last row holds the last torque at the end
// speed, not a control node) and the differential drive (its wheels).
MAXLOAD_DATA_TEST(utilizationPeaksFromTheCsv, UtilizationRow,
                  ({{"default scene", {"puma_tracked.json"}},
                    {"paper's method", {"puma_tracked_paper.json"}},
                    {"differential drive", {"puma_diffdrive.json"}}})) {
    TemporaryDir dir;
    const std::string csv = dir.filePath("r.csv"), json = dir.filePath("r.json");
    const Run r = runCli({"solve", scenePath(row.scene), "--quiet", "--csv", csv, "--json", json});
    COMPARE(r.exitCode, 0);
    const Csv c = readCsv(csv);
    const JsonObject j = readJson(json);
    const maxload::Scenario sc = maxload::loadScenarioFile(scenePath(row.scene)).scenario;
    const bool euler = sc.solver.transcription == maxload::Transcription::Euler;
    const size_t nodes = c.rows.size() - (euler ? 1 : 0);
    COMPARE(j["utilization"].size(), size_t(sc.model.actuators().count()));
    for (const auto& a : j["utilization"]) {
        const std::string name = a["actuator"].get<std::string>();
        const int k = [&] {
            for (int i = 0; i < sc.model.actuators().count(); ++i)
                if (sc.model.actuatorName(i) == name) return i;
            return -1;
        }();
        VERIFY2(k >= 0, name);
        const auto& motor = sc.model.actuatorMotor(k);
        const std::string speed = c.col("omega_" + name) >= 0 ? "omega_" + name : "qd_" + name;
        double peak = 0;
        for (size_t n = 0; n < nodes; ++n)
            peak = std::max(peak, std::fabs(c.at(n, "tau_" + name) + motor.K2 * c.at(n, speed)) /
                                      motor.K1);
        const double reported = a["peak"].get<double>();
        VERIFY2(std::fabs(reported - peak) <= 1e-9 * std::max(1.0, peak),
                argf("%1: peak %2 in the JSON, %3 from the CSV", name, reported, peak));
        // a joint the plan holds to its window: at most the plan's limit, 1 - reserve
        if (a["limited"].get<bool>())
            VERIFY2(peak <= 1 - sc.task.torqueReserve + 1e-6, argf("%1: peak %2", name, peak));
    }
    VERIFY(j["utilization_initial"].size() == j["utilization"].size());
    VERIFY2(contains(r.out, "motor utilization (peak of |tau + K2 qd| / K1"), r.out);
}

// The active set in the JSON against the CSV: on the crate scene, a window is listed as active
// at exactly the nodes where the CSV's torque is within 1e-6 K1 of the plan's window (its
// speed's lines less the reserve), on that side; the crate's clearance is active in an interval
// (at the ILP's points between the nodes); --explain prints both tables.
MAXLOAD_TEST(activeSetFromTheCsv) {
    TemporaryDir dir;
    const std::string csv = dir.filePath("r.csv"), json = dir.filePath("r.json");
    const std::string scene = scenePath("puma_tracked_obstacle.json");
    const Run r = runCli({"solve", scene, "--quiet", "--explain", "--csv", csv, "--json", json});
    COMPARE(r.exitCode, 0);
    const Csv c = readCsv(csv);
    const JsonObject j = readJson(json);
    const maxload::Scenario sc = maxload::loadScenarioFile(scene).scenario;
    std::map<std::string, std::vector<int>> listed;
    bool clearance = false;
    for (const auto& a : j["active_set"]) {
        const std::string kind = a["kind"].get<std::string>();
        if (kind == "window")
            listed[a["constraint"].get<std::string>()] = a["nodes"].get<std::vector<int>>();
        clearance = clearance || kind == "clearance";
    }
    VERIFY(clearance);
    for (int k : maxload::limitedActuators(sc)) {
        const std::string name = sc.model.actuatorName(k);
        const auto& motor = sc.model.actuatorMotor(k);
        std::vector<int> upper, lower;
        for (size_t n = 0; n < c.rows.size(); ++n) {
            const double tau = c.at(n, "tau_" + name), v = c.at(n, "qd_" + name);
            if (tau >= motor.upper(v, sc.task.torqueReserve) - 1e-6 * motor.K1)
                upper.push_back(int(n));
            else if (tau <= motor.lower(v, sc.task.torqueReserve) + 1e-6 * motor.K1)
                lower.push_back(int(n));
        }
        COMPARE(listed[name + " torque window (upper)"], upper);
        COMPARE(listed[name + " torque window (lower)"], lower);
    }
    VERIFY(!listed["theta1 torque window (upper)"].empty());
    VERIFY2(contains(r.out, "active constraints (within 1e-06 of their bounds") &&
                contains(r.out, "    - theta1 torque window (upper): nodes ") &&
                contains(r.out, "    - theta1: peak 95.0 %"),
            r.out);
}

MAXLOAD_TEST_MAIN("TstCli")
