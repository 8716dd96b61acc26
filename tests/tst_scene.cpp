// Scene files: the paper scene loads as the model notes (docs/model.md) fix it; every bad input
// of their list gives a clear error naming its field by JSON pointer.

#include "CoreTest.h"
#include "TestSupport.h"

#include "dynamics/GroundReaction.h"
#include "ilp/IlpSolver.h"
#include "kinematics/Kinematics.h"
#include "scene/BaseConversion.h"
#include "scene/Expression.h"
#include "scene/SceneDiff.h"
#include "trajectory/InitialTrajectory.h"

#include <fstream>
#include <numbers>
#include <optional>
#include <sys/stat.h>

using namespace maxload;
using namespace maxload::test;

namespace {
/// The error has an issue at `pointer` (or below it, with `prefix`; an empty pointer then
/// matches any) whose message contains `message`.
/// The loader's error for this document, or nothing if it accepts it.
std::optional<ScenarioError> refusal(const Json& doc) {
    try {
        scenarioFromJson(doc);
    } catch (const ScenarioError& e) {
        return e;
    }
    return std::nullopt;
}

bool namesIssue(const ScenarioError& e, const std::string& pointer, const std::string& message,
                bool prefix = false) {
    const std::string p = pointer, msg = message;
    for (const auto& is : e.issues()) {
        const bool at = prefix ? (p.empty() || is.pointer.rfind(p, 0) == 0) : is.pointer == p;
        if (at && is.message.find(msg) != std::string::npos) return true;
    }
    return false;
}
} // namespace

MAXLOAD_TEST(paperSceneLoads) {
    const auto ls = loadScenarioFile(scenePath("puma_tracked.json"));
    VERIFY(ls.warnings.empty());
    const Scenario& sc = ls.scenario;
    const RobotModel& m = sc.model;
    COMPARE(m.dof(), 4);
    COMPARE(m.joint(0).name, std::string("theta0"));
    COMPARE(m.joint(3).name, std::string("x_b"));
    COMPARE(m.joint(3).type, JointType::Prismatic);
    // Motors in the order (x_b, theta0, theta1, theta2) of docs/model.md.
    COMPARE(m.joint(3).motor.K1, 40.62);
    COMPARE(m.joint(0).motor.K2, 1.75);
    COMPARE(m.joint(1).motor.K1, 30.0);
    COMPARE(m.joint(2).motor.K1, 6.67);
    COMPARE(m.joint(1).lower, -std::numbers::pi / 3);
    // Link 2's COM (-0.25, 0, 0.1) from the elbow in its link frame is (0, 0.1, 0.25) in the
    // shoulder joint frame; its inertia diag(0, 0.2, 0.2) becomes diag(0.2, 0.2, 0).
    VERIFY((m.joint(1).body.com - Vec3(0, 0.1, 0.25)).norm() < 1e-15);
    VERIFY((m.joint(1).body.inertia - Vec3(0.2, 0.2, 0).asDiagonal().toDenseMatrix()).norm() <
           1e-15);
    VERIFY((m.joint(2).body.com - Vec3(0, 0, 0.25)).norm() < 1e-15);
    COMPARE(m.prescribedJoints(), std::vector<int>{2});
    COMPARE(m.freeJoints(), (std::vector<int>{0, 1, 3}));
    COMPARE(sc.task.points, 50);
    COMPARE(sc.task.redundancyEnd[0], 2 * std::numbers::pi / 5);
}

namespace {
struct ExpressionsRow {
    std::string text;
    double value;
};
} // namespace

MAXLOAD_DATA_TEST(expressions, ExpressionsRow,
                  {{"number", {"2.5", 2.5}},
                   {"pi/4", {"pi/4", std::numbers::pi / 4}},
                   {"2*pi/5", {"2*pi/5", 2 * std::numbers::pi / 5}},
                   {"-3*pi/4", {"-3*pi/4", -3 * std::numbers::pi / 4}},
                   {"parens", {"(1 + 2) * 3 - 4 / 8", 8.5}},
                   {"exponent", {"1e-3", 1e-3}}}) {
    const auto v = evaluateExpression(row.text);
    VERIFY(v.has_value());
    COMPARE(*v, row.value);
}

MAXLOAD_TEST(badExpressions) {
    std::string why;
    VERIFY(!evaluateExpression("pi/", &why));
    VERIFY(why.find("unexpected end") != std::string::npos);
    VERIFY(!evaluateExpression("1/0", &why));
    VERIFY(why.find("division by zero") != std::string::npos);
    VERIFY(!evaluateExpression("nan", &why));
    VERIFY(!evaluateExpression("2 pi", &why));
}

MAXLOAD_TEST(overrides) {
    Json doc = paperDocument();
    applyOverride(doc, "joints.theta1.motor.K1", "35");
    applyOverride(doc, "task.redundancy.beta.end", "pi/2");
    applyOverride(doc, "solver.lp", "condensed");
    applyOverride(doc, "joints.3.body.mass", "30");
    const Scenario sc = scenarioFromJson(doc).scenario;
    COMPARE(sc.model.joint(1).motor.K1, 35.0);
    COMPARE(sc.task.redundancyEnd[0], std::numbers::pi / 2);
    COMPARE(sc.solver.lp, LpForm::Condensed);
    COMPARE(sc.model.joint(3).body.mass, 30.0);
    COMPARE(pointerOfPath(doc, "joints.theta1.motor.K1"), std::string("/joints/1/motor/K1"));
}

MAXLOAD_TEST(overrideErrors) {
    Json doc = paperDocument();
    try {
        applyOverride(doc, "joints.theta9.motor.K1", "1");
        FAIL("expected an error");
    } catch (const ScenarioError& e) {
        VERIFY2(std::string(e.what()).find("no element named 'theta9'") != std::string::npos,
                e.what());
    }
    try {
        applyOverride(doc, "task.nothing.here", "1");
        FAIL("expected an error");
    } catch (const ScenarioError& e) {
        VERIFY2(std::string(e.what()).find("has no key 'nothing'") != std::string::npos, e.what());
    }
}

MAXLOAD_TEST(unknownKeysWarn) {
    Json doc = paperDocument();
    doc["task"]["durration"] = 3.0;
    const auto ls = scenarioFromJson(doc);
    COMPARE(ls.warnings.size(), size_t(1));
    COMPARE(ls.warnings[0].pointer, std::string("/task/durration"));
    VERIFY(ls.warnings[0].message.find("unknown key") != std::string::npos);
}

