// maxload-cli as a user runs it: the paper scene solves, and its CSV is checked column by
// column against the problem it claims to solve (torque windows, end state, Euler steps);
// bad input exits 2 naming the field; infeasible or capped runs exit 3 and still write results.

#include "TestSupport.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <csignal>
#include <fstream>
#include <numbers>
#include <sys/stat.h>

using namespace maxload::test;

namespace {
struct Run {
    int exitCode = -1;
    QString out, err;
};
Run runCli(const QStringList& args, int timeoutMs = 300000) {
    QProcess p;
    p.start(QString(MAXLOAD_CLI), args);
    p.waitForFinished(timeoutMs);
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}
QJsonObject readJson(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QJsonDocument::fromJson(f.readAll()).object()
                                       : QJsonObject();
}
QString paperScene() {
    return QString::fromStdString(scenePath("puma_tracked.json"));
}

struct Csv {
    QStringList header;
    std::vector<QStringList> rows;
    int col(const QString& name) const { return static_cast<int>(header.indexOf(name)); }
    double at(size_t row, const QString& name) const { return rows[row][col(name)].toDouble(); }
};
Csv readCsv(const QString& path) {
    QFile f(path);
    Csv c;
    if (!f.open(QIODevice::ReadOnly)) return c;
    const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
    c.header = lines.front().split(',');
    for (int i = 1; i < lines.size(); ++i) c.rows.push_back(lines[i].split(','));
    return c;
}
} // namespace

class TstCli : public QObject {
    Q_OBJECT
private slots:
    void help();
    void sceneSolves_data();
    void sceneSolves();
    void badInputExitsTwo_data();
    void badInputExitsTwo();
    void elbowSwitchExitsThree();
    void brokenUtf8NameStillWritesJson();
    void vectorArgumentsAsTyped();
    void iterationCapExitsThree();
    void hostileInputClearAndFast_data();
    void hostileInputClearAndFast();
    void absurdTaskOutputsFinite();
    void sigtermEndsWithinOneLp();
    void checkLpsAgreesWithClp_data();
    void checkLpsAgreesWithClp();
};

void TstCli::help() {
    const Run r = runCli({"--help"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("--set KEY=VALUE"));
    QVERIFY(r.out.contains("--lp condensed|sparse"));
}

// Both bundled scenes of the paper's task: the engineering defaults (trapezoidal, 5 % reserve,
// smoothed torques) and the paper's method (euler, no reserve, no smoothing).
void TstCli::sceneSolves_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<bool>("trapezoidal");
    QTest::addColumn<double>("reserve");
    QTest::addColumn<bool>("executable");
    QTest::newRow("defaults (puma_tracked.json)") << "puma_tracked.json" << true << 0.05 << true;
    QTest::newRow("paper's method (puma_tracked_paper.json)")
        << "puma_tracked_paper.json" << false << 0.0 << false;
}

