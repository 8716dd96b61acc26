#pragma once
// The engine's test runner, with no Qt: a suite built on it compiles and runs in the headless
// build (-DMAXLOAD_GUI=OFF) as in the full one. It follows QtTest's habits:
// - a suite is its test functions, run in the order they are written;
// - a data-driven test runs once per named row;
// - a failed check ends its test (the rest of the suite goes on) and says where and why:
//   the file and line, the check as written and, for COMPARE, both values;
// - the exit status is the number of failed tests (0: all passed), for CTest.
//
//     MAXLOAD_TEST(forwardKinematics) { VERIFY(error < 1e-14); }
//     MAXLOAD_DATA_TEST(poses, Pose, {{"start", {q0}}, {"goal", {q1}}}) { VERIFY(ok(row.q)); }
//     MAXLOAD_DATA_TEST(grid, Pose, (posesOnAGrid())) { ... }
//     MAXLOAD_TEST_MAIN("TstSuite")
//
// EXPECT_FAIL("why, with the number") before a check marks the rest of a test as a known
// shortfall: its failure is XFAIL (passed), its passing XPASS (failed).
//
// The rows: a braced list of {name, row}, or in parentheses an expression that gives a
// std::vector<maxload::test::Named<Pose>>; the test sees its row as `row`. Command line: test names
// to run only those (a data test's rows as name:row), or -functions to list them.

#include <cstdarg>
#include <cstdio>
#include <exception>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace maxload::test {

/// A row of a data-driven test: its name (as the report shows it) and its values.
template <class Row> struct Named {
    std::string name;
    Row row;
};

/// Thrown by a failed check: it ends the test.
struct CheckFailed {
    std::string message;
};
/// Thrown by SKIP: the test ends, neither passed nor failed.
struct Skipped {
    std::string reason;
};

/// Everything streamed into one string, numbers to 17 significant digits.
template <class... Args> std::string str(const Args&... args) {
    std::ostringstream o;
    o << std::setprecision(std::numeric_limits<double>::max_digits10);
    (o << ... << args);
    return o.str();
}

/// A value as a failed COMPARE shows it: streamed where it can be, an enum as its number.
template <class T> std::string show(const T& v) {
    if constexpr (std::is_enum_v<T>)
        return str(static_cast<long long>(v));
    else if constexpr (requires(std::ostream & o) { o << v; })
        return str(v);
    else if constexpr (requires {
                           v.size();
                           v.begin();
                       }) {
        std::string s = "{";
        for (const auto& e : v) s += (s.size() > 1 ? ", " : "") + show(e);
        return s + "}";
    } else
        return "(a value that cannot be printed)";
}

/// QString::arg's way: "%1" ... "%9" in `format` replaced by the arguments, streamed.
template <class... Args> std::string argf(std::string format, const Args&... args) {
    const std::vector<std::string> values{str(args)...};
    std::string out;
    for (size_t i = 0; i < format.size(); ++i) {
        const char c = format[i];
        if (c == '%' && i + 1 < format.size() && format[i + 1] >= '1' && format[i + 1] <= '9' &&
            static_cast<size_t>(format[i + 1] - '1') < values.size()) {
            out += values[static_cast<size_t>(format[i + 1] - '1')];
            ++i;
        } else
            out += c;
    }
    return out;
}

/// COMPARE's equality: ==, except for two floating-point values, which QtTest's QCOMPARE
/// compares to 12 significant digits (qFuzzyCompare: |a - b| * 1e12 <= min(|a|, |b|), and 0 only
/// to 0); a tolerance of its own a test states with VERIFY.
template <class A, class B> bool same(const A& a, const B& b) {
    if constexpr (std::is_floating_point_v<A> && std::is_floating_point_v<B>) {
        const double x = static_cast<double>(a), y = static_cast<double>(b);
        if (x == y) return true;
        if (x == 0.0 || y == 0.0) return false;
        const double ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
        const double d = x - y < 0 ? y - x : x - y;
        return d * 1e12 <= (ax < ay ? ax : ay);
    } else
        return a == b;
}

[[noreturn]] inline void fail(const char* file, int line, const std::string& what) {
    throw CheckFailed{what + "\n   Loc: [" + file + "(" + std::to_string(line) + ")]"};
}

struct Registry {
    struct Case {
        std::string name;
        std::function<void()> run;
    };
    std::vector<Case> cases;
    std::string current; ///< the running test's name, for INFO
    /// EXPECT_FAIL's reason for the running test ("": none): its next failed check ends it as
    /// an expected failure (XFAIL, counted as passed); ending without one is XPASS, a failure,
    /// so that a figure reached is noticed and the mark removed. QtTest's QEXPECT_FAIL, Abort.
    std::string expectedFailure;
    static Registry& instance() {
        static Registry r;
        return r;
    }
};

inline bool registerTest(const char* name, void (*fn)()) {
    Registry::instance().cases.push_back({name, fn});
    return true;
}

template <class Row, class Rows>
bool registerDataTest(const char* name, void (*fn)(const Row&), Rows rows) {
    for (auto& r : rows())
        Registry::instance().cases.push_back(
            {std::string(name) + ":" + r.name, [fn, row = std::move(r.row)] { fn(row); }});
    return true;
}

/// A line of information in the report under the running test, like qInfo.
template <class... Args> void info(const Args&... args) {
    std::printf("INFO   : %s: %s\n", Registry::instance().current.c_str(), str(args...).c_str());
}

/// A line of information in printf's format, checked by the compiler as printf's is.
__attribute__((format(printf, 1, 2))) inline void infof(const char* format, ...) {
    char buf[1024];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    info(buf);
}