// A misspelled key says what was meant: a required key that is missing names the near miss
// the scene has beside it (the same key in other case, or a couple of letters off), and an
// unknown key names the known key it is nearest to. A key far from every known one, or one
// whose known key is there too, gets no guess.
namespace {
struct MisspelledKeyRow {
    std::string object; ///< a JSON pointer in the paper scene
    std::string from;   ///< the key renamed (empty: none)
    std::string to;     ///< its new name, or a key added when `from` is empty
    std::string pointer;
    std::string message; ///< the whole message
    bool error;          ///< an error (the scene refused), else a warning
};
} // namespace

MAXLOAD_DATA_TEST(misspelledKeySuggested, MisspelledKeyRow,
                  {{"missing K1 beside k1",
                    {"/joints/1/motor", "K1", "k1", "/joints/1/motor/K1",
                     "is missing; did you mean 'K1' (the scene has 'k1')?", true}},
                   {"missing duration beside duraton",
                    {"/task", "duration", "duraton", "/task/duration",
                     "is missing; did you mean 'duration' (the scene has 'duraton')?", true}},
                   {"missing redundancy entry beside Beta",
                    {"/task/redundancy", "beta", "Beta", "/task/redundancy/beta",
                     "is missing; did you mean 'beta' (the scene has 'Beta')?", true}},
                   {"missing duration, nothing near",
                    {"/task", "duration", "length", "/task/duration", "is missing", true}},
                   {"unknown key near an absent one",
                    {"/solver", "", "polish_defct", "/solver/polish_defct",
                     "unknown key, ignored; did you mean 'polish_defect'?", false}},
                   {"unknown key near a present one",
                    {"/task", "", "durration", "/task/durration", "unknown key, ignored", false}},
                   {"unknown key far from all",
                    {"/task", "", "colour", "/task/colour", "unknown key, ignored", false}},
                   {"unknown redundancy entry",
                    {"/task/redundancy", "", "bta", "/task/redundancy/bta",
                     "no redundancy function of that name, ignored", false}}}) {
    Json doc = paperDocument();
    Json& obj = doc[Json::json_pointer(row.object)];
    if (row.from.empty()) {
        obj[row.to] = obj.contains("start") ? obj["start"] : Json(1e-10);
    } else {
        obj[row.to] = obj[row.from];
        obj.erase(row.from);
    }
    std::vector<SceneIssue> issues;
    try {
        issues = scenarioFromJson(doc).warnings;
        VERIFY2(!row.error, "the scene was accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(row.error, e.what());
        issues = e.issues();
    }
    bool found = false;
    std::string all;
    for (const auto& is : issues) {
        found = found || (is.pointer == row.pointer && is.message == row.message);
        all += is.text() + "\n";
    }
    VERIFY2(found, all);
}

// A --set path that goes wrong says what is there instead: the keys of the object where it
// stopped, or the names of the array's elements; the sweep's parameter check says the same.
MAXLOAD_TEST(overridePathListsWhatIsThere) {
    struct Case {
        std::string path, pointer, message;
    };
    const std::vector<Case> cases{
        {"task.end_tolerence.position", "/task",
         "--set task.end_tolerence.position: /task has no key 'end_tolerence'; its keys: start, "
         "goal, duration, points, time_law, redundancy, branch, end_tolerance, "
         "limit_prescribed_torque, max_load, torque_reserve"},
        {"joints.elbow.motor.K1", "/joints",
         "--set joints.elbow.motor.K1: /joints has no element named 'elbow'; the joints are "
         "theta0, theta1, theta2, x_b (or 0 to 3 by index)"},
        {"joints.7.motor.K1", "/joints",
         "--set joints.7.motor.K1: /joints has no element named '7'; the joints are theta0, "
         "theta1, theta2, x_b (or 0 to 3 by index)"},
        {"redundancy.gamma.offset", "/redundancy",
         "--set redundancy.gamma.offset: /redundancy has no element named 'gamma'; the "
         "redundancy functions are beta (or 0 by index)"},
        {"tsk.duration", "",
         "--set tsk.duration: the scene has no key 'tsk'; its keys: format_version, name, "
         "description, gravity, joints, tool, redundancy, task, solver"},
    };
    for (const Case& c : cases) {
        Json doc = paperDocument();
        try {
            applyOverride(doc, c.path, "1");
            FAIL("accepted " + c.path);
        } catch (const ScenarioError& e) {
            COMPARE(e.issues().size(), size_t(1));
            COMPARE(e.issues()[0].pointer, c.pointer);
            COMPARE(e.issues()[0].message, c.message);
        }
    }
    std::string deepest = "unset";
    COMPARE(pathProblem(paperDocument(), "joints.elbow.motor.K1", deepest),
            std::string("has no element named 'elbow'; the joints are theta0, theta1, theta2, x_b "
                        "(or 0 to 3 by index)"));
    COMPARE(deepest, std::string("/joints"));
    VERIFY(contains(pathProblem(paperDocument(), "tsk.duration", deepest),
                    "has no key 'tsk'; its keys: format_version, name,"));
    COMPARE(deepest, std::string("")); // the whole scene: not "/", which names the key ""
}

// A problem of the whole scene is printed as docs/cli.md and docs/scene-format.md write it:
// "the scene: ...", never the pointer "/" (which would name a key "").
MAXLOAD_TEST(wholeScenePrintedAsTheScene) {
    COMPARE((SceneIssue{"", "cannot open"}.text()), std::string("the scene: cannot open"));
    COMPARE((SceneIssue{"/task", "is missing"}.text()), std::string("/task: is missing"));
    try {
        readSceneFile(scenePath("does-not-exist.json"));
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(std::string(e.what()).rfind("the scene: cannot open scene file", 0) == 0, e.what());
    }
    Json doc = paperDocument();
    try {
        applyOverride(doc, "tsk.duration", "1");
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(std::string(e.what()).rfind("the scene: --set tsk.duration: the scene has no key "
                                            "'tsk'",
                                            0) == 0,
                e.what());
    }
}

// Each row edits the paper scene at a dotted path (empty value: remove the key) and expects an
// error at `pointer` whose message contains `message`.
namespace {
/// A row that edits a scene at a dotted path (empty value: remove the key) and expects an error
/// at `pointer` whose message contains `message`.
struct EditRow {
    std::string path;
    std::string value;
    std::string pointer;
    std::string message;
};
} // namespace

MAXLOAD_DATA_TEST(
    badInput, EditRow,
    {{"missing field", {"task.duration", "", "/task/duration", "is missing"}},
     {"wrong type", {"task.points", "\"fifty\"", "/task/points", "must be an integer"}},
     {"fractional m", {"task.points", "50.5", "/task/points", "must be an integer"}},
     {"wrong type vector", {"task.start", "[0.5, 0.2]", "/task/start", "array of 3 numbers"}},
     {"NaN", {"task.duration", "\"nan\"", "/task/duration", "not a number"}},
     {"infinite", {"task.duration", "\"1e999\"", "/task/duration", "not finite"}},
     {"expression inf",
      {"joints.theta0.motor.K1", "\"1/0\"", "/joints/0/motor/K1", "division by zero"}},
     {"zero mass", {"joints.theta1.body.mass", "0", "/joints/1/body/mass", "mass must be > 0"}},
     {"negative mass", {"joints.x_b.body.mass", "-21", "/joints/3/body/mass", "mass must be > 0"}},
     {"asymmetric inertia",
      {"joints.theta0.body.inertia", "[[0.2,0.1,0],[0,0.2,0],[0,0,0]]", "/joints/0/body/inertia",
       "symmetric"}},
     {"indefinite inertia",
      {"joints.theta0.body.inertia", "[[0.2,0,0],[0,-0.2,0],[0,0,0]]", "/joints/0/body/inertia",
       "positive semi-definite"}},
     {"K1 zero", {"joints.theta1.motor.K1", "0", "/joints/1/motor/K1", "K1 must be > 0"}},
     {"K2 negative", {"joints.theta1.motor.K2", "-1", "/joints/1/motor/K2", "K2 must be >= 0"}},
     {"T zero", {"task.duration", "0", "/task/duration", "must be > 0"}},
     {"T negative", {"task.duration", "-2.4", "/task/duration", "must be > 0"}},
     {"m too small", {"task.points", "1", "/task/points", "at least 2"}},
     {"m absurd", {"task.points", "100000000", "/task/points", "beyond the supported maximum"}},
     {"bad joint type", {"joints.theta0.type", "\"spherical\"", "/joints/0/type", "revolute"}},
     {"unknown parent",
      {"joints.theta0.parent", "\"base\"", "/joints/0/parent", "no joint named 'base'"}},
     {"zero axis", {"joints.theta0.axis", "[0,0,0]", "/joints/0/axis", "zero vector"}},
     {"limits crossed", {"joints.theta1.limits.lower", "2", "/joints/1/limits", "must be below"}},
     {"bad lp form", {"solver.lp", "\"dense\"", "/solver/lp", "sparse"}},
     {"bad version", {"format_version", "7", "/format_version", "not supported"}},
     {"tool joint", {"tool.joint", "\"wrist\"", "/tool/joint", "no joint named 'wrist'"}},
     {"negative tolerance",
      {"task.end_tolerance.position", "-1", "/task/end_tolerance/position", ">= 0"}}}) {
    Json doc = paperDocument();
    if (row.value.empty()) {
        const std::string ptr = pointerOfPath(doc, row.path);
        const auto slash = ptr.rfind('/');
        doc[Json::json_pointer(ptr.substr(0, slash))].erase(ptr.substr(slash + 1));
    } else {
        applyOverride(doc, row.path, row.value);
    }
    const auto e = refusal(doc);
    VERIFY2(e, "the scene was accepted");
    VERIFY2(namesIssue(*e, row.pointer, row.message), e->what());
}

// The execution settings (transcription, torque reserve, closed-loop check) on the defaults
// scene: each bad value is named by its pointer.
MAXLOAD_DATA_TEST(
    executionSettings, EditRow,
    {{"reserve 0.5", {"task.torque_reserve", "0.5", "/task/torque_reserve", "must be in [0, 0.5)"}},
     {"negative reserve",
      {"task.torque_reserve", "-0.01", "/task/torque_reserve", "must be in [0, 0.5)"}},
     {"unknown transcription",
      {"solver.transcription", "\"rk4\"", "/solver/transcription",
       "must be \"trapezoidal\" or \"euler\""}},
     {"condensed with trapezoidal",
      {"solver.lp", "\"condensed\"", "/solver/transcription", "written for \"euler\""}},
     {"too few RK4 steps",
      {"checks.tracking.substeps", "5", "/checks/tracking/substeps", "20 to 1000"}},
     {"zero frequency",
      {"checks.tracking.natural_frequency", "0", "/checks/tracking/natural_frequency",
       "must be > 0"}},
     {"negative tolerance",
      {"checks.tracking.tolerance", "-1", "/checks/tracking/tolerance", "must be > 0"}}}) {
    Json doc = defaultDocument();
    applyOverride(doc, row.path, row.value);
    const auto e = refusal(doc);
    VERIFY2(e, "the scene was accepted");
    VERIFY2(namesIssue(*e, row.pointer, row.message), e->what());
}

// A scene that names none of them gets trapezoidal, r = 0.05 and w = 1e-3; LPs that go to the
// simplex (condensed, or lp_method simplex) default to euler (condensed) and w = 0.
MAXLOAD_TEST(executionDefaultsFollowTheLp) {
    Json doc = defaultDocument();
    doc["solver"].erase("transcription");
    doc["solver"].erase("torque_rate_weight");
    doc["task"].erase("torque_reserve");
    doc.erase("checks");
    const Scenario a = scenarioFromJson(doc).scenario;
    COMPARE(a.solver.transcription, Transcription::Trapezoidal);
    COMPARE(a.solver.torqueRateWeight, 1e-3);
    COMPARE(a.task.torqueReserve, 0.05);
    COMPARE(a.tracking.naturalFrequency, 20.0);
    COMPARE(a.tracking.tolerance, 5e-3);
    doc["solver"]["lp"] = "condensed";
    const Scenario b = scenarioFromJson(doc).scenario;
    COMPARE(b.solver.transcription, Transcription::Euler);
    COMPARE(b.solver.torqueRateWeight, 0.0);
    doc["solver"]["lp"] = "sparse";
    doc["solver"]["lp_method"] = "simplex";
    const Scenario c = scenarioFromJson(doc).scenario;
    COMPARE(c.solver.transcription, Transcription::Trapezoidal);
    COMPARE(c.solver.torqueRateWeight, 0.0);
}

// Tasks that load but cannot be set up: the initial trajectory names the field.
MAXLOAD_DATA_TEST(
    badTask, EditRow,
    {{"start out of reach", {"task.start", "[0.5, 0.2, 2.0]", "/task/start", "out of reach"}},
     {"goal out of reach", {"task.goal", "[1.3, 0.4, 1.5]", "/task/goal", "out of reach"}},
     {"start beyond the track",
      {"task.start", "[-0.5, 0.2, 0.3]", "/task/start", "outside its limits"}},
     {"goal beyond the track",
      {"task.goal", "[2.5, 0.4, 0.3]", "/task/goal", "outside its limits"}},
     {"wrong branch", {"task.branch.det_sign", "1", "/task/branch/det_sign", "other branch"}}}) {
    Json doc = paperDocument();
    applyOverride(doc, row.path, row.value);
    const Scenario sc = scenarioFromJson(doc).scenario;
    try {
        initialTrajectory(sc);
        FAIL("the task was accepted");
    } catch (const ScenarioError& e) {
        const auto& is = e.issues().front();
        VERIFY2(is.pointer.rfind(row.pointer, 0) == 0, e.what());
        VERIFY2(is.message.find(row.message) != std::string::npos, e.what());
    }
}

// A goal with the tool straight beside the base (theta0 = 3 pi / 2, cos(theta0) = 0): det(J_a)
// vanishes there (eq. 52), and the straight path runs into the base singularity.
MAXLOAD_TEST(singularGoal) {
    Json doc = paperDocument();
    Scenario sc = scenarioFromJson(doc).scenario;
    const Trajectory t = initialTrajectory(sc);
    VecX q = t.q.col(t.points);
    q(0) = 1.5 * std::numbers::pi;
    const Vec3 goal = toolPosition(sc.model, q);
    VERIFY(std::fabs(augmentedJacobianDeterminant(sc.model, q)) < 1e-12);
    sc.task.goal = goal;
    try {
        initialTrajectory(sc);
        FAIL("the task was accepted");
    } catch (const ScenarioError& e) {
        const auto& is = e.issues().front();
        VERIFY2(is.pointer.rfind("/task", 0) == 0, e.what());
        VERIFY2(is.message.find("singular") != std::string::npos, e.what());
    }
}

MAXLOAD_TEST(singularStart) {
    // the start on the arm singularity sin(theta1) + sin(theta1 + theta2) = 0: zero reach
    Scenario sc = paperScenario();
    VecX q(4);
    q << 4.1, std::numbers::pi / 4, -std::numbers::pi / 2, 0.4; // theta1 = -(theta1 + theta2)
    sc.task.redundancyStart[0] = std::numbers::pi / 2;          // beta = pi + theta2
    VERIFY(std::fabs(augmentedJacobianDeterminant(sc.model, q)) < 1e-15);
    sc.task.start = toolPosition(sc.model, q);
    sc.task.ikSeed = q;
    sc.task.ikSeed(1) += 0.05;
    try {
        initialTrajectory(sc);
        FAIL("the task was accepted");
    } catch (const ScenarioError& e) {
        const auto& is = e.issues().front();
        VERIFY2(is.pointer == "/task/start", e.what());
        VERIFY2(is.message.find("singular") != std::string::npos, e.what());
    }
}

MAXLOAD_TEST(malformedJson) {
    try {
        parseSceneText("{\n  \"format_version\": 1,\n  \"name\": \"x\"\n  \"joints\": []\n}");
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(std::string(e.what()).find("malformed JSON at line 4") != std::string::npos,
                e.what());
    }
    try {
        readSceneFile(scenePath("does-not-exist.json"));
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY(std::string(e.what()).find("cannot open") != std::string::npos);
    }
}

// Files that a stranger could send: each a clear error at once, never a crash, a
// hang or an unbounded read.
namespace {
struct HostileFilesRow {
    std::string kind;
    std::string pointer;
    std::string message;
};
} // namespace

MAXLOAD_DATA_TEST(hostileFiles, HostileFilesRow,
                  {{"arrays 100,000 deep",
                    {"deep arrays", "/joints/0/origin/0/0/0", "nested deeper than 64 levels"}},
                   {"objects 100,000 deep",
                    {"deep objects", "/task/x/x/x", "nested deeper than 64 levels"}},
                   {"/dev/zero", {"/dev/zero", "", "not a regular file"}},
                   {"/dev/urandom", {"/dev/urandom", "", "not a regular file"}},
                   {"a FIFO", {"fifo", "", "not a regular file"}},
                   {"a directory", {"directory", "", "is a directory"}},
                   {"17 MiB", {"large", "", "larger than 16 MiB"}},
                   {"700,000 keys in one object", {"wide", "/task", "has more than 10000 keys"}}}) {
    TemporaryDir dir;
    std::string path = row.kind;
    auto write = [&](const std::string& text) {
        path = dir.filePath("scene.json");
        std::ofstream(path, std::ios::binary) << text;
    };
    const size_t deep = 100000;
    if (row.kind == "deep arrays")
        write("{\"format_version\": 1, \"joints\": [{\"origin\": " + std::string(deep, '[') +
              std::string(deep, ']') + "}]}");
    else if (row.kind == "deep objects") {
        std::string t = "{\"format_version\": 1, \"task\": ";
        for (size_t k = 0; k < deep; ++k) t += "{\"x\": ";
        write(t + "1" + std::string(deep + 1, '}') + "}");
    } else if (row.kind == "fifo") {
        path = dir.filePath("fifo.json");
        VERIFY(::mkfifo(path.c_str(), 0600) == 0);
    } else if (row.kind == "directory") {
        path = dir.path();
    } else if (row.kind == "wide") { // took the parser 9 minutes, a 10 MB file
        std::string t = "{\"format_version\": 1, \"task\": {";
        for (size_t k = 0; k < 700000; ++k) t += (k ? ",\"k" : "\"k") + std::to_string(k) + "\": 1";
        write(t + "}}");
    } else if (row.kind == "large") {
        write("{\"format_version\": 1, \"name\": \"" + std::string(17u << 20, 'x') + "\"}");
    }
    Stopwatch t;
    try {
        readSceneFile(path);
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(namesIssue(e, row.pointer, row.message, true), e.what());
    }
    VERIFY2(t.seconds() < 2.0, str(t.seconds(), " s"));
}

// A scene is read by its size: a 2 KB file must not cost the 16 MiB that bound a file's size
// (a zero-filled buffer of the limit once took a quarter of a default solve and set every
// run's peak memory). The peak resident memory of this process (VmHWM, reset through
// /proc/self/clear_refs) rises by less than 2 MiB while the bundled scene is read.
namespace {
long residentPeakKiB() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
    return -1;
}
} // namespace