void TstCli::sceneSolves() {
    QFETCH(QString, file);
    QFETCH(bool, trapezoidal);
    QFETCH(double, reserve);
    QFETCH(bool, executable);
    QTemporaryDir dir;
    const QString csv = dir.filePath("out.csv"), json = dir.filePath("out.json");
    const Run r = runCli({"solve", QString::fromStdString(scenePath(file.toUtf8().constData())),
                          "--json", json, "--csv", csv});
    QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
    QVERIFY(r.out.contains("result: converged"));
    QVERIFY(QRegularExpression("m_L = 3\\.\\d+ kg").match(r.out).hasMatch());

    // JSON summary
    QFile jf(json);
    QVERIFY(jf.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(jf.readAll()).object();
    for (const char* key :
         {"m_load_initial", "m_load", "converged", "iterations", "history",
          "limiting_joint_initial", "max_torque_violation_fine", "defect", "transcription",
          "torque_reserve", "torque_reversals", "tracking", "rk4_tip_error", "solve_seconds"})
        QVERIFY2(j.contains(key), key);
    QVERIFY(j["converged"].toBool());
    QCOMPARE(j["lp_fallbacks"].toInt(-1), 0); // every LP answered by the interior point
    QCOMPARE(j["transcription"].toString(), QString(trapezoidal ? "trapezoidal" : "euler"));
    QCOMPARE(j["torque_reserve"].toDouble(), reserve);
    QCOMPARE(j["limiting_joint_initial"].toString(), QString("theta1"));
    const double mL = j["m_load"].toDouble();
    QVERIFY(mL > 1.4 * j["m_load_initial"].toDouble());
    QVERIFY(j["history"].toArray().size() >= 2);
    QCOMPARE(j["history"].toArray().last().toDouble(), mL);
    QVERIFY(j["defect"].toDouble() <= 1e-10);
    QVERIFY(r.out.contains(QString::number(mL, 'f', 6)));
    const QJsonObject tr = j["tracking"].toObject();
    for (const char* key : {"executable", "max_deviation", "final_error", "saturated_fraction",
                            "saturated_fraction_per_joint"})
        QVERIFY2(tr.contains(key), key);
    QCOMPARE(tr["executable"].toBool(), executable);
    if (executable) {
        QVERIFY(tr["max_deviation"].toDouble() <= 5e-3);
        QVERIFY(tr["final_error"].toDouble() <= 2e-3);
        QVERIFY(j["torque_reversals"].toInt() <= 4);
    } else {
        QVERIFY(tr["max_deviation"].toDouble() > 5e-2);
    }
    const QJsonObject perJoint = tr["saturated_fraction_per_joint"].toObject();
    QCOMPARE(perJoint.keys(), (QStringList{"theta0", "theta1", "x_b"}));

    // CSV, column by column
    const Csv c = readCsv(csv);
    const QStringList joints{"theta0", "theta1", "theta2", "x_b"};
    QStringList expect{"t"};
    for (const auto& n : joints)
        expect << "q_" + n << "qd_" + n << "qdd_" + n << "tau_" + n << "tau_min_" + n
               << "tau_max_" + n;
    expect << "x_e"
           << "y_e"
           << "z_e"
           << "det_Ja"
           << "min_clearance";
    QCOMPARE(c.header, expect);
    const size_t m = 50;
    QCOMPARE(c.rows.size(), m + 1);
    const double h = 2.4 / 50;
    double defect = 0.0, window = 0.0;
    for (size_t j = 0; j <= m; ++j) {
        QCOMPARE(c.rows[j].size(), expect.size());
        QVERIFY(std::fabs(c.at(j, "t") - h * j) < 1e-12);
        for (const auto& n : joints) {
            if (j == m && !trapezoidal) {
                QVERIFY(c.rows[j][c.col("qdd_" + n)].isEmpty()); // no control at the last node
                QVERIFY(c.rows[j][c.col("tau_" + n)].isEmpty());
                continue;
            }
            // the CSV's window is the motor's; the plan keeps the reserve r K1 inside it
            const double tau = c.at(j, "tau_" + n), lo = c.at(j, "tau_min_" + n),
                         hi = c.at(j, "tau_max_" + n);
            const double margin = std::isfinite(hi - lo) ? reserve * (hi - lo) / 2 : 0.0;
            window = std::max(window, std::max(tau - (hi - margin), (lo + margin) - tau));
            if (j == m) continue;
            // the transcription's step, every joint
            auto step = [&](const QString& y, const QString& yd) {
                const double slope =
                    trapezoidal ? 0.5 * (c.at(j, yd + n) + c.at(j + 1, yd + n)) : c.at(j, yd + n);
                return std::fabs(c.at(j + 1, y + n) - c.at(j, y + n) - h * slope);
            };
            defect = std::max({defect, step("q_", "qd_"), step("qd_", "qdd_")});
        }
    }
    QVERIFY2(window <= 1e-9, qPrintable(QString("torque outside its window by %1").arg(window)));
    QVERIFY2(defect <= 1e-6, qPrintable(QString("defect %1").arg(defect)));
    // theta2 has no window (the paper leaves its torque unlimited): -inf, inf
    QVERIFY(std::isinf(c.at(0, "tau_max_theta2")));
    // end state: the goal at rest (scene tolerances are 0), start at rest at the start point
    QVERIFY(std::fabs(c.at(m, "x_e") - 1.30) < 1e-9 && std::fabs(c.at(m, "y_e") - 0.40) < 1e-9 &&
            std::fabs(c.at(m, "z_e") - 0.30) < 1e-9);
    QVERIFY(std::fabs(c.at(0, "x_e") - 0.50) < 1e-12 && std::fabs(c.at(0, "y_e") - 0.20) < 1e-12);
    for (const auto& n : joints) {
        QVERIFY(std::fabs(c.at(m, "qd_" + n)) <= 1e-9);
        QCOMPARE(c.at(0, "qd_" + n), 0.0);
    }
    QVERIFY(std::fabs(c.at(m, "q_theta2") - (2 * std::numbers::pi / 5 - std::numbers::pi)) < 1e-12);
    QVERIFY(std::fabs(c.at(m, "q_x_b") - 0.99098) < 1e-5);
}

void TstCli::badInputExitsTwo_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("message");
    QTest::newRow("negative K1") << QStringList{"--set", "joints.theta1.motor.K1=-3"}
                                 << "/joints/1/motor/K1";
    QTest::newRow("T = 0") << QStringList{"--duration", "0"} << "/task/duration";
    QTest::newRow("T = 1e-300") << QStringList{"--duration", "1e-300"}
                                << "/task/duration: duration T of 1e-300 s is below the supported";
    QTest::newRow("m = 1") << QStringList{"--points", "1"} << "/task/points";
    QTest::newRow("m = 2^64 - 1") << QStringList{"--points", "18446744073709551615"}
                                  << "/task/points: is out of range (got 18446744073709551615)";
    QTest::newRow("unreachable start") << QStringList{"--start", "0.5,0.2,3"} << "/task/start";
    QTest::newRow("bad vector") << QStringList{"--goal", "1,2"} << "--goal needs X,Y,Z";
    QTest::newRow("unknown path") << QStringList{"--set", "joints.elbow.motor.K1=3"}
                                  << "no element named 'elbow'";
    QTest::newRow("bad lp") << QStringList{"--lp", "dense"} << "--lp must be";
    QTest::newRow("unknown option") << QStringList{"--fast"} << "unknown option '--fast'";
    // output paths are checked before the solve: a bad one loses no computed result
    QTest::newRow("--csv a directory") << QStringList{"--points", "400", "--csv", QDir::tempPath()}
                                       << "is a directory, not a file";
    QTest::newRow("--json in a missing folder")
        << QStringList{"--json", QDir::tempPath() + "/no-such-folder-maxload/r.json"}
        << "does not exist";
}

