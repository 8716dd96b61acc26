// The runner of the engine's suites (CoreTest.h) checked on itself: a failed check ends its test
// with the check as written, its values and its place; a passing one does nothing; data tests
// run once per row under the row's name; values print as a reader needs them.

#include "CoreTest.h"

#include <algorithm>
#include <stdexcept>

using namespace maxload::test;

namespace {
enum class Colour { Red = 2 };

/// The message a failed check throws, or "" when the check passed.
template <class F> std::string failureOf(F check) {
    try {
        check();
    } catch (const CheckFailed& f) {
        return f.message;
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

struct Square {
    int n, square;
};
std::vector<Named<Square>> squares() {
    return {{"two", {2, 4}}, {"three", {3, 9}}};
}
int rowsRun = 0;
} // namespace

MAXLOAD_TEST(passingChecksDoNothing) {
    COMPARE(failureOf([] { VERIFY(1 + 1 == 2); }), std::string());
    COMPARE(failureOf([] { COMPARE(2.5, 2.5); }), std::string());
    COMPARE(failureOf([] { VERIFY2(true, "never shown"); }), std::string());
}

MAXLOAD_TEST(failedVerifySaysWhatAndWhere) {
    const std::string m = failureOf([] { VERIFY(1 + 1 == 3); });
    VERIFY2(contains(m, "'1 + 1 == 3' returned FALSE."), m);
    VERIFY2(contains(m, "tst_coretest.cpp("), m);
    const std::string m2 = failureOf([] { VERIFY2(false, str("residual ", 1e-3)); });
    VERIFY2(contains(m2, "(residual 0.001)"), m2);
}

MAXLOAD_TEST(failedCompareShowsBothValues) {
    const std::string m = failureOf([] { COMPARE(0.1 + 0.2, 0.31); });
    VERIFY2(contains(m, "Actual   (0.1 + 0.2): 0.30000000000000004"), m);
    VERIFY2(contains(m, "Expected (0.31): 0.31"), m);
    const std::string v = failureOf([] {
        COMPARE((std::vector<int>{1, 2}), (std::vector<int>{1}));
    });
    VERIFY2(contains(v, "{1, 2}") && contains(v, "{1}"), v);
    const std::string e = failureOf([] { COMPARE(Colour::Red, Colour{3}); });
    VERIFY2(contains(e, "Actual   (Colour::Red): 2") && contains(e, "Expected (Colour{3}): 3"), e);
}

MAXLOAD_TEST(floatingPointCompareToTwelveDigits) {
    // as QtTest's QCOMPARE: equal to 12 significant digits passes, 0 equals only 0
    COMPARE(failureOf([] { COMPARE(0.1 + 0.2, 0.3 * (1 + 1e-13)); }), std::string());
    VERIFY(!failureOf([] { COMPARE(1.0, 1.0 + 1e-11); }).empty());
    VERIFY(!failureOf([] { COMPARE(0.0, 1e-300); }).empty());
    COMPARE(failureOf([] { COMPARE(0.0, -0.0); }), std::string());
}

MAXLOAD_TEST(failEndsTheTest) {
    bool after = false;
    const std::string m = failureOf([&] {
        FAIL("stop here");
        after = true;
    });
    VERIFY(contains(m, "stop here"));
    VERIFY(!after);
}

MAXLOAD_DATA_TEST(dataTestRunsPerRow, Square, (squares())) {
    COMPARE(row.n * row.n, row.square);
    ++rowsRun;
}

MAXLOAD_TEST(everyRowRanUnderItsName) {
    COMPARE(rowsRun, 2);
    std::vector<std::string> names;
    for (const auto& c : Registry::instance().cases) names.push_back(c.name);
    VERIFY(std::find(names.begin(), names.end(), "dataTestRunsPerRow:two") != names.end());
    VERIFY(std::find(names.begin(), names.end(), "dataTestRunsPerRow:three") != names.end());
}

// EXPECT_FAIL: the marked failure is XFAIL, a marked test that passes is XPASS (a failure, so
// that a figure reached is noticed), and the mark ends with its test.
MAXLOAD_TEST(expectedFailureMarks) {
    const CaseResult xfail = runCase({"marked", [] {
                                          EXPECT_FAIL("known: 1.08 of the reserve");
                                          VERIFY(1 + 1 == 3);
                                      }});
    VERIFY(xfail.outcome == Outcome::XFail);
    VERIFY2(contains(xfail.message, "'1 + 1 == 3' returned FALSE.") &&
                contains(xfail.message, "Expected: known: 1.08 of the reserve"),
            xfail.message);
    const CaseResult xpass = runCase({"marked, passes", [] { EXPECT_FAIL("known"); }});
    VERIFY(xpass.outcome == Outcome::XPass);
    VERIFY2(contains(xpass.message, "remove the mark"), xpass.message);
    const CaseResult plain = runCase({"unmarked", [] { VERIFY(false); }});
    VERIFY(plain.outcome == Outcome::Fail);
    COMPARE(runCase({"passes", [] {}}).outcome, Outcome::Pass);
    Registry::instance().current = "expectedFailureMarks"; // (runCase moved it)
}

MAXLOAD_TEST_MAIN("TstCoreTest")