MAXLOAD_TEST(sceneReadBySize) {
    {
        std::ofstream reset("/proc/self/clear_refs");
        if (!reset) SKIP("no /proc/self/clear_refs to reset the peak resident memory");
        reset << "5";
    }
    const long before = residentPeakKiB();
    if (before < 0) SKIP("no VmHWM in /proc/self/status");
    const Json doc = readSceneFile(scenePath("puma_tracked.json"));
    const long after = residentPeakKiB();
    VERIFY(doc.contains("joints"));
    VERIFY2(after - before < 2048, str("the peak rose by ", after - before, " KiB"));
}

MAXLOAD_TEST(hugeNumbers) {
    // nlohmann-json refuses numbers beyond a double with out_of_range, not parse_error.
    try {
        parseSceneText("{\"format_version\": 1, \"x\": 1e999}");
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(std::string(e.what()).find("invalid JSON") != std::string::npos, e.what());
    }
    Json doc = paperDocument();
    try {
        applyOverride(doc, "task.duration", "1e999");
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(e.issues().front().pointer == "/task/duration", e.what());
    }
}

// Numbers that once reached the engine unchecked: each in its physically meaningful range,
// refused at its own pointer with the range in the message.
namespace {
struct AbsurdNumbersRefusedRow {
    std::string scene;
    std::string path;
    std::string value;
    std::string pointer;
    std::string message;
};
std::vector<Named<AbsurdNumbersRefusedRow>> absurdNumbersRefusedRows() {
    std::vector<Named<AbsurdNumbersRefusedRow>> rows;
    const std::string d = "puma_tracked.json", o = "puma_tracked_obstacle.json";
    rows.push_back({"K1 = 1e-9",
                    {d, "joints.theta1.motor.K1", "1e-9", "/joints/1/motor/K1",
                     "must be within 0.001 to 1000000 N·m (N for a prismatic joint) "
                     "(got 1e-09)"}});
    rows.push_back({"K2 = 1e18",
                    {d, "joints.theta1.motor.K2", "1e18", "/joints/1/motor/K2",
                     "must be within 0 to 1000000 N·m·s/rad (N·s/m) (got 1e+18)"}});
    rows.push_back({"tool point at 1e300",
                    {d, "tool.point", "[0, 0, 1e300]", "/tool/point/2",
                     "must be within -1000 to 1000 m (got 1e+300)"}});
    rows.push_back({"capsule end at 1e300",
                    {o, "geometry.links.1.to", "[0, 0, 1e300]", "/geometry/links/1/to/2",
                     "must be within -1000 to 1000 m"}});
    rows.push_back({"mass 1e9 kg",
                    {d, "joints.theta1.body.mass", "1e9", "/joints/1/body/mass",
                     "must be within 1e-06 to 1000000 kg"}});
    rows.push_back({"inertia 1e300",
                    {d, "joints.theta1.body.inertia", "[[1e300,0,0],[0,1,0],[0,0,1]]",
                     "/joints/1/body/inertia/0/0", "kg·m^2 (got 1e+300)"}});
    rows.push_back({"gravity 1e300", {d, "gravity", "[0, 0, -1e300]", "/gravity/2", "m/s^2"}});
    rows.push_back({"joint limit 1e300",
                    {d, "joints.theta1.limits.upper", "1e300", "/joints/1/limits/upper",
                     "rad (m) (got 1e+300)"}});
    rows.push_back({"initial_radius 1e300",
                    {d, "solver.initial_radius", "1e300", "/solver/initial_radius",
                     "must be within 1e-09 to 1000"}});
    rows.push_back({"lp_time_limit 1e300",
                    {d, "solver.lp_time_limit", "1e300", "/solver/lp_time_limit", "to 86400 s"}});
    rows.push_back({"stop_defect 1e-300",
                    {d, "solver.stop_defect", "1e-300", "/solver/stop_defect",
                     "must be within 1e-15 to 1000"}});
    rows.push_back(
        {"max_load 1e300", {d, "task.max_load", "1e300", "/task/max_load", "to 1000000 kg"}});
    rows.push_back({"box half extent 1e300",
                    {o, "geometry.obstacles.0.half_extents", "[1e300, 1, 1]",
                     "/geometry/obstacles/0/half_extents/0", "must be within -1000 to 1000 m"}});
    rows.push_back(
        {"clearance 1e3",
         {o, "geometry.clearance", "1000", "/geometry/clearance", "must be within 0 to 10 m"}});
    rows.push_back(
        {"seed 1e300",
         {d, "task.branch.seed.theta1", "1e300", "/task/branch/seed/theta1", "rad (m)"}});
    return rows;
}
} // namespace