void TstCli::badInputExitsTwo() {
    QFETCH(QStringList, args);
    QFETCH(QString, message);
    QElapsedTimer t;
    t.start();
    const Run r = runCli(QStringList{"solve", paperScene()} + args);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains(message), qPrintable(r.err));
    QVERIFY(!r.out.contains("LP  phase")); // refused before any LP
    QVERIFY(t.elapsed() < 5000);
}

// A name typed with a broken UTF-8 byte (issue 11): the solve's JSON is still written, the
// byte replaced by U+FFFD.
void TstCli::brokenUtf8NameStillWritesJson() {
    QTemporaryDir dir;
    const QString json = dir.filePath("u.json");
    // QProcess would re-encode the argument as valid UTF-8: the shell's printf passes the byte
    QProcess p;
    p.start("/bin/sh", {"-c",
                        "exec \"$0\" solve \"$1\" --json \"$2\" --quiet --set \"$(printf "
                        "'name=caf\\303')\"",
                        QString(MAXLOAD_CLI), paperScene(), json});
    QVERIFY(p.waitForFinished(120000));
    QCOMPARE(p.exitCode(), 0);
    QFile f(json);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray text = f.readAll();
    QVERIFY(text.contains("\"scene\": \"caf\xef\xbf\xbd\"")); // U+FFFD
    QVERIFY(QJsonDocument::fromJson(text).object()["converged"].toBool());
}