/// How one test ended, and what it said.
enum class Outcome { Pass, Fail, Skip, XFail, XPass };
struct CaseResult {
    Outcome outcome = Outcome::Pass;
    std::string message;
};
inline CaseResult runCase(const Registry::Case& c) {
    auto& reg = Registry::instance();
    reg.current = c.name;
    reg.expectedFailure.clear();
    CaseResult r;
    try {
        c.run();
        if (!reg.expectedFailure.empty())
            r = {Outcome::XPass,
                 "passed, though marked: " + reg.expectedFailure + " (remove the mark)"};
    } catch (const CheckFailed& f) {
        r = reg.expectedFailure.empty()
                ? CaseResult{Outcome::Fail, f.message}
                : CaseResult{Outcome::XFail, f.message + "\n   Expected: " + reg.expectedFailure};
    } catch (const Skipped& s) {
        r = {Outcome::Skip, s.reason};
    } catch (const std::exception& e) {
        r = {Outcome::Fail, std::string("threw: ") + e.what()};
    }
    reg.expectedFailure.clear();
    return r;
}

/// Runs the registered tests (or those named on the command line); prints one line each and
/// the totals; returns the number that failed (an XPASS counts as failed, an XFAIL as passed).
inline int runAll(int argc, char** argv, const char* suite) {
    auto& reg = Registry::instance();
    std::vector<std::string> only(argv + 1, argv + argc);
    if (only.size() == 1 && only[0] == "-functions") {
        for (const auto& c : reg.cases) std::printf("%s\n", c.name.c_str());
        return 0;
    }
    auto selected = [&](const std::string& name) {
        if (only.empty()) return true;
        for (const auto& o : only)
            if (name == o || name.rfind(o + ":", 0) == 0) return true;
        return false;
    };
    int passed = 0, failed = 0, skipped = 0;
    std::printf("********* Start testing of %s *********\n", suite);
    for (const auto& c : reg.cases) {
        if (!selected(c.name)) continue;
        const CaseResult r = runCase(c);
        static const char* const tags[] = {
            "PASS   :", "FAIL!  :", "SKIP   :", "XFAIL  :", "XPASS  :"};
        std::printf("%s %s::%s%s%s\n", tags[static_cast<int>(r.outcome)], suite, c.name.c_str(),
                    r.message.empty() ? "" : " ", r.message.c_str());
        if (r.outcome == Outcome::Pass || r.outcome == Outcome::XFail) ++passed;
        if (r.outcome == Outcome::Fail || r.outcome == Outcome::XPass) ++failed;
        if (r.outcome == Outcome::Skip) ++skipped;
        std::fflush(stdout);
    }
    std::printf("Totals: %d passed, %d failed, %d skipped\n", passed, failed, skipped);
    std::printf("********* Finished testing of %s *********\n", suite);
    return failed > 125 ? 125 : failed;
}

} // namespace maxload::test

#define MAXLOAD_TEST(name)                                                                         \
    static void name();                                                                            \
    [[maybe_unused]] static const bool name##Registered =                                          \
        ::maxload::test::registerTest(#name, &name);                                               \
    static void name()

#define MAXLOAD_DATA_TEST(name, Row, ...)                                                          \
    static void name(const Row& row);                                                              \
    [[maybe_unused]] static const bool name##Registered = ::maxload::test::registerDataTest<Row>(  \
        #name, &name, [] { return std::vector<::maxload::test::Named<Row>> __VA_ARGS__; });        \
    static void name(const Row& row)

#define MAXLOAD_TEST_MAIN(suite)                                                                   \
    int main(int argc, char** argv) {                                                              \
        return ::maxload::test::runAll(argc, argv, suite);                                         \
    }

#define VERIFY(cond)                                                                               \
    do {                                                                                           \
        if (!(cond)) ::maxload::test::fail(__FILE__, __LINE__, "'" #cond "' returned FALSE.");     \
    } while (0)

#define VERIFY2(cond, message)                                                                     \
    do {                                                                                           \
        if (!(cond))                                                                               \
            ::maxload::test::fail(__FILE__, __LINE__,                                              \
                                  "'" #cond "' returned FALSE. (" + std::string(message) + ")");   \
    } while (0)

#define COMPARE(actual, expected)                                                                  \
    do {                                                                                           \
        const auto& actualValue = (actual);                                                        \
        const auto& expectedValue = (expected);                                                    \
        if (!::maxload::test::same(actualValue, expectedValue))                                    \
            ::maxload::test::fail(                                                                 \
                __FILE__, __LINE__,                                                                \
                "Compared values are not the same\n   Actual   (" #actual "): " +                  \
                    ::maxload::test::show(actualValue) +                                           \
                    "\n   Expected (" #expected "): " + ::maxload::test::show(expectedValue));     \
    } while (0)

#define VERIFY_THROWS(Exception, expression)                                                       \
    do {                                                                                           \
        bool thrown = false;                                                                       \
        try {                                                                                      \
            (void)(expression);                                                                    \
        } catch (const Exception&) {                                                               \
            thrown = true;                                                                         \
        }                                                                                          \
        if (!thrown)                                                                               \
            ::maxload::test::fail(__FILE__, __LINE__,                                              \
                                  "'" #expression "' did not throw " #Exception ".");              \
    } while (0)

#define FAIL(message) ::maxload::test::fail(__FILE__, __LINE__, std::string(message))
#define SKIP(reason)                                                                               \
    throw ::maxload::test::Skipped {                                                               \
        std::string(reason)                                                                        \
    }
/// The rest of the test is expected to fail a check, for `reason` (a figure not reached, with
/// its number): see Registry::expectedFailure.
#define EXPECT_FAIL(reason) ::maxload::test::Registry::instance().expectedFailure = (reason)
#define INFO(...) ::maxload::test::info(__VA_ARGS__)
#define INFOF(...) ::maxload::test::infof(__VA_ARGS__)