MAXLOAD_DATA_TEST(absurdNumbersRefused, AbsurdNumbersRefusedRow, (absurdNumbersRefusedRows())) {
    Json doc = readSceneFile(scenePath(row.scene));
    applyOverride(doc, row.path, row.value);
    const auto e = refusal(doc);
    VERIFY2(e, "the scene was accepted");
    VERIFY2(namesIssue(*e, row.pointer, row.message), e->what());
    COMPARE(e->issues().size(), size_t(1)); // that number alone
}

// A repeated joint name is reported once per joint with the first holder; 3,004 joints are
// one error, not a dozen "used twice" and a joint count the file does not have.
MAXLOAD_TEST(repeatedNamesOnce) {
    Json doc = defaultDocument();
    doc["joints"][2]["name"] = "theta0";
    doc["joints"][3]["name"] = "theta0";
    const auto e = refusal(doc);
    VERIFY2(e, "the scene was accepted");
    VERIFY2(namesIssue(*e, "/joints/2/name", "is used twice (also by /joints/0)"), e->what());
    VERIFY2(namesIssue(*e, "/joints/3/name", "is used twice (also by /joints/0)"), e->what());
    int twice = 0;
    for (const auto& is : e->issues()) twice += is.message.find("used twice") != std::string::npos;
    COMPARE(twice, 2);
    Json many = defaultDocument();
    const Json joints = many["joints"];
    for (int k = 0; many["joints"].size() < 3004; ++k) many["joints"].push_back(joints[k % 4]);
    const auto tooMany = refusal(many);
    VERIFY2(tooMany, "the scene was accepted");
    COMPARE(tooMany->issues().size(), size_t(1));
    VERIFY2(namesIssue(*tooMany, "/joints", "has 3004 joints; at most 16 are supported"),
            tooMany->what());
}