// "5." and "+0.2" are numbers as a user types them (issue 11): not refused as "a string".
void TstCli::vectorArgumentsAsTyped() {
    const Run r = runCli({"solve", paperScene(), "--start", "0.5,+0.2,.30", "--goal", "1.3,0.4,0.3",
                          "--points", "20", "--quiet"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
    const Run bad = runCli({"solve", paperScene(), "--start", "0.5,0.2x,0.3"});
    QCOMPARE(bad.exitCode, 2);
    QVERIFY2(bad.err.contains("--start: '0.2x' is not a finite number"), qPrintable(bad.err));
}

void TstCli::elbowSwitchExitsThree() {
    QTemporaryDir dir;
    const QString json = dir.filePath("s.json"), csv = dir.filePath("s.csv");
    const Run r = runCli({"solve", paperScene(), "--set", "task.limit_prescribed_torque=true",
                          "--json", json, "--csv", csv});
    QCOMPARE(r.exitCode, 3);
    QVERIFY(r.out.contains("infeasible even at m_L = 0: theta2 needs"));
    QFile jf(json);
    QVERIFY(jf.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(jf.readAll()).object();
    QCOMPARE(j["status"].toString(), QString("infeasible"));
    QVERIFY(!j["converged"].toBool());
    QVERIFY(QFile::exists(csv));
}

void TstCli::iterationCapExitsThree() {
    QTemporaryDir dir;
    const QString json = dir.filePath("c.json");
    const Run r =
        runCli({"solve", paperScene(), "--max-iterations", "2", "--json", json, "--quiet"});
    QCOMPARE(r.exitCode, 3);
    QVERIFY(r.out.contains("not converged"));
    QFile jf(json);
    QVERIFY(jf.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(jf.readAll()).object();
    QCOMPARE(j["status"].toString(), QString("not converged"));
    QVERIFY(j.contains("result_source"));
}

// Hostile input as a stranger's file or arguments bring it (issue 11): exit 2 with the field's
// pointer within seconds, never a signal, a hang or an output file.
void TstCli::hostileInputClearAndFast_data() {
    QTest::addColumn<QString>("scene");
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("message");
    const QString d = paperScene(),
                  o = QString::fromStdString(scenePath("puma_tracked_obstacle.json"));
    QTest::newRow("K1 = 1e-9") << d << QStringList{"--set", "joints.theta1.motor.K1=1e-9"}
                               << "/joints/1/motor/K1: must be within 0.001 to 1000000";
    QTest::newRow("K2 = 1e18") << d << QStringList{"--set", "joints.theta1.motor.K2=1e18"}
                               << "/joints/1/motor/K2: must be within 0 to 1000000";
    QTest::newRow("tool point at 1e+300") << d << QStringList{"--set", "tool.point=[0,0,1e+300]"}
                                          << "/tool/point/2: must be within -1000 to 1000 m";
    QTest::newRow("capsule end at 1e300")
        << o << QStringList{"--set", "geometry.links.1.to=[0,0,1e300]"}
        << "/geometry/links/1/to/2: must be within";
    QTest::newRow("solver setting 1e+300")
        << d << QStringList{"--set", "solver.elastic_weight=1e+300"}
        << "/solver/elastic_weight: must be within";
    QTest::newRow("a directory as SCENE") << "<dir>" << QStringList{} << "is a directory";
    QTest::newRow("/dev/zero") << "/dev/zero" << QStringList{} << "not a regular file";
    QTest::newRow("/dev/urandom") << "/dev/urandom" << QStringList{} << "not a regular file";
    QTest::newRow("a FIFO") << "<fifo>" << QStringList{} << "not a regular file";
    QTest::newRow("100,000 deep") << "<deep>" << QStringList{} << "nested deeper than 64 levels";
}

void TstCli::hostileInputClearAndFast() {
    QFETCH(QString, scene);
    QFETCH(QStringList, args);
    QFETCH(QString, message);
    QTemporaryDir dir;
    if (scene == "<dir>") {
        scene = dir.path();
    } else if (scene == "<fifo>") {
        scene = dir.filePath("fifo.json");
        QVERIFY(::mkfifo(scene.toLocal8Bit().constData(), 0600) == 0);
    } else if (scene == "<deep>") {
        scene = dir.filePath("deep.json");
        std::ofstream(scene.toStdString())
            << "{\"format_version\": 1, \"joints\": [{\"body\": {\"inertia\": "
            << std::string(100000, '[') << std::string(100000, ']') << "}}]}";
    }
    const QString json = dir.filePath("r.json"), csv = dir.filePath("r.csv");
    QElapsedTimer t;
    t.start();
    const Run r = runCli(QStringList{"solve", scene, "--json", json, "--csv", csv} + args);
    QVERIFY2(r.exitCode == 2, qPrintable(QString("exit %1: %2").arg(r.exitCode).arg(r.err)));
    QVERIFY2(r.err.contains(message), qPrintable(r.err));
    QVERIFY2(t.elapsed() < 5000, qPrintable(QString("%1 ms").arg(t.elapsed())));
    QVERIFY(!QFile::exists(json) && !QFile::exists(csv)); // no half-written result
}

// Values in range but absurd for the task (T = 5000 s: 100 s per interval) give a result
// within seconds with nothing infinite or NaN in the summary, the JSON or the CSV; the
// open-loop RK4, which diverges, says so in words.
void TstCli::absurdTaskOutputsFinite() {
    QTemporaryDir dir;
    const QString json = dir.filePath("a.json"), csv = dir.filePath("a.csv");
    QElapsedTimer t;
    t.start();
    const Run r =
        runCli({"solve", paperScene(), "--duration", "5000", "--json", json, "--csv", csv});
    QVERIFY2(r.exitCode == 0 || r.exitCode == 3, qPrintable(r.err));
    QVERIFY2(t.elapsed() < 20000, qPrintable(QString("%1 ms").arg(t.elapsed())));
    const QRegularExpression nonFinite("\\b(-?inf|nan)\\b",
                                       QRegularExpression::CaseInsensitiveOption);
    QVERIFY2(!nonFinite.match(r.out).hasMatch(), qPrintable(r.out));
    QFile jf(json);
    QVERIFY(jf.open(QIODevice::ReadOnly));
    QVERIFY(!QString::fromUtf8(jf.readAll()).contains(QRegularExpression("\\b(Infinity|NaN)\\b")));
    const Csv c = readCsv(csv);
    QCOMPARE(c.rows.size(), size_t(51));
    for (const auto& row : c.rows)
        for (int k = 0; k < c.header.size(); ++k) {
            if (c.header[k].startsWith("tau_m")) continue; // an unlimited joint's window is +-inf
            const QString v = row.value(k);
            QVERIFY2(v.isEmpty() || std::isfinite(v.toDouble()),
                     qPrintable(c.header[k] + " = " + v));
        }
}

// SIGTERM at m = 20000 (issue 11: ignored for more than 5 s): the process ends within one LP,
// skipping the simulation checks, and writes the best consistent result.
void TstCli::sigtermEndsWithinOneLp() {
    QTemporaryDir dir;
    const QString json = dir.filePath("t.json");
    QProcess p;
    p.start(QString(MAXLOAD_CLI), {"solve", paperScene(), "--points", "20000", "--json", json});
    QVERIFY(p.waitForStarted());
    QByteArray out;
    QTRY_VERIFY_WITH_TIMEOUT((out += p.readAllStandardOutput()).contains("m = 20000 intervals"),
                             20000);
    QTest::qWait(3000); // into the first LP
    QElapsedTimer t;
    t.start();
    p.terminate(); // SIGTERM
    QVERIFY(p.waitForFinished(30000));
    const qint64 ms = t.elapsed();
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.exitCode(), 3);
    QVERIFY2(ms < 5000, qPrintable(QString("%1 ms after SIGTERM").arg(ms)));
    qInfo("m = 20000: exit 3 %lld ms after SIGTERM", static_cast<long long>(ms));
    QFile jf(json);
    QVERIFY(jf.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(jf.readAll()).object();
    QCOMPARE(j["status"].toString(), QString("cancelled"));
    QVERIFY(j["m_load"].toDouble() > 1.0); // the initial trajectory's capacity, at least
    QCOMPARE(j["checks_simulated"].toBool(), false);
    QVERIFY(j["tracking"].isNull());
}

// The oracle of issue 12: every LP the ILP solved (by the interior point, certified, or by a
// fallback) solved again by Clp, on the paper's scene and the crate scene at m = 50 and 200;
// the objectives agree to 1e-6 relative (to max(1, |Clp|)) or both say the same status. At
// m = 50 the run with the oracle is also the run without it (the oracle changes nothing).
void TstCli::checkLpsAgreesWithClp_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("points");
    for (const char* f : {"puma_tracked_paper.json", "puma_tracked_obstacle.json"})
        for (int m : {50, 200})
            QTest::newRow(qPrintable(QString("%1, m = %2").arg(f).arg(m))) << f << m;
}

void TstCli::checkLpsAgreesWithClp() {
    QFETCH(QString, file);
    QFETCH(int, points);
    QTemporaryDir dir;
    const QString json = dir.filePath("k.json"), plain = dir.filePath("p.json");
    const QString scene = QString::fromStdString(scenePath(file.toUtf8().constData()));
    const QString m = QString::number(points);
    const Run r =
        runCli({"solve", scene, "--points", m, "--check-lps", "--quiet", "--json", json}, 600000);
    QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
    QVERIFY2(r.out.contains("LP check (each LP solved again by Clp)"), qPrintable(r.out));
    const QJsonObject j = readJson(json);
    const QJsonObject c = j["lp_check"].toObject();
    QCOMPARE(c["lps"].toInt(), j["iterations"].toInt());
    QCOMPARE(c["status_mismatches"].toInt(-1), 0);
    const double worst = c["worst_relative_difference"].toDouble(1.0);
    QVERIFY2(worst <= 1e-6, qPrintable(QString("LP %1 (%2): %3")
                                           .arg(c["worst_lp"].toInt())
                                           .arg(c["worst_phase"].toString())
                                           .arg(worst)));
    // no LP was answered by a failed certificate: each such answer went to the fallback
    for (const auto& v : j["iteration_log"].toArray()) {
        const QJsonObject it = v.toObject();
        const QJsonObject cert = it["lp_certificate"].toObject();
        if (it["lp_status"].toString() == "optimal" && !cert.isEmpty())
            QVERIFY2(cert["passed"].toBool(), qPrintable(QString::number(it["lp"].toInt())));
    }
    if (points == 50) {
        const Run p = runCli({"solve", scene, "--quiet", "--json", plain});
        QCOMPARE(p.exitCode, 0);
        QCOMPARE(readJson(plain)["m_load"].toDouble(), j["m_load"].toDouble());
    }
    qInfo("%s m = %d: %d LPs, worst difference %.3g (LP %d), %d fallbacks, %d certificate "
          "failures",
          qPrintable(file), points, c["lps"].toInt(), worst, c["worst_lp"].toInt(),
          j["lp_fallbacks"].toInt(), j["lp_certificate_failures"].toInt());
}

QTEST_GUILESS_MAIN(TstCli)
#include "tst_cli.moc"