// A --set value (or a table cell) nested 100,000 deep is refused as a file would be, at the
// field it was meant for.
MAXLOAD_TEST(deepOverrideRefused) {
    Json doc = defaultDocument();
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    try {
        applyOverride(doc, "task.x", deep);
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(namesIssue(e, "/task/x/0/0", "nested deeper than 64 levels", true), e.what());
    }
    VERIFY(!doc["task"].contains("x") || doc["task"]["x"].is_null()); // nothing half-set
    COMPARE(parseSceneValue("[1, 2, 3]", "/task/start"), Json::parse("[1, 2, 3]"));
}

// Inputs that once crashed the loader (found in review): each must be a clear error.
MAXLOAD_TEST(hostileInputs) {
    auto rejects = [](const Json& doc, const std::string& pointer) {
        try {
            scenarioFromJson(doc);
        } catch (const ScenarioError& e) {
            for (const auto& is : e.issues())
                if (is.pointer == pointer) return true;
            INFOF("%s", e.what());
        }
        return false;
    };
    Json doc = paperDocument();
    doc["joints"] = Json::array(); // no joints, but redundancy functions
    VERIFY(rejects(doc, "/joints"));
    doc["joints"] = 5;
    VERIFY(rejects(doc, "/joints"));
    doc = paperDocument();
    try {
        applyOverride(doc, "joints.99999999999999999999999.motor.K1", "1");
        FAIL("accepted");
    } catch (const ScenarioError& e) {
        VERIFY2(std::string(e.what()).find("has no element") != std::string::npos, e.what());
    }
    doc["task"]["duration"] = std::string(100000, '-') + "2.4"; // a deep unary chain
    VERIFY(rejects(doc, "/task/duration"));
    doc["task"]["duration"] = std::string(100000, '(') + "2.4" + std::string(100000, ')');
    VERIFY(rejects(doc, "/task/duration"));
    doc = paperDocument();
    doc["task"]["points"] = 1e10;
    VERIFY(rejects(doc, "/task/points"));
    doc = paperDocument();
    doc["solver"]["lp"] = "condensed";
    doc["task"]["points"] = 5000; // dense rows: refused, not an out-of-memory crash
    VERIFY(rejects(doc, "/solver/lp"));
}

MAXLOAD_TEST(allErrorsReported) {
    Json doc = paperDocument();
    applyOverride(doc, "joints.theta0.motor.K1", "-1");
    applyOverride(doc, "task.duration", "-1");
    applyOverride(doc, "joints.x_b.body.mass", "0");
    const auto e = refusal(doc);
    VERIFY2(e, "the scene was accepted");
    COMPARE(e->issues().size(), size_t(3));
}

// The "base" section names the base; without it the tree implies one. Its mistakes are named
// by pointer.
MAXLOAD_TEST(baseSection) {
    Json doc = defaultDocument();
    const Scenario implied = scenarioFromJson(doc).scenario;
    doc["base"] = Json::parse(R"({"kind": "rail", "joints": ["x_b"]})");
    const Scenario rail = scenarioFromJson(doc).scenario;
    VERIFY(rail.model.base().kind == BaseKind::Rail);
    COMPARE(rail.model.base().joints, implied.model.base().joints);
    doc["base"] = Json::parse(R"({"kind": "fixed"})"); // the track's joint is then the arm's
    const Scenario fixed = scenarioFromJson(doc).scenario;
    VERIFY(fixed.model.base().kind == BaseKind::Fixed && fixed.model.base().joints.empty());
    const std::pair<const char*, std::pair<const char*, const char*>> bad[] = {
        {R"({"kind": "hovercraft", "joints": ["x_b"]})", {"/base/kind", "must be \"rail\""}},
        {R"({"kind": "rail", "joints": ["theta0"]})", {"/base/joints/0", "is revolute"}},
        {R"({"kind": "rail", "joints": ["track"]})", {"/base/joints/0", "no joint named 'track'"}},
        {R"({"kind": "rail", "joints": ["x_b", "x_b"]})", {"/base/joints/1", "named twice"}},
        {R"({"kind": "rail", "joints": []})", {"/base/joints", "non-empty array"}},
        {R"({"kind": "rail"})", {"/base/joints", "is missing"}},
        {R"({"kind": "fixed", "joints": ["x_b"]})", {"/base/joints", "has no joints"}},
        {R"([1, 2])", {"/base", "must be an object"}},
    };
    for (const auto& [text, expected] : bad) {
        doc["base"] = Json::parse(text);
        const auto e = refusal(doc);
        VERIFY2(e && namesIssue(*e, expected.first, expected.second),
                str(text, ": ", e ? e->what() : "accepted"));
    }
    // a rail joint that rides on the arm
    doc = defaultDocument();
    doc["joints"][3]["parent"] = "theta0", doc["joints"][0]["parent"] = nullptr;
    doc["base"] = Json::parse(R"({"kind": "rail", "joints": ["x_b"]})");
    const auto e = refusal(doc);
    VERIFY2(e && namesIssue(*e, "/base/joints/0", "rides on 'theta0'"), e ? e->what() : "accepted");
}

namespace {
/// An edit "POINTER=JSON" of a document and the issue it must be refused with: its pointer and
/// a part of its message.
using RefusedEdit = std::pair<const char*, std::pair<const char*, const char*>>;
template <size_t N> void expectRefusals(const Json& good, const RefusedEdit (&bad)[N]) {
    for (const auto& [edit, expected] : bad) {
        Json doc = good;
        const std::string e = edit;
        const auto eq = e.find('=');
        doc[Json::json_pointer(e.substr(0, eq))] = Json::parse(e.substr(eq + 1));
        const auto err = refusal(doc);
        VERIFY2(err && namesIssue(*err, expected.first, expected.second),
                str(edit, ": ", err ? err->what() : "accepted"));
    }
}
} // namespace

// A differential drive (scenes/puma_diffdrive.json): its wheels, motors and casters are read;
// each bad value is refused at its pointer.
MAXLOAD_TEST(differentialDriveSection) {
    std::ifstream in(scenePath("puma_diffdrive.json"));
    const Json good = Json::parse(in);
    const Scenario sc = scenarioFromJson(good).scenario;
    const BaseDescription& b = sc.model.base();
    VERIFY(b.kind == BaseKind::DifferentialDrive);
    COMPARE(b.joints, (std::vector<int>{0, 1, 2}));
    COMPARE(b.drive.wheelRadius, 0.1);
    COMPARE(b.drive.trackWidth, 0.5);
    COMPARE(b.drive.axleOffset, 0.25);
    COMPARE(b.drive.leftMotor.K1, 20.0);
    COMPARE(b.drive.rightMotor.K2, 0.5);
    COMPARE(b.drive.casters.size(), size_t(1));
    COMPARE(b.drive.slipTolerance, 5e-5);
    COMPARE(sc.model.actuators().count(), 5);
    // the support polygon: the two wheels' contacts and the caster
    const auto hull =
        convexHull({b.drive.wheelContact(0), b.drive.wheelContact(1), b.drive.casters[0]});
    COMPARE(hull.size(), size_t(3));
    VERIFY(std::fabs(polygonArea(hull) - 0.5 * 0.5 * 0.7) < 1e-15);
    const RefusedEdit bad[] = {
        {"/base/wheel_radius=0", {"/base/wheel_radius", "must be > 0 (got 0 m)"}},
        {"/base/track_width=0", {"/base/track_width", "must be > 0 (got 0 m)"}},
        {"/base/wheel_radius=-0.1", {"/base/wheel_radius", "must be > 0"}},
        {"/base/casters=[[-0.25, 0.1]]", {"/base/casters", "leave no support polygon"}},
        {"/base/casters=[]", {"/base/casters", "non-empty array"}},
        {"/base/casters=[[0.4]]", {"/base/casters/0", "must be [x, y]"}},
        {"/base/wheel_inertia=-1", {"/base/wheel_inertia", "must be >= 0"}},
        {"/base/wheel_motor/K1=0", {"/base/wheel_motor/K1", "must be > 0"}},
        {"/base/slip_tolerance=0", {"/base/slip_tolerance", "must be > 0 m/s, or null"}},
        {"/base/joints=[\"x_b\", \"y_b\"]", {"/base/joints", "three pose joints"}},
        {"/base/joints=[\"y_b\", \"x_b\", \"phi_b\"]",
         {"/base/joints/0", "must stand at the root"}},
        {"/joints/1/axis=[1, 0, 0]", {"/base/joints/1", "must slide along world y"}},
        {"/joints/2/origin=[0.1, 0, 0]", {"/base/joints/2", "zero origin"}},
        {"/joints/2/motor={\"K1\": 5, \"K2\": 0}", {"/joints/2/motor", "has no motor"}},
        {"/redundancy/1/prescribes=\"phi_b\"",
         {"/redundancy/1/prescribes", "not x_b, y_b or phi_b"}},
    };
    expectRefusals(good, bad);
    // an arm joint without its motor: required as before
    Json doc = good;
    doc["joints"][4].erase("motor");
    const auto err = refusal(doc);
    VERIFY2(err && namesIssue(*err, "/joints/4/motor", "is missing"),
            err ? err->what() : "accepted");
    // null: no rows between the nodes
    doc = good;
    doc["base"]["slip_tolerance"] = nullptr;
    COMPARE(scenarioFromJson(doc).scenario.model.base().drive.slipTolerance, 0.0);
}

// The stability section: a differential drive's polygon defaults to its contacts, a rail needs
// its own; bad values are refused at their pointers, and a polygon that does not hold the robot
// at rest at the start is refused before any LP.
MAXLOAD_TEST(stabilitySection) {
    std::ifstream in(scenePath("puma_diffdrive_tipover.json"));
    const Json good = Json::parse(in);
    const Scenario sc = scenarioFromJson(good).scenario;
    VERIFY(sc.stability.enabled && sc.stability.margin == 0.02 && !sc.stability.known());
    COMPARE(basePolygon(sc).size(), size_t(4));
    const RefusedEdit bad[] = {
        {"/stability/margin=-0.01", {"/stability/margin", "must be >= 0"}},
        {"/stability/polygon=[[0, 0], [1, 0], [2, 0]]", {"/stability/polygon", "span no polygon"}},
        {"/stability/polygon=[[0, 0], [1, 0]]", {"/stability/polygon", "three or more"}},
        {"/stability/enabled=1", {"/stability/enabled", "must be true or false"}},
    };
    expectRefusals(good, bad);
    // a rail has no contacts to default to
    Json rail = defaultDocument();
    rail["stability"] = Json::parse(R"({"margin": 0.01})");
    const auto err = refusal(rail);
    VERIFY2(err && namesIssue(*err, "/stability/polygon", "is missing"), err ? err->what() : "");
    // a polygon the robot at rest stands outside of: refused when the task is set up
    Json doc = good;
    doc["stability"]["polygon"] = Json::parse("[[1, 1], [2, 1], [2, 2], [1, 2]]");
    const Scenario far = scenarioFromJson(doc).scenario;
    const InitialOutcome o = tryInitialTrajectory(far);
    VERIFY(!o.trajectory);
    VERIFY2(!o.issues.empty() && o.issues.front().pointer == "/stability/polygon" &&
                o.issues.front().message.find("does not hold the robot at rest") !=
                    std::string::npos,
            o.issues.empty() ? "none" : o.issues.front().message);
}

namespace {
std::optional<ScenarioError> conversionRefusal(const Json& doc, bool toWheels) {
    try {
        toWheels ? toDifferentialDrive(doc) : toRail(doc);
    } catch (const ScenarioError& e) {
        return e;
    }
    return std::nullopt;
}
} // namespace

// The Base editor's kind change: the rail's slide put on wheels and back, each a valid scene
// whose joints, bodies and functions are what docs/scene-format.md says; the wheels' motors
// and the rail's equivalent hold the same force window on a straight line.
MAXLOAD_TEST(baseKindConversion) {
    const Json rail = defaultDocument();
    const BaseConversion wheels = toDifferentialDrive(rail);
    const Scenario w = scenarioFromJson(wheels.doc).scenario;
    const Scenario r0 = scenarioFromJson(rail).scenario;
    COMPARE(w.model.base().kind, BaseKind::DifferentialDrive);
    COMPARE(w.model.dof(), r0.model.dof() + 2);
    const int phi = w.model.jointIndex("phi_b");
    VERIFY(phi >= 0 && w.model.joint(phi).body.mass == 21.0); // the carriage is the chassis
    COMPARE(w.model.joint(w.model.jointIndex("theta0")).parent, phi);
    COMPARE(w.model.redundancy().size(), size_t(2));
    COMPARE(w.model.redundancy()[1].name, std::string("hold_theta0"));
    COMPARE(w.model.redundancy()[1].prescribed, w.model.jointIndex("theta0"));
    COMPARE(w.task.redundancyStart[1], 4.1); // the seed of theta0
    COMPARE(w.task.redundancyEnd[1], 4.1);
    COMPARE(w.task.ikSeed(w.model.jointIndex("x_b")), 0.37); // the slide's seed along x
    VERIFY(!wheels.doc["task"]["branch"].contains("det_sign"));
    VERIFY(wheels.notes.size() >= 3);
    // the scene on wheels starts: its initial trajectory is built
    const InitialOutcome o = tryInitialTrajectory(w);
    VERIFY2(o.trajectory, o.issues.empty() ? "" : o.issues.front().text());
    // and back: the arm on a rail along x with the wheels' straight-line motor
    const BaseConversion back = toRail(wheels.doc);
    const Scenario r1 = scenarioFromJson(back.doc).scenario;
    COMPARE(r1.model.dof(), r0.model.dof());
    COMPARE(r1.model.base().kind, BaseKind::Rail);
    COMPARE(r1.model.redundancy().size(), size_t(1));
    COMPARE(r1.model.redundancy()[0].name, std::string("beta"));
    for (int i = 0; i < r0.model.dof(); ++i) {
        const Joint &a = r0.model.joint(i), &b = r1.model.joint(r1.model.jointIndex(a.name));
        VERIFY2(a.body.mass == b.body.mass && a.origin == b.origin && a.axis == b.axis,
                a.name.c_str());
    }
    const int xb = r1.model.jointIndex("x_b");
    COMPARE(r1.model.joint(xb).motor.K1, 2 * 20.0 / 0.1);
    COMPARE(r1.model.joint(xb).motor.K2, 2 * 0.5 / (0.1 * 0.1));
    // the straight-line equivalence: at speed v the rail's force window is the two wheels'
    // torque windows at wheel speed v / r, over r (reserve and all)
    const Scenario d = loadScenarioFile(scenePath("puma_diffdrive.json")).scenario;
    const Scenario dr =
        scenarioFromJson(toRail(readSceneFile(scenePath("puma_diffdrive.json"))).doc).scenario;
    const double rw = d.model.base().drive.wheelRadius;
    const int slide = dr.model.actuatorOfJoint(dr.model.jointIndex("x_b"));
    for (double v : {-0.8, 0.0, 0.3, 1.2}) {
        const TorqueWindow F = planWindow(dr, slide, v);
        const TorqueWindow L = planWindow(d, 0, v / rw), R = planWindow(d, 1, v / rw);
        VERIFY2(std::abs(F.upper - (L.upper + R.upper) / rw) <= 1e-12 * std::abs(F.upper),
                str("upper at v = ", v, ": ", F.upper, " vs ", (L.upper + R.upper) / rw).c_str());
        VERIFY2(std::abs(F.lower - (L.lower + R.lower) / rw) <= 1e-12 * std::abs(F.lower),
                str("lower at v = ", v, ": ", F.lower, " vs ", (L.lower + R.lower) / rw).c_str());
    }
    // puma_diffdrive's constant arm_yaw is the function a rail does not need
    COMPARE(dr.model.redundancy().size(), size_t(1));
    COMPARE(dr.model.redundancy()[0].name, std::string("beta"));
    // a stability section keeps the wheels' and casters' hull for the carriage
    const Json tip = readSceneFile(scenePath("puma_diffdrive_tipover.json"));
    const Scenario t = scenarioFromJson(tip).scenario;
    const Scenario tr = scenarioFromJson(toRail(tip).doc).scenario;
    COMPARE(tr.stability.polygon.size(), basePolygon(t).size());
    for (size_t k = 0; k < basePolygon(t).size(); ++k)
        VERIFY((tr.stability.polygon[k] - basePolygon(t)[k]).norm() < 1e-15);
}

MAXLOAD_TEST(baseKindConversionRefusals) {
    const Json rail = defaultDocument();
    auto refusedAt = [](const std::optional<ScenarioError>& e, const char* ptr, const char* text) {
        return e && namesIssue(*e, ptr, text);
    };
    auto e = conversionRefusal(rail, false);
    VERIFY2(refusedAt(e, "/base/kind", "not a differential drive"), e ? e->what() : "accepted");
    e = conversionRefusal(toDifferentialDrive(rail).doc, true);
    VERIFY2(refusedAt(e, "/base/kind", "already"), e ? e->what() : "accepted");
    Json fixed = rail; // the arm alone, bolted to the floor
    fixed["base"] = Json::parse(R"({"kind": "fixed"})");
    e = conversionRefusal(fixed, true);
    VERIFY2(e, "a fixed base put on wheels");
    Json offset = rail;
    for (auto& j : offset["joints"])
        if (j["name"] == "x_b") j["origin"] = Json::parse("[0, 0, 0.1]");
    e = conversionRefusal(offset, true);
    VERIFY2(refusedAt(e, "/joints/3", "origin or a rotation"), e ? e->what() : "accepted");
    Json bad = rail;
    bad["task"]["duration"] = -1;
    e = conversionRefusal(bad, true);
    VERIFY2(refusedAt(e, "/task/duration", ""), e ? e->what() : "accepted");
}

// The scene's change in words (scene/SceneDiff.h): an array element by its name, old and new
// values; an added and a removed key; equal documents: nothing.
MAXLOAD_TEST(sceneChangesInWords) {
    const Json before = readSceneDocument(scenePath("puma_tracked.json")).doc;
    Json after = before;
    COMPARE(sceneChanges(before, after).size(), size_t(0));
    after["joints"][1]["motor"]["K1"] = 33.0;
    after["task"]["duration"] = 2.0;
    after["solver"]["note"] = "tried";
    after["task"].erase("end_tolerance");
    const std::vector<std::string> c = sceneChanges(before, after);
    auto has = [&](const std::string& line) {
        return std::find(c.begin(), c.end(), line) != c.end();
    };
    VERIFY2(has("joints.theta1.motor.K1: 30.0 -> 33.0"), c.empty() ? "" : c.front());
    VERIFY(has("task.duration: 2.4 -> 2.0"));
    VERIFY(has("solver.note: added (tried)"));
    VERIFY(has("task.end_tolerance: removed"));
    COMPARE(c.size(), size_t(4));
    // array elements by their names: the first of two removed is that one, not a rename of
    // the other; one added is named; a name with '/' and '~' (JSON Pointer's escapes) kept
    Json two = before, one = before;
    two["geometry"]["obstacles"] = Json::array(
        {{{"name", "crate"}, {"shape", "box"}}, {{"name", "shelf/top~1"}, {"shape", "box"}}});
    one["geometry"]["obstacles"] = Json::array({{{"name", "shelf/top~1"}, {"shape", "box"}}});
    COMPARE(sceneChanges(two, one), std::vector<std::string>{"geometry.obstacles.crate: removed"});
    const std::vector<std::string> added = sceneChanges(one, two);
    COMPARE(added.size(), size_t(1));
    VERIFY2(added.front().rfind("geometry.obstacles.crate: added (", 0) == 0, added.front());
    two["geometry"]["obstacles"][1]["shape"] = "sphere";
    const std::vector<std::string> both = sceneChanges(one, two);
    VERIFY(std::find(both.begin(), both.end(),
                     "geometry.obstacles.shelf/top~1.shape: box -> sphere") != both.end());
}

MAXLOAD_TEST_MAIN("TstScene")
