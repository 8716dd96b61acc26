// The desktop side (offscreen): the solver runs on a worker thread and reports through
// signals, the m_L chart grows per iteration and ends with the CLI's m_L, the event loop stays
// free while the solver works, cancel returns within one LP solve, and a broken scene file is
// refused with its error while the current scene stays.

#include "TestSupport.h"

#include "BaseEditor.h"
#include "ChartExport.h"
#include "JointTable.h"
#include "LinksEditor.h"
#include "LoadHistoryChart.h"
#include "MainWindow.h"
#include "MotorEditor.h"
#include "ObstacleTable.h"
#include "PresentationView.h"
#include "RedundancyEditor.h"
#include "ResultCharts.h"
#include "RunsPanel.h"
#include "SceneEditor.h"
#include "SolverRunner.h"
#include "SweepPanel.h"
#include "TaskEditor.h"
#include "UrdfImportDialog.h"
#include "WhyPanel.h"
#include "checks/ActiveSet.h"
#include "checks/Utilization.h"
#include "dynamics/GroundReaction.h"
#include "kinematics/Kinematics.h"
#include "report/Export.h"
#include "report/ResultReport.h"
#include "scene/UrdfScene.h"
#include "trajectory/InitialTrajectory.h"

#include <QAbstractAxis>
#include <QAbstractBarSeries>
#include <QAbstractButton>
#include <QAbstractScrollArea>
#include <QBarSet>
#include <QCategoryAxis>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QRegularExpression>
#include <QScreen>
#include <QScrollBar>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTimer>
#include <QToolTip>
#include <QTranslator>
#include <QValueAxis>
#include <QWheelEvent>
#include <QtTest>
#include <cmath>
#include <fstream>
#include <numbers>

using namespace maxload;
using namespace maxload::test;

namespace {
/// The window as these tests need it: no 3D view (the offscreen platform has no OpenGL; the 3D
/// view is tst_robotview's, under Xvfb) and no question before unsaved edits are dropped.
const MainWindowOptions kTestWindow{.robotView = false, .confirmDiscard = false};

double cliLoad() {
    QTemporaryDir dir;
    const QString json = dir.filePath("r.json");
    QProcess p;
    p.start(MAXLOAD_CLI, {"solve", QString::fromStdString(scenePath("puma_tracked.json")), "--json",
                          json, "--quiet"});
    p.waitForFinished(120000);
    QFile f(json);
    if (!f.open(QIODevice::ReadOnly)) return -1;
    return QJsonDocument::fromJson(f.readAll()).object()["m_load"].toDouble();
}

/// The bundled scenes that stand alone (scenes/*.json without a "robot" section): the app
/// compiles those in as its examples. A scene with a URDF robot needs its URDF beside it.
QStringList standaloneScenes() {
    QStringList out;
    const QDir dir(QString::fromStdString(scenePath("")));
    for (const QString& f : dir.entryList({"*.json"}, QDir::Files, QDir::Name))
        if (!readSceneFile(scenePath(f.toStdString())).contains("robot")) out << f;
    return out;
}

/// The bundled scenes that open here: the standalone ones and those whose URDF is found (a
/// scene on a third-party URDF of ../shared/robots needs that folder; tst_urdf says so).
QStringList openableScenes() {
    QStringList out;
    const QDir dir(QString::fromStdString(scenePath("")));
    for (const QString& f : dir.entryList({"*.json"}, QDir::Files, QDir::Name)) {
        try {
            loadScenarioFile(scenePath(f.toStdString()));
            out << f;
        } catch (const ScenarioError& e) {
            if (!QString(e.what()).contains("/robot/urdf")) throw;
            qInfo("%s: its URDF is not here, left out (%s)", qPrintable(f), e.what());
        }
    }
    return out;
}

/// Run the window's solve and wait until its result is shown (the spy records in the worker
/// thread; the window's slot runs when the event loop does). On failure the test has failed.
void solveInWindow(MainWindow& w, int timeoutMs = 120000) {
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, timeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastResult().has_value(), 5000);
}
} // namespace

class TstGui : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true); // settings away from the user's
        // an edit during a run restarts it, as the tests expect, without the question
        QSettings().setValue("solver/restartOnEdit", "always");
    }
    void runOnWorkerThread();
    void cancelMidRun();
    void restartWhileRunning();
    void brokenSceneKeepsCurrent();
    void mainWindowRun();
    void closedLoopVerdictShown_data();
    void closedLoopVerdictShown();
    void editUndoRedo();
    void badValueLeavesModelUnchanged();
    void saveAndReopen();
    void importUrdfAsNewScene();
    void urdfImportDialogOffersTheChoices();
    void exportTrajectoryForControllers();
    void jointTable();
    void sweepTabRunsAndMatchesCore();
    void sweepTabCancels();
    void sweepSuggestsTheScenesParameters();
    void geometrySceneSolves();
    void obstacleTableEdits_data();
    void obstacleTableEdits();
    void obstacleTableAddsGeometry();
    void obstacleTableByRowNotName();
    void obstacleTableYaw();
    void resultOfAnotherSceneDropped();
    void examplesOpenFromResources();
    void firstStartFitsTheScreen();
    void helpDialogs();
    void motorEditorEditsAndDraws();
    void motorEditorFitsTheDock();
    void wheeledBaseInTheEditorsAndCharts();
    void baseEditorEditsAndPreviews();
    void baseEditorChangesTheKind();
    void previewFollowsEdits();
    void taskEditorEditsAndMarks();
    void redundancyEditorEditsAndDraws();
    void linksEditorEditsAndChecks();
    void chartsFollowThePalette();
    void layoutRestored();
    void stepPausesAfterEachLp();
    void whyPanelExplainsAndRunsWhatIf();
    void iterationInspectorDrawsTheCandidate();
    void cancelWhilePaused();
    void actionsHaveIcons();
    void actionsRightAfterEveryEnd_data();
    void actionsRightAfterEveryEnd();
    void appChecksItsExamples();
    void appAnswersWithoutDisplay_data();
    void appAnswersWithoutDisplay();
    void summaryExplainsEachCheck();
    void everyVisibleStringTranslatable();
    void obstacleEditorFitsTheDock();
    void editorsFitTheDock_data();
    void editorsFitTheDock();
    void chartsReadWell_data();
    void chartsReadWell();
    void presentationMode();
    void runsKeptAndCompared();
};

void TstGui::runOnWorkerThread() {
    SolverRunner runner;
    LoadHistoryChart chart;
    connect(&runner, &SolverRunner::iterationFinished, &chart, &LoadHistoryChart::addIteration);
    QSignalSpy its(&runner, &SolverRunner::iterationFinished);
    QSignalSpy done(&runner, &SolverRunner::finished);
    // event-loop probe: a 10 ms timer; the longest gap between its ticks while the solver runs
    QElapsedTimer tick;
    qint64 longestGap = 0;
    QTimer probe;
    probe.setInterval(10);
    connect(&probe, &QTimer::timeout, [&] { longestGap = std::max(longestGap, tick.restart()); });
    QElapsedTimer wall;
    wall.start();
    runner.start(defaultScenario()); // what cliLoad() solves
    tick.start();
    probe.start();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    probe.stop();
    const double runSeconds = wall.nsecsElapsed() * 1e-9;
    chart.flush();
    const auto r = done.takeFirst().at(0).value<IlpResult>();
    QCOMPARE(r.status, IlpStatus::Converged);
    QCOMPARE(its.count(), r.lpSolves);
    int accepted = 0;
    for (const auto& args : its) accepted += args.at(0).value<IterationReport>().accepted ? 1 : 0;
    QCOMPARE(chart.pointCount(), accepted);     // one chart point per accepted iteration
    chart.setFinalLoad(r.lpSolves, r.loadMass); // as the main window does
    QCOMPARE(chart.lastLoad(), r.loadMass);
    const double cli = cliLoad();
    QVERIFY2(std::fabs(cli - r.loadMass) < 1e-9,
             qPrintable(QString("GUI %1, CLI %2").arg(r.loadMass).arg(cli)));
    qInfo("solve %.2f s; longest event-loop gap %lld ms", runSeconds, longestGap);

    // The paper scene now solves in ~0.15 s, too short to tell a scheduler hiccup on a loaded
    // machine from a blocked GUI thread; m = 400 takes over a second, and a solver on the GUI
    // thread would show a gap of about that length.
    Scenario big = paperScenario();
    big.task.points = 400;
    QSignalSpy done2(&runner, &SolverRunner::finished);
    longestGap = 0;
    wall.restart();
    runner.start(big);
    tick.restart();
    probe.start();
    QTRY_COMPARE_WITH_TIMEOUT(done2.count(), 1, 120000);
    probe.stop();
    const double bigSeconds = wall.nsecsElapsed() * 1e-9;
    qInfo("m = 400: solve %.2f s; longest event-loop gap %lld ms", bigSeconds, longestGap);
    QVERIFY(bigSeconds > 0.5);
    QVERIFY(longestGap < 0.25 * bigSeconds * 1000); // the solver is off the GUI thread
}

namespace {
/// A run long enough to be caught mid-way: m = 400 takes 0.6 s and 19 LPs here (the paper's
/// m = 50, 0.1 s, could end between two polls of QTRY, and its status be Converged).
Scenario longScenario() {
    Scenario sc = paperScenario();
    sc.task.points = 400;
    return sc;
}
} // namespace

void TstGui::cancelMidRun() {
    SolverRunner runner;
    QSignalSpy its(&runner, &SolverRunner::iterationFinished);
    QSignalSpy done(&runner, &SolverRunner::finished);
    runner.start(longScenario());
    QTRY_VERIFY_WITH_TIMEOUT(its.count() >= 3, 60000);
    double longest = 0;
    for (const auto& a : its) {
        const auto it = a.at(0).value<IterationReport>();
        longest = std::max(longest, it.lpSeconds + it.buildSeconds);
    }
    QElapsedTimer t;
    t.start();
    runner.cancel();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
    const double latency = t.nsecsElapsed() * 1e-9;
    QCOMPARE(done.takeFirst().at(0).value<IlpResult>().status, IlpStatus::Cancelled);
    qInfo("cancel returned after %.3f s (longest LP so far %.3f s)", latency, longest);
    QVERIFY(latency <= longest + 0.5);
    QTRY_VERIFY(!runner.isRunning());
}

void TstGui::restartWhileRunning() {
    // a second start() cancels the first run and runs the new scenario
    SolverRunner runner;
    QSignalSpy done(&runner, &SolverRunner::finished);
    QSignalSpy its(&runner, &SolverRunner::iterationFinished);
    runner.start(longScenario());
    QTRY_VERIFY_WITH_TIMEOUT(its.count() >= 1, 60000);
    Scenario small = paperScenario();
    small.task.points = 20;
    runner.start(small);
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 120000);
    QCOMPARE(done.at(0).at(0).value<IlpResult>().status, IlpStatus::Cancelled);
    const auto second = done.at(1).at(0).value<IlpResult>();
    QCOMPARE(second.status, IlpStatus::Converged);
    QCOMPARE(second.optimal.points, 20);
}

namespace {
/// The open error's dialog is up (window-modal, not blocking), says `text`; close it.
void closeErrorBox(MainWindow& w, const QString& text) {
    QMessageBox* box = nullptr;
    QTRY_VERIFY((box = w.findChild<QMessageBox*>("openSceneError")) && box->isVisible());
    QVERIFY2(box->text().contains(text), qPrintable(box->text()));
    QVERIFY(box->text().contains("the current scene is kept"));
    box->button(QMessageBox::Ok)->click();
    QTRY_VERIFY(!w.findChild<QMessageBox*>("openSceneError"));
}
} // namespace

void TstGui::brokenSceneKeepsCurrent() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    const std::string name = w.scenario()->name;
    QTemporaryDir dir;
    const QString bad = dir.filePath("broken.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{ \"format_version\": 1, \"joints\": [ }");
    f.close();
    QVERIFY(!w.openScene(bad));
    QVERIFY2(w.lastError().contains("malformed JSON at line 1"), qPrintable(w.lastError()));
    closeErrorBox(w, "malformed JSON at line 1");
    QCOMPARE(w.scenario()->name, name); // the current scene stays
    // a scene that parses but breaks a rule: named by pointer, current scene kept
    QFile g(bad);
    QVERIFY(g.open(QIODevice::WriteOnly | QIODevice::Truncate));
    Json doc = paperDocument();
    doc["joints"][1]["motor"]["K1"] = -1;
    g.write(QByteArray::fromStdString(doc.dump()));
    g.close();
    QVERIFY(!w.openScene(bad));
    QVERIFY(w.lastError().contains("/joints/1/motor/K1"));
    closeErrorBox(w, "/joints/1/motor/K1");
    QCOMPARE(w.scenario()->name, name);
    // hostile files: nested 100,000 deep, a device that never ends; each refused at
    // once with the current scene kept and the app usable (it still solves)
    QFile h(bad);
    QVERIFY(h.open(QIODevice::WriteOnly | QIODevice::Truncate));
    h.write("{\"format_version\": 1, \"joints\": [{\"origin\": ");
    h.write(QByteArray(100000, '['));
    h.write(QByteArray(100000, ']'));
    h.write("}]}");
    h.close();
    QElapsedTimer t;
    t.start();
    QVERIFY(!w.openScene(bad));
    QVERIFY2(w.lastError().contains("/joints/0/origin/0/0") &&
                 w.lastError().contains("nested deeper than 64 levels"),
             qPrintable(w.lastError()));
    closeErrorBox(w, "nested deeper than 64 levels");
    QVERIFY(!w.openScene("/dev/zero"));
    QVERIFY2(w.lastError().contains("not a regular file"), qPrintable(w.lastError()));
    closeErrorBox(w, "not a regular file");
    QVERIFY(t.elapsed() < 5000);
    QCOMPARE(w.scenario()->name, name);
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    QCOMPARE(done.takeFirst().at(0).value<IlpResult>().status, IlpStatus::Converged);
}

// The closed-loop verdict in the summary (green executable / red NOT executable) and the
// Closed loop tab's label, for the defaults and the paper's method.
void TstGui::closedLoopVerdictShown_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<bool>("executable");
    QTest::newRow("defaults") << "puma_tracked.json" << true;
    QTest::newRow("paper's method") << "puma_tracked_paper.json" << false;
}

void TstGui::closedLoopVerdictShown() {
    QFETCH(QString, file);
    QFETCH(bool, executable);
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(scenePath(file.toUtf8().constData()))));
    solveInWindow(w);
    if (QTest::currentTestFailed()) return;
    QCOMPARE(w.lastResult()->tracking.executable, executable);
    const auto* browser = w.findChild<QTextBrowser*>();
    const QString text = browser->toPlainText(), html = browser->toHtml();
    QVERIFY2(text.contains("Closed loop"), qPrintable(text));
    // the statement the CLI prints (report/ResultReport.h), verdict first
    QVERIFY2(text.contains(executable ? "motors' full windows): executable\ntool within"
                                      : "motors' full windows): NOT executable"),
             qPrintable(text));
    // red when not executable (#c62828), green otherwise (#1a7f37)
    QVERIFY2(html.contains(executable ? "#1a7f37" : "#c62828", Qt::CaseInsensitive),
             qPrintable(html));
    // the Closed loop tab: its verdict label and three charts
    ResultCharts* charts = w.resultCharts();
    int tab = -1;
    for (int k = 0; k < charts->count(); ++k)
        if (charts->tabText(k) == "Closed loop") tab = k;
    QVERIFY(tab >= 0);
    QList<QLabel*> labels = charts->widget(tab)->findChildren<QLabel*>();
    labels.removeIf([](const QLabel* l) { return l->objectName() == "legend"; }); // (the tab's)
    QCOMPARE(labels.size(), 1);
    QVERIFY(labels.front()->text().startsWith(executable ? "Executable" : "NOT executable"));
    QCOMPARE(charts->widget(tab)->findChildren<QChartView*>().size(), 3);
}

void TstGui::mainWindowRun() {
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    const auto r = done.takeFirst().at(0).value<IlpResult>();
    // (the spy records in the worker thread; the window's slot runs when the event loop does)
    QTRY_VERIFY_WITH_TIMEOUT(w.lastResult().has_value(), 5000);
    QCOMPARE(w.loadChart()->lastLoad(), r.loadMass);
    QVERIFY(w.loadChart()->pointCount() >= 10);
    // Figs. 4-8, the tau-qd motor lines, det(J_a), the closed loop and the utilization: 2 per
    // joint, path and height, 2 per limited joint, det, deviation, tool paths and clipped
    // torques, one for every motor and the active constraints; an active-set strip under each
    // torque chart
    QTRY_COMPARE(w.resultCharts()->chartCount(), 2 * 4 + 2 + 3 + 3 + 3 + 1 + 3 + 2);
    // the Utilization tab: a line per motor whose peak is the report's (theta2, prescribed at
    // 395 %, held to the axis' 110 % and its peak in its name), the plan's limit at 95 %
    {
        ResultCharts* charts = w.resultCharts();
        QWidget* page = nullptr;
        for (int k = 0; k < charts->count(); ++k)
            if (charts->tabText(k) == "Utilization") page = charts->widget(k);
        QVERIFY(page);
        const auto views = page->findChildren<QChartView*>();
        QCOMPARE(views.size(), 2);
        // the strip chart: a row of marks per active constraint, a mark per active node
        const ActiveSet set = activeSet(*w.scenario(), r.optimal, r.clearance, r.initial);
        const auto rows = views[1]->chart()->series();
        QCOMPARE(rows.size(), qsizetype(set.constraints.size()));
        QVERIFY(!set.constraints.empty());
        for (qsizetype k = 0; k < rows.size(); ++k)
            QCOMPARE(static_cast<QXYSeries*>(rows[k])->count(),
                     qsizetype(set.constraints[size_t(k)].nodes.size()));
        const UtilizationReport u = utilization(*w.scenario(), r.optimal);
        const auto series = views.front()->chart()->series();
        QCOMPARE(series.size(), qsizetype(u.actuators.size() + 2));
        for (size_t k = 0; k < u.actuators.size(); ++k) {
            const auto* s = static_cast<QXYSeries*>(series[qsizetype(k)]);
            double peak = 0;
            for (const QPointF& p : s->points()) peak = std::max(peak, p.y());
            QVERIFY2(std::fabs(peak - 100 * std::min(u.actuators[k].peak, 1.1)) < 1e-9,
                     qPrintable(s->name()));
        }
        QVERIFY2(static_cast<QXYSeries*>(series[2])->name() == "theta2 (prescribed, peak 395 %)",
                 qPrintable(static_cast<QXYSeries*>(series[2])->name()));
        QCOMPARE(static_cast<QXYSeries*>(series[4])->points().front().y(), 95.0);
    }
    // the Torques tab: under each torque chart, on its time axis, a strip with a mark at every
    // node where that motor's window is active (upper, lower), as the active set says; its plot
    // area spans the chart's pixels (to 1 px), so a mark sits under its node
    {
        ResultCharts* charts = w.resultCharts();
        for (int k = 0; k < charts->count(); ++k)
            if (charts->tabText(k).startsWith("Torques")) charts->setCurrentIndex(k);
        const ActiveSet set = activeSet(*w.scenario(), r.optimal, r.clearance, r.initial);
        const std::vector<int> limited = limitedActuators(*w.scenario());
        const auto strips = charts->torqueStrips();
        QCOMPARE(strips.size(), qsizetype(limited.size()));
        int marked = 0;
        for (size_t a = 0; a < limited.size(); ++a) {
            const std::string name = w.scenario()->model.actuatorName(limited[a]);
            const auto rows = strips[qsizetype(a)]->chart()->series();
            QVERIFY(rows.size() >= 2);
            for (int side = 0; side < 2; ++side) {
                std::vector<double> expected, drawn;
                for (const ActiveConstraint& c : set.constraints)
                    if (c.kind == ActiveConstraint::Kind::Window && c.subject == name &&
                        c.upper == (side == 0))
                        for (int j : c.nodes) expected.push_back(r.optimal.time(j));
                for (const QPointF& p : static_cast<QXYSeries*>(rows[side])->points())
                    drawn.push_back(p.x());
                QCOMPARE(drawn, expected);
                marked += int(drawn.size());
            }
            // the torque chart is the view above it in the same grid column
            QChart* torque = nullptr;
            for (QChartView* v : charts->chartViews())
                if (v->chart()->title() == QString::fromStdString(name) &&
                    v->geometry().left() == strips[qsizetype(a)]->geometry().left())
                    torque = v->chart();
            QVERIFY(torque);
            QTRY_VERIFY2(std::fabs(torque->plotArea().left() -
                                   strips[qsizetype(a)]->chart()->plotArea().left()) <= 1.0 &&
                             std::fabs(torque->plotArea().right() -
                                       strips[qsizetype(a)]->chart()->plotArea().right()) <= 1.0,
                         qPrintable(QString("%1: chart %2..%3, strip %4..%5")
                                        .arg(QString::fromStdString(name))
                                        .arg(torque->plotArea().left())
                                        .arg(torque->plotArea().right())
                                        .arg(strips[qsizetype(a)]->chart()->plotArea().left())
                                        .arg(strips[qsizetype(a)]->chart()->plotArea().right())));
        }
        QVERIFY(marked > 0);
    }
    QVERIFY(w.lastResult().has_value());
    // any chart exports as PNG and SVG
    QTemporaryDir dir;
    QChartView* view = w.resultCharts()->chartViews().front();
    QVERIFY(exportChartPng(view, dir.filePath("c.png")));
    QVERIFY(exportChartSvg(view, dir.filePath("c.svg")));
    QVERIFY(QImage(dir.filePath("c.png")).width() >= 2 * view->width());
    QFile svg(dir.filePath("c.svg"));
    QVERIFY(svg.open(QIODevice::ReadOnly));
    const QByteArray svgText = svg.readAll();
    QVERIFY(svgText.contains("<svg") && svgText.contains("theta0"));
    // zoom and pan: the wheel zooms, arrows pan, Home resets
    auto* ax = static_cast<QValueAxis*>(view->chart()->axes(Qt::Horizontal).front());
    const double span0 = ax->max() - ax->min();
    QWheelEvent wheel(QPointF(50, 50), view->mapToGlobal(QPointF(50, 50)), QPoint(), QPoint(0, 120),
                      Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(view, &wheel);
    QVERIFY(ax->max() - ax->min() < 0.9 * span0);
    const double min1 = ax->min();
    QTest::keyClick(view, Qt::Key_Right);
    QVERIFY(ax->min() > min1);
    QTest::keyClick(view, Qt::Key_Home);
    QVERIFY(std::fabs((ax->max() - ax->min()) - span0) < 1e-9 * span0);
    QVERIFY(w.recentFiles().front().endsWith("puma_tracked.json"));
    w.resetToInitial();
    QVERIFY(!w.lastResult().has_value());
    QCOMPARE(w.loadChart()->pointCount(), 0);
    QCOMPARE(w.resultCharts()->chartCount(), 0);
    if (qEnvironmentVariableIsSet("MAXLOAD_SCREENSHOT")) { // look at what the user sees
        w.resize(1400, 820);
        const QString base = qEnvironmentVariable("MAXLOAD_SCREENSHOT");
        for (int tab = 0; tab < w.resultCharts()->count(); ++tab) {
            w.resultCharts()->setCurrentIndex(tab);
            QTest::qWait(100);
            w.grab().save(QString(base).replace(".png", QString("-%1.png").arg(tab)));
        }
    }
}

void TstGui::editUndoRedo() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    SceneEditor* ed = w.sceneEditor();
    QCOMPARE(ed->valueFor("joints.theta1.motor.K1"), QString("30.0"));
    QCOMPARE(ed->unitFor("joints.theta1.motor.K1"), QString("N·m"));
    QCOMPARE(ed->unitFor("joints.x_b.motor.K1"), QString("N")); // the track's motor is linear
    QVERIFY(!w.isWindowModified());
    QVERIFY(ed->setValue("joints.theta1.motor.K1", "35"));
    QCOMPARE(w.scenario()->model.joint(1).motor.K1, 35.0);
    QCOMPARE(ed->valueFor("joints.theta1.motor.K1"), QString("35"));
    QVERIFY(w.isWindowModified());
    QVERIFY(ed->setValue("task.redundancy.beta.end", "pi/2")); // expressions as typed
    QCOMPARE(w.scenario()->task.redundancyEnd[0], std::numbers::pi / 2);
    QCOMPARE(w.undoStack()->count(), 2);
    w.undoStack()->undo();
    w.undoStack()->undo();
    QCOMPARE(w.scenario()->model.joint(1).motor.K1, 30.0);
    QCOMPARE(ed->valueFor("joints.theta1.motor.K1"), QString("30.0"));
    QVERIFY(!w.isWindowModified());
    w.undoStack()->redo();
    QCOMPARE(w.scenario()->model.joint(1).motor.K1, 35.0);
}

void TstGui::badValueLeavesModelUnchanged() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    SceneEditor* ed = w.sceneEditor();
    QVERIFY(!ed->setValue("joints.theta1.motor.K1", "-3"));
    QVERIFY2(ed->messageFor("joints.theta1.motor.K1")
                 .contains("/joints/1/motor/K1: stall torque K1 must be > 0"),
             qPrintable(ed->messageFor("joints.theta1.motor.K1")));
    QCOMPARE(w.scenario()->model.joint(1).motor.K1, 30.0); // the model is unchanged
    QCOMPARE(w.undoStack()->count(), 0);
    QVERIFY(!ed->setValue("task.points", "fifty"));
    QVERIFY(ed->messageFor("task.points").contains("must be an integer"));
    QCOMPARE(w.scenario()->task.points, 50);
    // typing the value back clears nothing it should not: a valid edit still works
    QVERIFY(ed->setValue("task.points", "40"));
    QCOMPARE(w.scenario()->task.points, 40);
}

void TstGui::importUrdfAsNewScene() {
    // File > Import URDF: the robot becomes a new, unsaved scene with a starter task, whose
    // joints are the URDF's; a bad URDF is refused with its element named, the scene kept
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    UrdfImportOptions o;
    o.toolLink = "tool";
    QVERIFY(w.importUrdf(QString::fromStdString(scenePath("puma_tracked.urdf")), o));
    QVERIFY(w.scenario());
    QCOMPARE(w.scenario()->model.dof(), 4);
    QCOMPARE(QString::fromStdString(w.scenario()->model.joint(3).name), QString("x_b"));
    QVERIFY(w.windowTitle().startsWith("puma_tracked (imported from puma_tracked.urdf)"));
    QVERIFY(w.isWindowModified()); // no file yet
    solveInWindow(w);
    QCOMPARE(w.lastResult()->status, IlpStatus::Converged);
    QTemporaryDir dir;
    const QString bad = dir.filePath("bad.urdf");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(R"(<robot name="r"><link name="a"/><link name="b"/><joint name="p" type="planar">)"
            R"(<parent link="a"/><child link="b"/></joint></robot>)");
    f.close();
    // with its <collision> shapes: the crate scene's carriage box and link capsules
    QVERIFY(w.importUrdf(QString::fromStdString(scenePath("puma_tracked.urdf")), o, true));
    QCOMPARE(w.scenario()->geometry.links.size(), size_t(4));
    QVERIFY(w.importUrdf(QString::fromStdString(scenePath("puma_tracked.urdf")), o));
    QVERIFY(w.scenario()->geometry.links.empty());
    QVERIFY(!w.importUrdf(bad, UrdfImportOptions{}));
    QVERIFY2(w.lastError().contains("joint 'p' (line 1) is planar"), qPrintable(w.lastError()));
    QCOMPARE(w.scenario()->model.dof(), 4); // the imported scene kept
    for (QMessageBox* box : w.findChildren<QMessageBox*>()) box->close();
}

void TstGui::urdfImportDialogOffersTheChoices() {
    // the joints in the file's order, a mimic joint locked (and not to be unlocked), the tool
    // link the importer would take (the deepest leaf, f1 before f2), and the choices as the
    // importer takes them
    QTemporaryDir dir;
    const QString path = dir.filePath("gripper.urdf");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(
        R"(<robot name="g"><link name="base"/>)"
        R"(<link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
        R"(<link name="f1"><inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
        R"(<link name="f2"><inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>)"
        R"(<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>)"
        R"(<joint name="finger1" type="prismatic"><parent link="arm"/><child link="f1"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>)"
        R"(<joint name="finger2" type="prismatic"><parent link="arm"/><child link="f2"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/><mimic joint="finger1"/></joint>)"
        "</robot>");
    f.close();
    const UrdfSummary s = summarizeUrdfFile(path.toStdString());
    UrdfImportDialog d(path, s);
    QTableWidget* t = d.jointTable();
    QCOMPARE(t->rowCount(), 3);
    QCOMPARE(t->item(0, UrdfImportDialog::Name)->text(), QString("j"));
    QCOMPARE(t->item(2, UrdfImportDialog::Name)->text(), QString("finger2"));
    auto* mimicLock = qobject_cast<QCheckBox*>(t->cellWidget(2, UrdfImportDialog::Lock));
    QVERIFY(mimicLock && mimicLock->isChecked() && !mimicLock->isEnabled());
    QVERIFY(t->item(2, UrdfImportDialog::Type)->toolTip().contains("mimics finger1"));
    auto* lock1 = qobject_cast<QCheckBox*>(t->cellWidget(1, UrdfImportDialog::Lock));
    QVERIFY(lock1 && !lock1->isChecked());
    lock1->setChecked(true);
    qobject_cast<QDoubleSpinBox*>(t->cellWidget(1, UrdfImportDialog::Value))->setValue(0.02);
    QCOMPARE(d.toolLinkBox()->currentText(), QString("f1"));
    d.toolLinkBox()->setCurrentText("arm");
    const UrdfImportOptions o = d.options();
    QCOMPARE(o.locked.size(), size_t(2));
    QCOMPARE(o.locked.at("finger1"), 0.02);
    QCOMPARE(o.locked.at("finger2"), 0.0);
    QCOMPARE(QString::fromStdString(o.toolLink), QString("arm"));
    QCOMPARE(QString::fromStdString(o.baseLink), QString("base"));
    QVERIFY(!d.collisionBox()->isEnabled() && !d.collisionBodies()); // it has no <collision>
    {
        const QString puma = QString::fromStdString(scenePath("puma_tracked.urdf"));
        UrdfImportDialog withShapes(puma, summarizeUrdfFile(puma.toStdString()));
        QVERIFY(withShapes.collisionBox()->isEnabled() && !withShapes.collisionBodies());
        QVERIFY2(withShapes.collisionBox()->text().contains("0 of 4 are meshes"),
                 qPrintable(withShapes.collisionBox()->text()));
        withShapes.collisionBox()->setChecked(true);
        QVERIFY(withShapes.collisionBodies());
    }
    // those choices import (one moving joint: too few for a tool point in 3D, said so)
    try {
        sceneFromUrdf(path.toStdString(), o);
        QFAIL("a robot of one joint was given a starter task");
    } catch (const ScenarioError& e) {
        QVERIFY2(QString(e.what()).contains("1 moving joint(s)"), e.what());
    }
}

void TstGui::exportTrajectoryForControllers() {
    // File > Export trajectory's three formats, as the CLI writes them
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    solveInWindow(w);
    QTemporaryDir dir;
    using F = MainWindow::TrajectoryFormat;
    QVERIFY(w.exportTrajectory(dir.filePath("n.csv"), F::NodesCsv, 0));
    QVERIFY(w.exportTrajectory(dir.filePath("c.csv"), F::ControllerCsv, 500));
    QVERIFY(w.exportTrajectory(dir.filePath("r.yaml"), F::JointTrajectory, 500));
    auto lines = [&](const QString& name) {
        QFile f(dir.filePath(name));
        return f.open(QIODevice::ReadOnly) ? QString(f.readAll()).split('\n', Qt::SkipEmptyParts)
                                           : QStringList();
    };
    QCOMPARE(lines("n.csv").size(), 52);       // header, 51 nodes
    QCOMPARE(lines("c.csv").size(), 1 + 1201); // header, 2.4 s at 500 Hz and T
    QVERIFY(lines("c.csv").front().startsWith("t,q_theta0,qd_theta0,qdd_theta0,tau_theta0,"));
    QCOMPARE(lines("r.yaml").filter("time_from_start").size(), 1201);
    QVERIFY(!w.exportTrajectory(dir.filePath("x.csv"), F::ControllerCsv, 1e9)); // too long
    QVERIFY2(w.lastError().contains("more than 1000000 rows"), qPrintable(w.lastError()));
}

void TstGui::saveAndReopen() {
    QTemporaryDir dir;
    const QString path = dir.filePath("edited.json");
    {
        MainWindow w(kTestWindow);
        QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
        QVERIFY(w.sceneEditor()->setValue("task.duration", "3.0"));
        QVERIFY(w.saveSceneAs(path));
        QVERIFY(!w.isWindowModified());
    }
    MainWindow w2(kTestWindow);
    QVERIFY(w2.openScene(path));
    QCOMPARE(w2.scenario()->task.duration, 3.0);
    QCOMPARE(w2.scenario()->model.joint(1).motor.K1, 30.0);
}

void TstGui::jointTable() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    JointTable* t = w.jointTable();
    QCOMPARE(t->rowCount(), 4);
    QCOMPARE(t->item(3, JointTable::K1)->text(), QString("40.62"));
    QCOMPARE(t->item(1, JointTable::Length)->text(), QString("0.5")); // upper arm: to the elbow
    QCOMPARE(t->item(2, JointTable::Length)->text(), QString("0.5")); // forearm: to the tool
    QVERIFY(t->edit(1, JointTable::Mass, "11"));
    QCOMPARE(w.scenario()->model.joint(1).body.mass, 11.0);
    QVERIFY(!t->edit(1, JointTable::K2, "-1")); // refused, and the model keeps its value
    QCOMPARE(w.scenario()->model.joint(1).motor.K2, 4.68);
    QCOMPARE(t->item(1, JointTable::K2)->text(), QString("4.68"));
    QVERIFY(t->item(1, JointTable::K2)->toolTip().contains("K2 must be >= 0"));
    w.undoStack()->undo(); // the table follows undo
    QCOMPARE(t->item(1, JointTable::Mass)->text(), QString("10.0"));
}

void TstGui::sweepTabRunsAndMatchesCore() {
    // The Sweep tab on the loaded scene: a live point per finished ILP, the GUI thread free,
    // and the same m_L as the core's sweep with one job.
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    SweepPanel* sp = w.sweepPanel();
    QVERIFY(sp);
    sp->parameterBox()->setCurrentIndex(0); // task.duration
    sp->fromBox()->setValue(2.2);
    sp->toBox()->setValue(3.4);
    sp->stepsBox()->setValue(4);
    sp->jobsBox()->setValue(2);
    QSignalSpy points(sp, &SweepPanel::pointFinished);
    QSignalSpy done(sp, &SweepPanel::sweepFinished);
    QElapsedTimer t;
    t.start();
    sp->start();
    QVERIFY(sp->isRunning());
    QVERIFY(t.elapsed() < 200); // start() returns at once
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    QTRY_VERIFY_WITH_TIMEOUT(!sp->isRunning(), 5000); // the panel's queued slot has run
    QCOMPARE(points.count(), 4);
    QTRY_COMPARE_WITH_TIMEOUT(sp->pointsShown(), 4, 2000);
    const SweepResult& r = sp->lastResult();
    QCOMPARE(static_cast<int>(r.points.size()), 4);
    SweepSpec spec;
    spec.parameter = "task.duration";
    spec.from = 2.2, spec.to = 3.4, spec.steps = 4, spec.jobs = 1;
    const SweepResult ref = runSweep(defaultDocument(), spec);
    for (size_t k = 0; k < 4; ++k) {
        QCOMPARE(r.points[k].status, IlpStatus::Converged);
        QCOMPARE(r.points[k].loadMass, ref.points[k].loadMass); // independent runs: identical
    }
}

// The Sweep tab suggests the opened scene's own parameters: its joints' motors, its base, its
// redundancy functions; a scene of other joints replaces the list.
void TstGui::sweepSuggestsTheScenesParameters() {
    auto paths = [](const Scenario& sc) {
        QStringList out;
        for (const auto& [path, label] : SweepPanel::suggestedParameters(sc)) out << path;
        return out;
    };
    const QStringList tracked = paths(loadScenarioFile(scenePath("puma_tracked.json")).scenario);
    QCOMPARE(tracked,
             (QStringList{"task.duration", "task.redundancy.beta.end", "joints.x_b.body.mass",
                          "joints.theta0.motor.K1", "joints.theta1.motor.K1", "joints.x_b.motor.K1",
                          "task.points", "task.torque_reserve"}));
    const Scenario planar = loadScenarioFile(scenePath("puma_wrist_planar_base.json")).scenario;
    const QStringList planarPaths = paths(planar);
    for (const Joint& J : planar.model.joints())
        if (!planar.model.isPrescribed(planar.model.jointIndex(J.name)))
            QVERIFY2(planarPaths.contains(QString("joints.%1.motor.K1").arg(J.name.c_str())),
                     J.name.c_str());
    QVERIFY(planarPaths.contains("joints.y_b.body.mass"));
    QVERIFY(planarPaths.contains("joints.x_b.body.mass"));
    // the window's panel follows the scene it opens
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    QComboBox* box = w.sweepPanel()->parameterBox();
    QCOMPARE(box->count(), tracked.size());
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_wrist_planar_base.json"))));
    QCOMPARE(box->count(), planarPaths.size());
    QCOMPARE(box->itemData(0).toString(), QString("task.duration"));
    QVERIFY(box->findData("task.redundancy.gamma.end") >= 0);
}

void TstGui::sweepTabCancels() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    SweepPanel* sp = w.sweepPanel();
    sp->parameterBox()->setCurrentIndex(0);
    sp->fromBox()->setValue(2.0);
    sp->toBox()->setValue(4.0);
    sp->stepsBox()->setValue(40);
    sp->jobsBox()->setValue(1);
    QSignalSpy done(sp, &SweepPanel::sweepFinished);
    sp->start();
    QTest::qWait(150);
    QElapsedTimer t;
    t.start();
    sp->cancel();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 10000);
    const double latency = t.elapsed() / 1000.0;
    QTRY_VERIFY_WITH_TIMEOUT(!sp->isRunning(), 5000); // the panel's queued slot has run
    const SweepResult& r = sp->lastResult();
    QVERIFY(r.cancelled);
    int notRun = 0;
    for (const auto& p : r.points) notRun += !p.ran;
    QVERIFY(notRun > 0); // the rest was skipped
    QVERIFY(!sp->isRunning());
    qInfo("sweep cancelled after %.3f s; %d of %zu points not run", latency, notRun,
          r.points.size());
    QVERIFY(latency < 2.0);
}

void TstGui::geometrySceneSolves() {
    // A scene with a geometry section (obstacle) opens, edits and solves in the app.
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    QCOMPARE(static_cast<int>(w.scenario()->geometry.obstacles.size()), 1);
    solveInWindow(w);
    if (QTest::currentTestFailed()) return;
    const IlpResult& r = *w.lastResult();
    QCOMPARE(r.status, IlpStatus::Converged);
    QCOMPARE(r.clearance.collidingNodes, 0);
    QVERIFY(r.initialClearance.collidingNodes > 0);
    // the Clearance tab charts it: initial, optimal (the 20x grid), d_min and contact lines
    QChart* chart = nullptr;
    for (QChartView* v : w.resultCharts()->chartViews())
        if (v->chart()->title().startsWith("Clearance")) chart = v->chart();
    QVERIFY(chart);
    QCOMPARE(chart->series().size(), 4);
    const auto* optimal = static_cast<QXYSeries*>(chart->series()[1]);
    QCOMPARE(optimal->count(), kFineGrid * r.optimal.points + 1);
    double lowest = 1e9;
    for (const QPointF& p : optimal->points()) lowest = std::min(lowest, p.y());
    QCOMPARE(lowest, r.clearance.fineMinimum);
    const auto* dMin = static_cast<QXYSeries*>(chart->series()[2]);
    QCOMPARE(dMin->at(0).y(), w.scenario()->geometry.clearance);
    // the summary reports it
    const QString summary = w.findChild<QTextBrowser*>()->toPlainText();
    QVERIFY2(summary.contains("Clearance (result): smallest"), qPrintable(summary));
    QVERIFY(summary.contains("closer than d_min = 0.02 m"));
    QVERIFY(summary.contains("13 node(s) colliding"));
}

void TstGui::obstacleTableEdits_data() {
    QTest::addColumn<int>("column");
    QTest::addColumn<QString>("value");
    QTest::addColumn<bool>("accepted");
    QTest::addColumn<QString>("message");
    QTest::newRow("move") << int(ObstacleTable::Position) << "[1.0, 0.2, 0.25]" << true << "";
    QTest::newRow("resize") << int(ObstacleTable::HalfExtents) << "[0.1, 0.05, 0.02]" << true << "";
    QTest::newRow("rename") << int(ObstacleTable::Name) << "pallet" << true << "";
    QTest::newRow("flat box") << int(ObstacleTable::HalfExtents) << "[0.1, 0, 0.1]" << false
                              << "/geometry/obstacles/0/half_extents: every half extent must be "
                                 "> 0 m";
    QTest::newRow("NaN position") << int(ObstacleTable::Position) << "[nan, 0, 0]" << false
                                  << "/geometry/obstacles/0/position";
}

void TstGui::obstacleTableEdits() {
    // Move, resize, rename through the table; refused values leave the scene as it was and say
    // why; every accepted edit is undoable.
    QFETCH(int, column);
    QFETCH(QString, value);
    QFETCH(bool, accepted);
    QFETCH(QString, message);
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    ObstacleTable* t = w.obstacleTable();
    QCOMPARE(t->table()->rowCount(), 1);
    const Json before = w.sceneEditor()->document();
    const Obstacle was = w.scenario()->geometry.obstacles.at(0);
    QCOMPARE(t->edit(0, column, value), accepted);
    const Obstacle& now = w.scenario()->geometry.obstacles.at(0);
    if (!accepted) {
        QVERIFY2(t->message().startsWith(message), qPrintable(t->message()));
        QCOMPARE(w.sceneEditor()->document(), before);
        QCOMPARE(now.position, was.position);
        QCOMPARE(w.undoStack()->count(), 0);
        return;
    }
    if (column == ObstacleTable::Position) QCOMPARE(now.position, Vec3(1.0, 0.2, 0.25));
    if (column == ObstacleTable::HalfExtents)
        QCOMPARE(now.shape.halfExtents, Vec3(0.1, 0.05, 0.02));
    if (column == ObstacleTable::Name) QCOMPARE(now.name, std::string("pallet"));
    QCOMPARE(t->table()->item(0, column)->text().remove(' '), QString(value).remove(' '));
    w.undoStack()->undo();
    QCOMPARE(w.sceneEditor()->document(), before);
    QCOMPARE(w.scenario()->geometry.obstacles.at(0).position, was.position);
    QCOMPARE(w.scenario()->geometry.obstacles.at(0).shape.halfExtents, was.shape.halfExtents);
}

void TstGui::obstacleTableAddsGeometry() {
    // The paper scene has no geometry: adding an obstacle creates one (link capsules, load
    // sphere, d_min) and puts it half way along the straight path, where the initial trajectory
    // meets it; shape changes and removal are undoable, down to the scene without geometry.
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    const Json original = w.sceneEditor()->document();
    ObstacleTable* t = w.obstacleTable();
    QCOMPARE(t->table()->rowCount(), 0);
    QVERIFY(!t->setClearance("0.05")); // nothing to set it on yet
    QVERIFY(t->addObstacle("sphere"));
    QVERIFY2(t->message().contains("Added a geometry section"), qPrintable(t->message()));
    const Scenario& sc = *w.scenario();
    QCOMPARE(sc.geometry.obstacles.size(), size_t(1));
    // capsules on the links with a length: the upper arm and the forearm (the track and waist
    // frames sit at the shoulder)
    QCOMPARE(int(sc.geometry.links.size()), 2);
    QCOMPARE(sc.model.joint(sc.geometry.links[0].joint).name, std::string("theta1"));
    QCOMPARE(sc.model.joint(sc.geometry.links[1].joint).name, std::string("theta2"));
    QCOMPARE(sc.geometry.loadRadius, 0.05);
    QCOMPARE(sc.geometry.obstacles[0].shape.kind, ShapeKind::Sphere);
    QVERIFY((sc.geometry.obstacles[0].position - 0.5 * (sc.task.start + sc.task.goal)).norm() <
            1e-12);
    QCOMPARE(t->table()->rowCount(), 1);
    QVERIFY(t->setShape(0, "cylinder"));
    QCOMPARE(w.scenario()->geometry.obstacles[0].shape.kind, ShapeKind::Cylinder);
    QCOMPARE(w.scenario()->geometry.obstacles[0].shape.radius, 0.05);
    QVERIFY(t->table()->item(0, ObstacleTable::HalfLength)->flags() & Qt::ItemIsEditable);
    QVERIFY(!(t->table()->item(0, ObstacleTable::HalfExtents)->flags() & Qt::ItemIsEditable));
    QVERIFY(t->addObstacle("box"));
    QCOMPARE(w.scenario()->geometry.obstacles[1].name, std::string("obstacle 2"));
    QVERIFY(t->setClearance("0.03"));
    QCOMPARE(w.scenario()->geometry.clearance, 0.03);
    QVERIFY(!t->setClearance("-1"));
    QVERIFY2(t->message().startsWith("/geometry/clearance: must be >= 0 m"),
             qPrintable(t->message()));
    QVERIFY(t->removeObstacle(0));
    QCOMPARE(w.scenario()->geometry.obstacles.size(), size_t(1));
    QCOMPARE(w.scenario()->geometry.obstacles[0].name, std::string("obstacle 2"));
    // undo everything: back to the scene as opened
    while (w.undoStack()->canUndo()) w.undoStack()->undo();
    QCOMPARE(w.sceneEditor()->document(), original);
    QVERIFY(w.scenario()->geometry.empty());
    QCOMPARE(t->table()->rowCount(), 0);
    w.undoStack()->redo(); // the first add again
    QCOMPARE(w.scenario()->geometry.obstacles.size(), size_t(1));
}

void TstGui::obstacleTableByRowNotName() {
    // A cell edits its row's obstacle even when another obstacle is named like a row number,
    // and typing into the table (the itemChanged path, deferred) goes the same way.
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    ObstacleTable* t = w.obstacleTable();
    QVERIFY(t->addObstacle("sphere"));
    QVERIFY(t->edit(1, ObstacleTable::Name, "0"));
    QVERIFY(t->edit(0, ObstacleTable::Position, "[0.8, 0.3, 0.3]"));
    QCOMPARE(w.scenario()->geometry.obstacles[0].name, std::string("crate"));
    QCOMPARE(w.scenario()->geometry.obstacles[0].position, Vec3(0.8, 0.3, 0.3));
    QCOMPARE(w.scenario()->geometry.obstacles[1].name, std::string("0"));
    t->table()->item(1, ObstacleTable::Radius)->setText("0.08");
    QTRY_COMPARE(w.scenario()->geometry.obstacles[1].shape.radius, 0.08);
    t->table()->item(1, ObstacleTable::Radius)->setText("-1");
    QTRY_VERIFY(t->message().startsWith("/geometry/obstacles/1/radius: must be > 0 m"));
    QCOMPARE(w.scenario()->geometry.obstacles[1].shape.radius, 0.08);
    QCOMPARE(t->table()->item(1, ObstacleTable::Radius)->text(), QString("0.08"));
}

void TstGui::resultOfAnotherSceneDropped() {
    // Opening another scene while a solve runs cancels it; its result, which still arrives,
    // belongs to the old scene and is not shown against the new one.
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QVERIFY(w.runner()->isRunning());
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_wrist_planar_base.json"))));
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
    QTest::qWait(50); // the queued finished() reaches the window
    QVERIFY(!w.lastResult().has_value());
    QCOMPARE(w.resultCharts()->chartCount(), 0);
    // and the next run of the new scene shows
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 60000);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastResult().has_value(), 5000);
    QCOMPARE(int(w.lastResult()->optimal.q.rows()), 6);
}

void TstGui::obstacleTableYaw() {
    // The Yaw column turns an obstacle about z (the core then sees R = Rz(yaw)); a rotation
    // that is not one about z shows "custom", read-only; a bad number is refused; undo restores.
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    ObstacleTable* t = w.obstacleTable();
    QCOMPARE(t->table()->item(0, ObstacleTable::Yaw)->text(), QString("0"));
    QVERIFY(t->edit(0, ObstacleTable::Yaw, "30"));
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    Mat3 expect;
    expect << c, -s, 0, s, c, 0, 0, 0, 1;
    QVERIFY((w.scenario()->geometry.obstacles[0].rotation - expect).norm() < 1e-15);
    QCOMPARE(t->table()->item(0, ObstacleTable::Yaw)->text().toDouble(), 30.0);
    QVERIFY(!t->edit(0, ObstacleTable::Yaw, "north"));
    QVERIFY2(t->message().startsWith("/geometry/obstacles/0/rotation: the yaw must be a number"),
             qPrintable(t->message()));
    QVERIFY((w.scenario()->geometry.obstacles[0].rotation - expect).norm() < 1e-15);
    w.undoStack()->undo();
    QVERIFY(w.scenario()->geometry.obstacles[0].rotation.isIdentity());
    // a tilt about x is not a yaw
    Json doc = w.sceneEditor()->document();
    doc["geometry"]["obstacles"][0]["rotation"] = Json::parse("[[1,0,0],[0,0,-1],[0,1,0]]");
    QVERIFY(w.sceneEditor()->setEditedDocument(doc, "tilt"));
    QCOMPARE(t->table()->item(0, ObstacleTable::Yaw)->text(), QString("custom"));
    QVERIFY(!(t->table()->item(0, ObstacleTable::Yaw)->flags() & Qt::ItemIsEditable));
}

void TstGui::examplesOpenFromResources() {
    // every bundled scene is compiled in (resources/maxload.qrc) and opens from the menu with
    // no file behind it; Save then asks where to put it (no path kept)
    const QStringList examples = MainWindow::exampleScenes();
    const QStringList onDisk = standaloneScenes();
    QCOMPARE(examples.size(), onDisk.size());
    MainWindow w(kTestWindow);
    QMenu* menu = nullptr;
    for (QMenu* m : w.findChildren<QMenu*>())
        if (m->title() == "Open &example") menu = m;
    QVERIFY(menu);
    QCOMPARE(menu->actions().size(), examples.size());
    for (int k = 0; k < examples.size(); ++k) {
        QVERIFY(examples[k].startsWith(":/examples/"));
        menu->actions()[k]->trigger();
        const Scenario fromDisk = loadScenarioFile(scenePath(onDisk[k].toStdString())).scenario;
        QVERIFY2(w.scenario() && w.scenario()->name == fromDisk.name, qPrintable(examples[k]));
        QCOMPARE(menu->actions()[k]->text(), QString::fromStdString(fromDisk.name));
        QVERIFY(w.windowTitle().startsWith(onDisk[k]));
        QVERIFY(w.lastError().isEmpty());
    }
    QVERIFY(!w.openExample(":/examples/none.json")); // not compiled in: refused, scene kept
    QVERIFY(w.lastError().contains("is not in the app"));
    QCOMPARE(w.scenario()->name,
             loadScenarioFile(scenePath(onDisk.back().toStdString())).scenario.name);
}

void TstGui::firstStartFitsTheScreen() {
    QSettings().remove("mainWindow/geometry");
    MainWindow w(kTestWindow);
    w.show();
    const QRect area = w.screen()->availableGeometry();
    // the suite's own 800x800 screen: tst_gui_1366x768 and tst_gui_1024x768 run this
    if (area.width() < 1024)
        QSKIP(qPrintable(QString("a %1x%2 screen is smaller than the window's minimum %3x%4")
                             .arg(area.width())
                             .arg(area.height())
                             .arg(w.minimumSizeHint().width())
                             .arg(w.minimumSizeHint().height())));
    QVERIFY2(area.contains(w.geometry()), qPrintable(QString("%1,%2 %3x%4 in %5x%6")
                                                         .arg(w.x())
                                                         .arg(w.y())
                                                         .arg(w.width())
                                                         .arg(w.height())
                                                         .arg(area.width())
                                                         .arg(area.height())));
    QVERIFY(w.width() >= std::min(area.width() * 8 / 10, 1600 - 1));
}

void TstGui::helpDialogs() {
    MainWindow w(kTestWindow);
    w.show();
    auto trigger = [&](const QString& text) {
        for (QAction* a : w.findChildren<QAction*>())
            if (a->text() == text) return a->trigger(), true;
        return false;
    };
    QVERIFY(trigger("&About MaxLoad"));
    QMessageBox* about = nullptr;
    QTRY_VERIFY((about = w.findChild<QMessageBox*>("aboutDialog")) != nullptr);
    for (const char* library : {"Qt 6.", "Eigen 3.", "lp_solve 5.5", "COIN-OR Clp 1.", "Bullet "})
        QVERIFY2(about->text().contains(library), qPrintable(about->text()));
    about->close();
    QVERIFY(trigger("&Keyboard shortcuts"));
    QMessageBox* keys = nullptr;
    QTRY_VERIFY((keys = w.findChild<QMessageBox*>("shortcutsDialog")) != nullptr);
    QVERIFY2(keys->text().contains("<b>F5</b>"), qPrintable(keys->text())); // Run
    QVERIFY(keys->text().contains("Undo"));
    keys->close();
}

namespace {
/// The largest y of a chart's series `k` at x = 0 on its line (the window's top at rest).
double lineAtRest(QChart* c, int k) {
    const auto* s = static_cast<QXYSeries*>(c->series()[k]);
    const QPointF a = s->at(0), b = s->at(1);
    return a.y() + (b.y() - a.y()) * (0.0 - a.x()) / (b.x() - a.x());
}
} // namespace

void TstGui::motorEditorEditsAndDraws() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    MotorEditor* m = w.motorEditor();
    const int theta1 = 1;
    QCOMPARE(m->table()->rowCount(), w.scenario()->model.dof());
    QCOMPARE(m->table()->item(theta1, MotorEditor::Joint)->text(),
             QString("theta1 (N·m, N·m·s/rad)"));
    const double k1 = w.scenario()->model.joint(theta1).motor.K1;
    m->selectJoint(theta1);
    QCOMPARE(lineAtRest(m->chart(), 0), k1); // the motor's upper line: K1 at rest
    // an edit: the core takes it, the window follows, undo and redo round-trip
    QVERIFY(m->edit(theta1, MotorEditor::K1, "140"));
    QCOMPARE(w.scenario()->model.joint(theta1).motor.K1, 140.0);
    QCOMPARE(lineAtRest(m->chart(), 0), 140.0);
    const double r = w.scenario()->task.torqueReserve;
    QVERIFY(std::fabs(lineAtRest(m->chart(), 2) - (1 - r) * 140.0) < 1e-9); // the plan's
    w.undoStack()->undo();
    QCOMPARE(w.scenario()->model.joint(theta1).motor.K1, k1);
    QCOMPARE(m->table()->item(theta1, MotorEditor::K1)->text().toDouble(), k1);
    QCOMPARE(lineAtRest(m->chart(), 0), k1);
    w.undoStack()->redo();
    QCOMPARE(w.scenario()->model.joint(theta1).motor.K1, 140.0);
    // an invalid value: the core's message beside the table, nothing changed
    QVERIFY(!m->edit(theta1, MotorEditor::K2, "-3"));
    QVERIFY2(m->message().contains("motor/K2"), qPrintable(m->message()));
    QCOMPARE(
        w.scenario()->model.joint(theta1).motor.K2,
        loadScenarioFile(scenePath("puma_tracked.json")).scenario.model.joint(theta1).motor.K2);
    // after a solve: the operating points of the result, one per torque node
    solveInWindow(w, 60000);
    if (QTest::currentTestFailed()) return;
    QCOMPARE(m->chart()->series().size(), 5);
    const auto* points = static_cast<QXYSeries*>(m->chart()->series()[4]);
    QCOMPARE(points->count(), int(w.lastResult()->optimal.tau.cols()));
    QCOMPARE(points->at(3).y(), w.lastResult()->optimal.tau(theta1, 3));
}

void TstGui::wheeledBaseInTheEditorsAndCharts() {
    // a differential drive: the Motors editor lists the actuators (the wheels share
    // base.wheel_motor; the pose joints have no motor), and a result has a Stability tab with
    // the margin over time and the ZMP over the polygon
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_diffdrive_tipover.json"))));
    MotorEditor* m = w.motorEditor();
    QCOMPARE(m->table()->rowCount(), 5);
    QCOMPARE(m->table()->item(0, MotorEditor::Joint)->text(),
             QString("wheel_left (N·m, N·m·s/rad)"));
    QCOMPARE(m->table()->item(2, MotorEditor::Joint)->text(), QString("theta0 (N·m, N·m·s/rad)"));
    QVERIFY(m->edit(1, MotorEditor::K1, "25"));
    QCOMPARE(w.scenario()->model.base().drive.leftMotor.K1, 25.0);
    QCOMPARE(w.scenario()->model.base().drive.rightMotor.K1, 25.0);
    w.undoStack()->undo();
    QCOMPARE(w.scenario()->model.base().drive.rightMotor.K1, 20.0);
    solveInWindow(w, 120000);
    if (QTest::currentTestFailed()) return;
    auto* charts = w.resultCharts();
    QWidget* stability = nullptr;
    for (int k = 0; k < charts->count(); ++k)
        if (charts->tabText(k) == "Stability") stability = charts->widget(k);
    QVERIFY(stability);
    QCOMPARE(stability->findChildren<QChartView*>().size(), 2);
    // the optimal margin line: one point per node, none below the margin the rows keep
    const QChart* c = stability->findChildren<QChartView*>().front()->chart();
    const auto* optimal = static_cast<QXYSeries*>(c->series()[1]);
    QCOMPARE(optimal->count(), w.lastResult()->optimal.points + 1);
    for (int k = 0; k < optimal->count(); ++k) QVERIFY(optimal->at(k).y() >= 0.02 - 1e-6);
}

namespace {
/// Whether a series of the chart named `name` passes through (x, y) (to 1e-9 m).
bool seriesHasPoint(const QChart* c, const QString& name, double x, double y) {
    for (auto* s : c->series())
        if (auto* xy = qobject_cast<QXYSeries*>(s); xy && xy->name() == name)
            for (const QPointF& p : xy->points())
                if (std::abs(p.x() - x) < 1e-9 && std::abs(p.y() - y) < 1e-9) return true;
    return false;
}
} // namespace

void TstGui::baseEditorEditsAndPreviews() {
    // the tip-over scene's base: every value validated by the core as typed (a refusal names
    // its pointer and leaves the scene as it was), undoable, and the top view follows
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_diffdrive_tipover.json"))));
    w.show();
    w.showBaseEditor();
    BaseEditor* b = w.baseEditor();
    QCOMPARE(b->kind(), QString("differential_drive"));
    for (const char* k : {"support polygon", "less the margin (20 mm)", "wheels", "casters",
                          "arm's mount (theta0)", "centre of mass at rest (start)"})
        QVERIFY2(b->legend().contains(k), qPrintable(b->legend()));
    // the mark against the core's margin at the start pose, at rest and empty
    const Scenario& sc = *w.scenario();
    const VecX q0 = *w.sceneEditor()->initial().startPose;
    const VecX zero = VecX::Zero(q0.size());
    const StabilityMargin s = stabilityMargin(sc, q0, zero, zero, 0.0);
    QVERIFY(s.margin > 0.02);
    QVERIFY2(b->standMark().contains(
                 QString("%1 mm inside edge %2").arg(s.margin * 1e3, 0, 'f', 1).arg(s.edge)),
             qPrintable(b->standMark()));
    // the wheels' contacts are polygon vertices at (-d, -/+ b/2)
    QVERIFY(seriesHasPoint(b->preview(), "support polygon", -0.25, 0.11));
    QVERIFY(!b->edit(BaseEditor::TrackWidth, "0"));
    QVERIFY2(b->message().contains("/base/track_width") && b->message().contains("must be > 0"),
             qPrintable(b->message()));
    QCOMPARE(w.scenario()->model.base().drive.trackWidth, 0.22);
    QVERIFY(!b->edit(BaseEditor::WheelRadius, "0"));
    QVERIFY2(b->message().contains("/base/wheel_radius"), qPrintable(b->message()));
    QVERIFY(b->edit(BaseEditor::TrackWidth, "0.3"));
    QVERIFY(b->message().isEmpty());
    QCOMPARE(w.scenario()->model.base().drive.trackWidth, 0.3);
    QVERIFY(seriesHasPoint(b->preview(), "support polygon", -0.25, 0.15));
    QVERIFY(b->edit(BaseEditor::MotorK1, "25"));
    QCOMPARE(w.scenario()->model.base().drive.rightMotor.K1, 25.0);
    w.undoStack()->undo();
    w.undoStack()->undo();
    QCOMPARE(w.scenario()->model.base().drive.trackWidth, 0.22);
    QCOMPARE(b->field(BaseEditor::TrackWidth)->text(), QString("0.22"));
    QVERIFY(seriesHasPoint(b->preview(), "support polygon", -0.25, 0.11));
    // casters: one removed leaves a triangle; moved onto the axle's line, no polygon is left
    QVERIFY(b->removePoint(BaseEditor::Points::Casters, 0));
    QCOMPARE(w.scenario()->model.base().drive.casters.size(), size_t(1));
    QCOMPARE(basePolygon(*w.scenario()).size(), size_t(3));
    QVERIFY(!b->editPoint(BaseEditor::Points::Casters, 0, 0, "-0.25"));
    QVERIFY2(b->message().contains("/base/casters") &&
                 b->message().contains("leave no support polygon"),
             qPrintable(b->message()));
    QCOMPARE(b->table(BaseEditor::Points::Casters)->item(0, 0)->text(), QString("0.35"));
    QVERIFY(!b->removePoint(BaseEditor::Points::Casters, 0));
    QVERIFY2(b->message().contains("/base/casters"), qPrintable(b->message()));
    QVERIFY(b->addPoint(BaseEditor::Points::Casters));
    QCOMPARE(w.scenario()->model.base().drive.casters.back(), Eigen::Vector2d(0.35, 0.08));
    // a margin wider than the robot stands inside: accepted, and the mark says the rows
    // cannot start from there
    QVERIFY(b->edit(BaseEditor::Margin, "0.07"));
    QVERIFY2(b->standMark().contains("within the margin of 70.0 mm"), qPrintable(b->standMark()));
    w.undoStack()->undo();
    QVERIFY(b->setStabilityEnabled(false));
    QVERIFY(!w.scenario()->stability.enabled);
    w.undoStack()->undo();
    QVERIFY(w.scenario()->stability.enabled);
    // the polygon: its first vertices are the contacts' hull, then edited as a table
    QVERIFY(b->addPoint(BaseEditor::Points::Polygon));
    QVERIFY(w.scenario()->stability.known());
    QCOMPARE(b->table(BaseEditor::Points::Polygon)->rowCount(), 4);
    QVERIFY(b->addPoint(BaseEditor::Points::Polygon, 1));
    QCOMPARE(w.scenario()->stability.polygon.size(), size_t(5));
    for (int k = 0; k < 2; ++k) QVERIFY(b->removePoint(BaseEditor::Points::Polygon, 0));
    QVERIFY(!b->removePoint(BaseEditor::Points::Polygon, 0));
    QVERIFY2(b->message().contains("/stability/polygon") && b->message().contains("three"),
             qPrintable(b->message()));
    // the top view to scale: a metre as long across as up
    QTest::qWait(50);
    const QChart* c = b->preview();
    const auto* ax = static_cast<QValueAxis*>(c->axes(Qt::Horizontal).front());
    const auto* ay = static_cast<QValueAxis*>(c->axes(Qt::Vertical).front());
    const double sx = (ax->max() - ax->min()) / c->plotArea().width(),
                 sy = (ay->max() - ay->min()) / c->plotArea().height();
    QVERIFY2(std::abs(sx / sy - 1) < 0.01, qPrintable(QString("%1 vs %2 m/px").arg(sx).arg(sy)));
    // and everything drawn is in view
    for (auto* series : c->series())
        for (const QPointF& p : static_cast<QXYSeries*>(series)->points())
            QVERIFY2(
                p.x() >= ax->min() && p.x() <= ax->max() && p.y() >= ay->min() &&
                    p.y() <= ay->max(),
                qPrintable(QString("%1 at (%2, %3)").arg(series->name()).arg(p.x()).arg(p.y())));
}

void TstGui::baseEditorChangesTheKind() {
    // the paper scene put on wheels and back, each one undoable step; the scene on wheels
    // has its initial trajectory
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    BaseEditor* b = w.baseEditor();
    const Json original = w.sceneEditor()->document();
    QCOMPARE(b->kind(), QString("rail"));
    QVERIFY(b->field(BaseEditor::WheelRadius)->isHidden() ||
            !b->field(BaseEditor::WheelRadius)->isVisibleTo(b));
    QVERIFY(b->standMark().contains("No support polygon"));
    QVERIFY(b->setKind("differential_drive"));
    QCOMPARE(b->kind(), QString("differential_drive"));
    QCOMPARE(w.scenario()->model.dof(), 6);
    QVERIFY2(b->notes().contains("hold_theta0"), qPrintable(b->notes()));
    QVERIFY(w.sceneEditor()->initial().trajectory);
    QCOMPARE(b->field(BaseEditor::WheelRadius)->text(), QString("0.1"));
    QVERIFY(b->legend().contains("wheels"));
    w.undoStack()->undo();
    QCOMPARE(b->kind(), QString("rail"));
    QVERIFY(w.sceneEditor()->document() == original);
    w.undoStack()->redo();
    QVERIFY(b->setKind("rail"));
    QCOMPARE(w.scenario()->model.dof(), 4);
    QCOMPARE(w.scenario()->model.redundancy().size(), size_t(1));
    // a rail's tip-over rows need a polygon: switched on, it gets a square to edit
    QVERIFY(b->setStabilityEnabled(true));
    QCOMPARE(w.scenario()->stability.polygon.size(), size_t(4));
    QVERIFY(b->legend().contains("support polygon"));
    QVERIFY(!b->setKind("fixed"));
    QCOMPARE(b->kind(), QString("rail"));
}

void TstGui::motorEditorFitsTheDock() {
    // every joint's K1 and K2 in view without scrolling, in the dock as the window first starts
    // (tst_gui_1366x768 runs it on a laptop's screen)
    QSettings().remove("mainWindow/geometry");
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_wrist_planar_base.json"))));
    w.show();
    if (w.screen()->availableGeometry().width() < 1280)
        QSKIP("the suite's 800x800 screen: tst_gui_1366x768 runs this");
    auto* tabs = w.motorEditor()->parentWidget();
    while (tabs && !qobject_cast<QTabWidget*>(tabs)) tabs = tabs->parentWidget();
    QVERIFY(tabs);
    static_cast<QTabWidget*>(tabs)->setCurrentWidget(w.motorEditor());
    QTest::qWait(20);
    QTableWidget* t = w.motorEditor()->table();
    const QRect view = t->viewport()->rect();
    for (int row = 0; row < t->rowCount(); ++row)
        for (int col : {int(MotorEditor::K1), int(MotorEditor::K2)}) {
            const QRect cell = t->visualItemRect(t->item(row, col));
            QVERIFY2(view.contains(cell),
                     qPrintable(QString("row %1 column %2").arg(row).arg(col)));
        }
    QVERIFY(!t->horizontalScrollBar()->isVisible());
    QVERIFY(!t->verticalScrollBar()->isVisible());
}

void TstGui::previewFollowsEdits() {
    // before any solve the summary shows what needs no ILP: the initial trajectory's capacity
    // and limiting joint, recomputed as the scene is edited
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    auto summary = [&] { return w.findChild<QTextBrowser*>()->toPlainText(); };
    QVERIFY2(summary().contains("fixed-path capacity m_L = 1.910713 kg (theta1 reaches its upper "
                                "torque limit at t = 2.4 s)"),
             qPrintable(summary()));
    QVERIFY(w.motorEditor()->edit(1, MotorEditor::K1, "40")); // theta1's stall torque
    Trajectory t = initialTrajectory(*w.scenario(), 0.0);
    const FixedPathCapacity cap = fixedPathCapacity(*w.scenario(), t);
    QVERIFY(std::fabs(cap.capacity - 1.910713) > 0.1);
    QVERIFY2(
        summary().contains(QString("fixed-path capacity m_L = %1 kg").arg(cap.capacity, 0, 'f', 6)),
        qPrintable(summary()));
    // a goal off the track: the scene is valid, its initial trajectory cannot be built, and the
    // preview says why before Run is pressed
    QVERIFY(w.sceneEditor()->setValue("task.goal", "[3.0, 0.4, 0.3]"));
    QVERIFY2(summary().contains("/task/goal: the goal point needs x_b"), qPrintable(summary()));
    w.undoStack()->undo();
    QVERIFY2(
        summary().contains(QString("fixed-path capacity m_L = %1 kg").arg(cap.capacity, 0, 'f', 6)),
        qPrintable(summary()));
}

void TstGui::taskEditorEditsAndMarks() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    TaskEditor* t = w.taskEditor();
    QCOMPARE(t->field(TaskEditor::StartX)->text(), QString("0.5"));
    QCOMPARE(t->field(TaskEditor::GoalY)->text(), QString("0.4"));
    QVERIFY2(t->goalMark().contains("reachable; det(J_a) = "), qPrintable(t->goalMark()));
    // an edit of one coordinate: the point changes, the mark is recomputed, undo and redo
    const int steps = w.undoStack()->count();
    QVERIFY(t->edit(TaskEditor::GoalX, "1.2"));
    QCOMPARE(w.scenario()->task.goal.x(), 1.2);
    QCOMPARE(w.scenario()->task.goal.y(), 0.4);
    QCOMPARE(w.undoStack()->count(), steps + 1);
    QVERIFY(t->edit(TaskEditor::GoalX, "1.2")); // the same value again: no undo step
    QCOMPARE(w.undoStack()->count(), steps + 1);
    w.undoStack()->undo();
    QCOMPARE(w.scenario()->task.goal.x(), 1.3);
    QCOMPARE(t->field(TaskEditor::GoalX)->text(), QString("1.3"));
    w.undoStack()->redo();
    QCOMPARE(t->field(TaskEditor::GoalX)->text(), QString("1.2"));
    // out of the track's reach: a valid scene, but its mark says why before any solve
    QVERIFY(t->edit(TaskEditor::GoalX, "3.0"));
    QVERIFY2(t->goalMark().contains("/task/goal: the goal point needs x_b"),
             qPrintable(t->goalMark()));
    QVERIFY2(t->startMark().contains("reachable"), qPrintable(t->startMark()));
    w.undoStack()->undo();
    QVERIFY(t->goalMark().contains("reachable; det(J_a)"));
    // refused values: the core's message under the form, nothing changed
    const double T = w.scenario()->task.duration;
    QVERIFY(!t->edit(TaskEditor::Duration, "-1"));
    QVERIFY2(t->message().startsWith("/task/duration"), qPrintable(t->message()));
    QCOMPARE(w.scenario()->task.duration, T);
    QCOMPARE(t->field(TaskEditor::Duration)->text(), QString::number(T));
    QVERIFY(!t->edit(TaskEditor::StartZ, "high"));
    QVERIFY2(t->message().contains("/task/start"), qPrintable(t->message()));
    QCOMPARE(w.scenario()->task.start.z(), 0.3);
    QVERIFY(t->edit(TaskEditor::Points, "40"));
    QCOMPARE(w.scenario()->task.points, 40);
    QVERIFY(t->message().isEmpty());
    QVERIFY(t->setTimeLaw("quintic"));
    QCOMPARE(w.sceneEditor()->document()["task"]["time_law"].get<std::string>(),
             std::string("quintic"));
}

void TstGui::redundancyEditorEditsAndDraws() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    RedundancyEditor* r = w.redundancyEditor();
    QCOMPARE(r->table()->rowCount(), 1);
    QCOMPARE(r->table()->item(0, RedundancyEditor::Function)->text(), QString("beta"));
    QCOMPARE(r->table()->item(0, RedundancyEditor::Start)->text().toDouble(), 45.0); // pi/4
    QCOMPARE(r->table()->item(0, RedundancyEditor::End)->text().toDouble(), 72.0);   // 2 pi/5
    // the chart: beta over the motion, and theta2 = beta - pi that it prescribes
    auto first = [&](int k) { return static_cast<QXYSeries*>(r->chart()->series()[k])->at(0).y(); };
    auto last = [&](int k) {
        const auto* s = static_cast<QXYSeries*>(r->chart()->series()[k]);
        return s->at(s->count() - 1).y();
    };
    QCOMPARE(r->chart()->series().size(), 2);
    QVERIFY(std::fabs(first(0) - 45.0) < 1e-9 && std::fabs(last(0) - 72.0) < 1e-9);
    QVERIFY(std::fabs(first(1) - (45.0 - 180.0)) < 1e-9);
    // an edit in degrees: radians in the scene, the chart follows; undo and redo
    QVERIFY(r->edit(0, RedundancyEditor::Start, "50"));
    QVERIFY(std::fabs(w.scenario()->task.redundancyStart[0] - 50.0 * M_PI / 180.0) < 1e-15);
    QVERIFY(std::fabs(first(0) - 50.0) < 1e-9);
    QVERIFY(std::fabs(first(1) - (50.0 - 180.0)) < 1e-9);
    w.undoStack()->undo();
    QVERIFY(std::fabs(w.scenario()->task.redundancyStart[0] - M_PI / 4) < 1e-15);
    QVERIFY(std::fabs(first(0) - 45.0) < 1e-9);
    w.undoStack()->redo();
    QCOMPARE(r->table()->item(0, RedundancyEditor::Start)->text().toDouble(), 50.0);
    // refused: the core's message, nothing changed
    QVERIFY(!r->edit(0, RedundancyEditor::End, "north"));
    QVERIFY2(r->message().contains("/task/redundancy/beta/end"), qPrintable(r->message()));
    QVERIFY(std::fabs(w.scenario()->task.redundancyEnd[0] - 2 * M_PI / 5) < 1e-15);
}

void TstGui::linksEditorEditsAndChecks() {
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    LinksEditor* l = w.linksEditor();
    l->selectJoint(0); // theta0, the waist column: I = diag(0.2, 0.2, 0), semi-definite
    QCOMPARE(l->length(), QString("0")); // theta1 sits on its axis: no offset
    QVERIFY2(l->inertiaMark().startsWith("symmetric, positive semi-definite"),
             qPrintable(l->inertiaMark()));
    l->selectJoint(1);
    const Joint& before = w.scenario()->model.joint(1);
    const double mass = before.body.mass;
    QVERIFY(l->editMass("11.5"));
    QCOMPARE(w.scenario()->model.joint(1).body.mass, 11.5);
    w.undoStack()->undo();
    QCOMPARE(w.scenario()->model.joint(1).body.mass, mass);
    w.undoStack()->redo();
    QCOMPARE(w.scenario()->model.joint(1).body.mass, 11.5);
    QCOMPARE(l->joint(), 1); // the joint shown survives the edits
    // the COM as x, y, z
    QVERIFY(l->editCom(2, "0.05"));
    QVERIFY(std::fabs(w.sceneEditor()->document()["joints"][1]["body"]["com"][2].get<double>() -
                      0.05) < 1e-15);
    // an inertia that no body has: marked as typed, refused by the core, nothing changed
    const Json inertia = w.sceneEditor()->document()["joints"][1]["body"]["inertia"];
    QVERIFY(!l->editInertia(0, 0, "-1"));
    QVERIFY2(l->message().contains("inertia tensor must be positive semi-definite"),
             qPrintable(l->message()));
    QCOMPARE(w.sceneEditor()->document()["joints"][1]["body"]["inertia"], inertia);
    QVERIFY2(l->inertiaMark().startsWith("symmetric, positive"), qPrintable(l->inertiaMark()));
    QVERIFY(!l->editInertia(0, 1, "0.3")); // (0, 1) without (1, 0): not symmetric
    QVERIFY2(l->message().contains("symmetric"), qPrintable(l->message()));
    QVERIFY(l->message().contains("/joints/1/body/inertia"));
    QCOMPARE(w.sceneEditor()->document()["joints"][1]["body"]["inertia"], inertia);
}

void TstGui::chartsFollowThePalette() {
    // a dark desktop palette: every chart in Qt Charts' dark theme; back to light after
    const QPalette light = QApplication::palette();
    QPalette dark = light;
    dark.setColor(QPalette::Window, QColor(40, 40, 40));
    dark.setColor(QPalette::Base, QColor(30, 30, 30));
    dark.setColor(QPalette::WindowText, Qt::white);
    dark.setColor(QPalette::Text, Qt::white);
    QApplication::setPalette(dark);
    {
        MainWindow w(kTestWindow);
        QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
        QCOMPARE(w.motorEditor()->chart()->theme(), QChart::ChartThemeDark);
        QCOMPARE(w.redundancyEditor()->chart()->theme(), QChart::ChartThemeDark);
        solveInWindow(w, 60000);
        if (QTest::currentTestFailed()) return;
        QVERIFY(!w.resultCharts()->chartViews().isEmpty());
        for (QChartView* v : w.resultCharts()->chartViews())
            QCOMPARE(v->chart()->theme(), QChart::ChartThemeDark);
    }
    QApplication::setPalette(light);
    MainWindow w(kTestWindow);
    QCOMPARE(w.motorEditor()->chart()->theme(), QChart::ChartThemeLight);
}

void TstGui::layoutRestored() {
    // the dock's place and the editor shown come back at the next start (QSettings)
    QString editor;
    {
        MainWindow w(kTestWindow);
        w.show();
        auto* dock = w.findChild<QDockWidget*>("scenarioDock");
        QVERIFY(dock);
        w.addDockWidget(Qt::RightDockWidgetArea, dock);
        w.showLinksEditor();
        editor = "Links";
        w.close();
    }
    MainWindow w(kTestWindow);
    w.show();
    auto* dock = w.findChild<QDockWidget*>("scenarioDock");
    QCOMPARE(w.dockWidgetArea(dock), Qt::RightDockWidgetArea);
    QTabWidget* tabs = nullptr;
    for (QTabWidget* t : dock->findChildren<QTabWidget*>()) tabs = t;
    QVERIFY(tabs);
    QCOMPARE(tabs->tabText(tabs->currentIndex()), editor);
    w.addDockWidget(Qt::LeftDockWidgetArea, dock); // as the other tests expect it
    w.showTaskEditor();
    w.close();
}

namespace {
/// Whether x is 1, 2 or 5 times a power of ten (to 1e-9 relative).
bool roundNumber(double x) {
    if (!(x > 0)) return false;
    const double q = x / std::pow(10.0, std::floor(std::log10(x) + 1e-12));
    return std::fabs(q - 1) < 1e-9 || std::fabs(q - 2) < 1e-9 || std::fabs(q - 5) < 1e-9 ||
           std::fabs(q - 10) < 1e-9;
}
/// The axis ticks at multiples of a round step: dynamic ticks anchored at 0, or fixed ticks
/// from a multiple of their round step.
QString tickProblem(const QValueAxis* a) {
    if (a->tickType() == QValueAxis::TicksDynamic) {
        if (!roundNumber(a->tickInterval()) || std::fabs(a->tickAnchor()) > 0)
            return QString("ticks every %1 from %2").arg(a->tickInterval()).arg(a->tickAnchor());
        return {};
    }
    const double step = (a->max() - a->min()) / (a->tickCount() - 1);
    const double k = a->min() / step;
    if (!roundNumber(step) || std::fabs(k - std::round(k)) > 1e-6)
        return QString("%1 ticks from %2 to %3").arg(a->tickCount()).arg(a->min()).arg(a->max());
    return {};
}
} // namespace

void TstGui::chartsReadWell_data() {
    QTest::addColumn<QString>("scene");
    for (const QString& f : openableScenes()) QTest::newRow(qPrintable(f)) << f;
}

void TstGui::chartsReadWell() {
    // every result chart of every bundled scene, solved (tst_gui_1366x768 runs it on a laptop's
    // screen): each tab's legend names every series of its charts in full, wrapped, never
    // elided (the charts' own legends, which elided four entries to "tau_...", are hidden); each
    // value axis ticks at multiples of 1, 2 or 5 times a power of ten, zoomed too
    QFETCH(QString, scene);
    QSettings().remove("mainWindow/geometry");
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(scenePath(scene.toStdString()))));
    solveInWindow(w);
    if (QTest::currentTestFailed()) return;
    ResultCharts* charts = w.resultCharts();
    int axes = 0, pages = 0;
    for (int k = 0; k < charts->count(); ++k) {
        QWidget* page = charts->widget(k);
        auto* legend = page->findChild<QLabel*>("legend");
        if (!legend) continue; // (the m_L chart, the Why and Sweep panels)
        charts->setCurrentIndex(k);
        QCoreApplication::processEvents();
        QStringList named;
        for (QChartView* v : page->findChildren<QChartView*>()) {
            if (!charts->chartViews().contains(v)) continue;
            QVERIFY2(!v->chart()->legend()->isVisible(), qPrintable(v->chart()->title()));
            // a strip names its rows beside them (the torque strips, the Utilization tab's)
            const bool strip = charts->torqueStrips().contains(v) ||
                               v->chart()->title().startsWith("Active constraints");
            QCOMPARE(v->chart()->property("sharedLegend").toBool(), !strip);
            for (QAbstractSeries* ser : v->chart()->series())
                if (!strip && !ser->name().isEmpty() && !named.contains(ser->name()))
                    named << ser->name();
            for (QAbstractAxis* a : v->chart()->axes()) {
                const auto* va = qobject_cast<QValueAxis*>(a);
                // (a category axis: rows named, not ticks)
                if (!va || !va->isVisible() || qobject_cast<QCategoryAxis*>(a)) continue;
                const QString problem = tickProblem(va);
                QVERIFY2(problem.isEmpty(),
                         qPrintable(QString("%1, %2 axis \"%3\": %4")
                                        .arg(v->chart()->title())
                                        .arg(a->orientation() == Qt::Horizontal ? "x" : "y")
                                        .arg(a->titleText())
                                        .arg(problem)));
                ++axes;
            }
        }
        if (named.isEmpty()) continue;
        ++pages;
        QVERIFY2(legend->isVisible(), qPrintable(charts->tabText(k)));
        const QStringList entries = legend->property("entries").toStringList();
        QCOMPARE(entries, named);
        // in full: the label holds its wrapped text (a QLabel wraps, it does not elide)
        QVERIFY(legend->wordWrap());
        QVERIFY2(legend->height() >= legend->heightForWidth(legend->width()),
                 qPrintable(QString("%1: %2 px of %3")
                                .arg(charts->tabText(k))
                                .arg(legend->height())
                                .arg(legend->heightForWidth(legend->width()))));
    }
    QVERIFY(pages >= 5 && axes >= 20);
    // and the m_L chart's load axis, the Motors and Redundancy editors' charts
    for (QChart* c :
         {w.loadChart()->chart(), w.motorEditor()->chart(), w.redundancyEditor()->chart()})
        for (QAbstractAxis* a : c->axes())
            if (const auto* va = qobject_cast<QValueAxis*>(a); va && a->isVisible())
                QVERIFY2(tickProblem(va).isEmpty() || a->titleText() == "LP solve",
                         qPrintable(c->title() + ": " + tickProblem(va)));
    // zoomed in, the ticks stay round
    QChartView* first = charts->chartViews().front();
    first->chart()->zoom(3.7);
    for (QAbstractAxis* a : first->chart()->axes())
        if (const auto* va = qobject_cast<QValueAxis*>(a))
            QVERIFY2(tickProblem(va).isEmpty(), qPrintable(tickProblem(va)));
}

void TstGui::presentationMode() {
    // View > Present (F11): full screen; the chosen chart, a copy of the result's with its
    // points, fills the tabs' place; its fonts and the summary's at 1.6x; F11 again puts the
    // window back as it was
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    solveInWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* summary = w.findChild<QTextBrowser*>("summary");
    const double summaryPoints = summary->font().pointSizeF();
    const QRect before = w.geometry();
    w.setPresenting(true);
    QTRY_VERIFY(w.isFullScreen());
    PresentationView* p = w.presentation();
    QVERIFY(p->isVisible() && !w.resultCharts()->isVisible());
    QVERIFY(!w.findChild<QDockWidget*>("scenarioDock")->isVisible());
    QVERIFY(p->choose("Torques (Figs. 6-8): theta1"));
    QChart* shown = p->view()->chart();
    QCOMPARE(shown->title(), QString("theta1"));
    QChart* source = nullptr;
    for (QChartView* v : w.resultCharts()->chartViews())
        if (v->chart()->title() == "theta1" &&
            v->chart()->axes(Qt::Horizontal).front()->titleText() == "t [s]")
            source = v->chart();
    QVERIFY(source);
    QCOMPARE(shown->series().size(), source->series().size());
    const auto* a = static_cast<QXYSeries*>(source->series().back());
    const auto* b = static_cast<QXYSeries*>(shown->series().back());
    QCOMPARE(b->points(), a->points());
    QCOMPARE(b->name(), a->name());
    const QList<QPointF> firstResult = a->points(); // (the chart goes with its result)
    // large: 1.5x and more
    QVERIFY(shown->titleFont().pointSizeF() >= 1.5 * source->titleFont().pointSizeF());
    for (int k = 0; k < 2; ++k)
        QVERIFY(shown->axes()[k]->labelsFont().pointSizeF() >=
                1.5 * source->axes()[k]->labelsFont().pointSizeF());
    QVERIFY(summary->font().pointSizeF() >= 1.5 * summaryPoints);
    // the chart fills its half of the screen (without a 3D view here, the summary the other)
    const QRect screen = w.screen()->geometry();
    QTRY_VERIFY2(p->view()->width() >= 45 * screen.width() / 100 &&
                     p->view()->height() >= 80 * screen.height() / 100,
                 qPrintable(QString("%1x%2 on %3x%4")
                                .arg(p->view()->width())
                                .arg(p->view()->height())
                                .arg(screen.width())
                                .arg(screen.height())));
    // a new result (theta1's K1 raised): the same chart, of it, point by point
    QVERIFY(w.sceneEditor()->setValue("joints.theta1.motor.K1", "33"));
    solveInWindow(w);
    QTRY_COMPARE(p->view()->chart()->title(), QString("theta1"));
    for (QChartView* v : w.resultCharts()->chartViews())
        if (v->chart()->title() == "theta1" &&
            v->chart()->axes(Qt::Horizontal).front()->titleText() == "t [s]")
            source = v->chart();
    QCOMPARE(static_cast<QXYSeries*>(p->view()->chart()->series().back())->points(),
             static_cast<QXYSeries*>(source->series().back())->points());
    QVERIFY(static_cast<QXYSeries*>(source->series().back())->points() != firstResult);
    // F11 ends it
    QTest::keyClick(&w, Qt::Key_F11);
    QTRY_VERIFY(!w.isFullScreen());
    QVERIFY(!w.isPresenting() && !p->isVisible() && w.resultCharts()->isVisible());
    QTRY_VERIFY(w.findChild<QDockWidget*>("scenarioDock")->isVisible());
    QCOMPARE(summary->font().pointSizeF(), summaryPoints);
    QTRY_COMPARE(w.geometry().size(), before.size());
    // closed while presenting: the next start has the layout presenting replaced
    w.setPresenting(true);
    QTRY_VERIFY(w.isFullScreen());
    w.close();
    MainWindow again(kTestWindow);
    again.show();
    QVERIFY(!again.isFullScreen() && !again.isPresenting());
    QTRY_VERIFY(again.findChild<QDockWidget*>("scenarioDock")->isVisible());
    QVERIFY(again.resultCharts()->isVisible());
}

void TstGui::runsKeptAndCompared() {
    // two runs, the default scene and then theta1's K1 raised by 10 %: both kept with the
    // change in words; compared, the table's m_L is each run's JSON m_load to the printed
    // digits, the first run is drawn beside the second on the charts; the first run's scene
    // restored as one undoable edit
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    solveInWindow(w);
    if (QTest::currentTestFailed()) return;
    QVERIFY(w.sceneEditor()->setValue("joints.theta1.motor.K1", "33"));
    solveInWindow(w);
    if (QTest::currentTestFailed()) return;
    RunsPanel* runs = w.runsPanel();
    QTRY_COMPARE(runs->runCount(), 2);
    QCOMPARE(runs->run(0).change, QString("the first run"));
    QVERIFY2(runs->run(1).change.contains("joints.theta1.motor.K1: 30.0 -> 33"),
             qPrintable(runs->run(1).change));
    runs->compare(0, 1);
    QTableWidget* t = runs->comparison();
    QCOMPARE(t->rowCount(), RunsPanel::comparedQuantities().size());
    for (int k = 0; k < 2; ++k) {
        const KeptRun& run = runs->run(k);
        const auto json = resultSummaryJson(run.scenario, run.result);
        const double printed = t->item(0, k)->text().toDouble();
        const int digits = int(t->item(0, k)->text().section('.', 1).size());
        QVERIFY2(std::fabs(printed - json["m_load"].get<double>()) <= 0.5 * std::pow(10.0, -digits),
                 qPrintable(t->item(0, k)->text()));
        QCOMPARE(t->item(1, k)->text(),
                 run.result.tracking.executable ? QString("yes") : QString("no"));
        QCOMPARE(t->item(4, k)->text(), QString::number(run.result.lpSolves));
    }
    QVERIFY(runs->run(1).result.loadMass > runs->run(0).result.loadMass); // (a stronger shoulder)
    // the first run beside the second on the charts: its q, node by node
    const auto beside = w.resultCharts()->iterateSeries();
    QVERIFY(!beside.isEmpty());
    QCOMPARE(beside.front()->name(), QString("run 1"));
    for (int j = 0; j <= runs->run(0).result.optimal.points; j += 10)
        QCOMPARE(beside.front()->at(j).y(), runs->run(0).result.optimal.q(0, j));
    // selecting one row ends the comparison: the last result again, with its own scene
    runs->list()->clearSelection();
    runs->list()->selectRow(0);
    QVERIFY(w.resultCharts()->iterateSeries().isEmpty());
    {
        QChart* q0 = w.resultCharts()->chartViews().front()->chart();
        const auto* optimal = static_cast<QXYSeries*>(q0->series()[1]);
        QCOMPARE(optimal->at(20).y(), runs->run(1).result.optimal.q(0, 20));
    }
    // run 1's scene back, and undone
    const Json second = w.sceneEditor()->document();
    QSignalSpy restore(runs, &RunsPanel::restoreRequested);
    runs->list()->clearSelection();
    runs->list()->selectRow(0);
    auto* button = runs->findChild<QPushButton*>();
    QVERIFY(button && button->isEnabled());
    button->click();
    QCOMPARE(restore.count(), 1);
    QCOMPARE(w.sceneEditor()->document(), runs->run(0).document);
    w.undoStack()->undo();
    QCOMPARE(w.sceneEditor()->document(), second);
    // a run of another file: opened as a new unsaved scene, the open file left alone
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    runs->list()->clearSelection();
    runs->list()->selectRow(0);
    button->click();
    QCOMPARE(w.sceneEditor()->document(), runs->run(0).document);
    QVERIFY2(w.windowTitle().startsWith("run 1's scene"), qPrintable(w.windowTitle()));
}

QTEST_MAIN(TstGui)
#include "tst_gui.moc"

void TstGui::whyPanelExplainsAndRunsWhatIf() {
    // the default scene with the refinement: a certified optimum, its sensitivities as bars;
    // a click on a bar re-solves with that +1 % in the background (the window stays live) and
    // its load appears beside the prediction, equal to the core's what-if
    TemporaryDir dir;
    Json doc = defaultDocument();
    doc["solver"]["refine"] = "ipopt";
    const std::string path = dir.filePath("refined.json");
    {
        std::ofstream out(path);
        out << doc.dump(2);
    }
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(path)));
    auto* panel = w.findChild<WhyPanel*>("whyPanel");
    QVERIFY(panel);
    QSignalSpy shown(panel, &WhyPanel::sensitivitiesShown);
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    QTRY_COMPARE_WITH_TIMEOUT(shown.count(), 1, 60000);
    // K1 and K2 of theta0, theta1, x_b, T and the reserve (the end tolerance is degenerate)
    QCOMPARE(panel->barCount(), 8);
    QCOMPARE(panel->table()->rowCount(), 9);
    QVERIFY(panel->table()->item(8, 2)->text().contains("degenerate"));
    const auto views = panel->findChildren<QChartView*>();
    QCOMPARE(views.size(), 1);
    auto* series = static_cast<QAbstractBarSeries*>(views.front()->chart()->series().front());
    QCOMPARE(series->barSets().size(), 2); // predicted, re-solved
    QBarSet* bars = series->barSets().front();
    QCOMPARE(bars->count(), 8);
    // theta1's K1: the third from the top (the motors in joint order, K1 then K2), the
    // categories counting bottom-up
    QCOMPARE(panel->table()->item(2, 0)->text(), QString("theta1 stall torque K1"));
    QSignalSpy resolved(panel, &WhyPanel::whatIfShown);
    QElapsedTimer wall;
    wall.start();
    emit bars->clicked(8 - 1 - 2); // what a click on the bar sends
    QVERIFY(wall.elapsed() < 200); // the GUI does not wait on the re-solve
    QVERIFY(panel->busy());
    QTRY_COMPARE_WITH_TIMEOUT(resolved.count(), 1, 60000);
    QCOMPARE(resolved.at(0).at(0).toInt(), 2);
    const double objective = resolved.at(0).at(1).toDouble();
    const double base0 = w.lastResult()->optimality.objective;
    QVERIFY(panel->table()->item(2, 3)->text().contains("kg"));
    // the re-solved bar beside the predicted one, the same +0.057 kg
    QVERIFY(std::fabs(series->barSets().at(1)->at(8 - 1 - 2) - (objective - base0)) < 1e-12);
    QVERIFY(std::fabs(bars->at(8 - 1 - 2) - 0.0573) < 1e-3);
    // the core's what-if of the same change
    const SceneDocument sd{doc, {}, -1};
    LoadedScenario ls = changedScenario(sd, {});
    const IlpResult base = IlpSolver(ls.scenario).solve();
    const SensitivityReport s = sensitivities(sd, ls.scenario, base);
    const WhatIfOutcome core =
        whatIf(sd, ls.scenario, base, s,
               {{"joints.theta1.motor.K1", QString::number(30 * 1.01, 'g', 17).toStdString()}});
    QVERIFY2(std::fabs(objective - core.result.optimality.objective) < 1e-9,
             qPrintable(QString("%1 vs %2")
                            .arg(objective, 0, 'g', 12)
                            .arg(core.result.optimality.objective, 0, 'g', 12)));
    // and it is near the prediction the bar shows (+1 %: second order off)
    const double predicted = s.items[2].perPercent();
    const double change = objective - base.optimality.objective;
    QVERIFY2(std::fabs(change - predicted) < 0.1 * std::fabs(predicted),
             qPrintable(QString("%1 vs %2").arg(change).arg(predicted)));
}

void TstGui::iterationInspectorDrawsTheCandidate() {
    // a point of the m_L chart (LP 3's) draws that LP's candidate beside the result on every
    // joint, tool path and torque chart; LP 0 the initial trajectory; a rejected LP (the crate
    // scene's) also the trajectory it was linearized about
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    QSignalSpy its(w.runner(), &SolverRunner::iterationFinished);
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastResult().has_value(), 5000);
    const auto lp3 = its.at(2).at(0).value<IterationReport>();
    QCOMPARE(lp3.index, 3);
    QVERIFY(lp3.candidate);
    QVERIFY(w.resultCharts()->iterateSeries().isEmpty());
    w.loadChart()->selectIteration(3);
    const auto series = w.resultCharts()->iterateSeries();
    const Scenario& sc = *w.scenario();
    const int limited = static_cast<int>(limitedActuators(sc).size());
    // q and qd of each joint, the tool path (top view), each limited actuator's torque
    const qsizetype perOverlay = 2 * sc.model.dof() + 1 + limited;
    QCOMPARE(series.size(), perOverlay);
    QCOMPARE(series.front()->name(), QString("LP 3")); // (its phase and verdict in the status)
    const QString status = w.findChild<QLabel*>("progress")->text();
    QVERIFY2(status.startsWith("LP 3's candidate (dash-dot)") && status.contains("accepted"),
             qPrintable(status));
    {
        const QLineSeries* path = series[2 * sc.model.dof()];
        QCOMPARE(path->count(), qsizetype(lp3.candidate->points + 1));
        const Vec3 p = toolPosition(sc.model, lp3.candidate->q.col(7));
        QVERIFY(std::fabs(path->at(7).x() - p.x()) < 1e-12 &&
                std::fabs(path->at(7).y() - p.y()) < 1e-12);
    }
    // the first chart: joint 0's q at every node, the candidate's own
    QCOMPARE(series.front()->count(), qsizetype(lp3.candidate->points + 1));
    for (int j = 0; j <= lp3.candidate->points; ++j)
        QCOMPARE(series.front()->at(j).y(), lp3.candidate->q(0, j));
    QVERIFY(series.front()->chart()); // drawn, on a chart of the Joints tab
    // its candidate is not the result: LP 3 carried less load
    QVERIFY(lp3.loadMass < w.lastResult()->loadMass);
    // another point replaces it; LP 0 is the initial trajectory
    w.loadChart()->selectIteration(0);
    QCOMPARE(w.resultCharts()->iterateSeries().size(), series.size());
    QCOMPARE(w.resultCharts()->iterateSeries().front()->at(5).y(), w.lastResult()->initial.q(0, 5));
    // a new result drops it
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 120000);
    QTRY_VERIFY(w.resultCharts()->iterateSeries().isEmpty());
    // a rejected LP (the crate scene's run rejects LPs 28 and 30: its trust region shrinks
    // there): its candidate, and the trajectory it was linearized about (the one the ILP had
    // accepted last) beside it
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    its.clear();
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 3, 120000);
    const double crate = done.last().at(0).value<IlpResult>().loadMass;
    QTRY_VERIFY_WITH_TIMEOUT(w.lastResult() && w.lastResult()->loadMass == crate, 5000);
    bool rejectedShown = false;
    for (qsizetype k = 1; k < its.size(); ++k) {
        const auto it = its.at(k).at(0).value<IterationReport>();
        if (it.accepted || !it.candidate) continue;
        IterationReport about;
        for (qsizetype b = k - 1; b >= 0 && !about.candidate; --b)
            if (its.at(b).at(0).value<IterationReport>().accepted)
                about = its.at(b).at(0).value<IterationReport>();
        QVERIFY(about.candidate);
        w.loadChart()->selectIteration(it.index);
        const auto both = w.resultCharts()->iterateSeries();
        QCOMPARE(both.size(), 2 * perOverlay);
        QCOMPARE(both.front()->name(), QString("LP %1").arg(it.index));
        QCOMPARE(both[perOverlay]->name(), QString("LP %1").arg(about.index));
        const QString said = w.findChild<QLabel*>("progress")->text();
        QVERIFY2(
            said.contains(
                QString("rejected; linearized about: LP %1's result (dash-dot)").arg(about.index)),
            qPrintable(said));
        for (int j = 0; j <= it.candidate->points; j += 5) {
            QCOMPARE(both.front()->at(j).y(), it.candidate->q(0, j));
            QCOMPARE(both[perOverlay]->at(j).y(), about.candidate->q(0, j));
        }
        QVERIFY(both.front()->pen().color() != both[perOverlay]->pen().color());
        rejectedShown = true;
        break;
    }
    QVERIFY(rejectedShown);
}

void TstGui::stepPausesAfterEachLp() {
    // Step runs one LP and pauses in the worker (the GUI keeps its event loop); Run goes on to
    // the same result as a run without pauses
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_paper.json"))));
    IlpSolver direct(*w.scenario());
    const IlpResult plain = direct.solve();
    QSignalSpy its(w.runner(), &SolverRunner::iterationFinished);
    QSignalSpy paused(w.runner(), &SolverRunner::paused);
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.step();
    QTRY_COMPARE_WITH_TIMEOUT(paused.count(), 1, 30000);
    QCOMPARE(paused.at(0).at(0).toInt(), 1);
    QVERIFY(w.runner()->isRunning() && w.runner()->isPaused());
    QTest::qWait(300); // paused means paused: no LP solve meanwhile
    QCOMPARE(its.count(), 1);
    QCOMPARE(done.count(), 0);
    w.step();
    QTRY_COMPARE_WITH_TIMEOUT(paused.count(), 2, 30000);
    QCOMPARE(paused.at(1).at(0).toInt(), 2);
    QCOMPARE(its.count(), 2);
    QTRY_VERIFY(w.loadChart()->pointCount() >= 1);
    // the summary says what the step did, in the method's words and equation numbers (the
    // paper's method: Euler's rule, no smoothing term), with the LP's own figures
    {
        const auto second = its.at(1).at(0).value<IterationReport>();
        QTRY_VERIFY(w.summaryText().contains("LP 2 (ascent)"));
        const QString text = w.summaryText();
        for (const QString& part :
             {QString("about the trajectory LP 1 found"), QString("eqs. 14-19"),
              QString("Euler's rule (eq. 13)"), QString("(eq. 46)"), QString("(eqs. 34-37)"),
              QString("(eq. 29)"), QString("(eqs. 32-33)"),
              QString("%1 rows x %2 columns").arg(second.lpRows).arg(second.lpCols),
              QString("trust region of radius %1").arg(second.radius, 0, 'g', 3),
              QString(second.accepted ? "accepted" : "rejected")})
            QVERIFY2(text.contains(part), qPrintable(part + " in:\n" + text));
        QVERIFY2(!text.contains("torque smoothing"), qPrintable(text));
    }
    w.step(); // Run while the stepped LP is still solving goes on too, without a restart
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
    QVERIFY(paused.count() <= 3);
    const auto r = done.takeFirst().at(0).value<IlpResult>();
    QCOMPARE(r.status, IlpStatus::Converged);
    QCOMPARE(r.loadMass, plain.loadMass); // bit-identical: pausing changes nothing
    QCOMPARE(r.lpSolves, plain.lpSolves);
    QCOMPARE(its.count(), plain.lpSolves); // one run: no restart's LPs on top
    QTRY_VERIFY(!w.runner()->isRunning());
}

void TstGui::cancelWhilePaused() {
    // a paused run cancels at once (the cancel wakes the worker), as does closing the window
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_paper.json"))));
    QSignalSpy paused(w.runner(), &SolverRunner::paused);
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.step();
    QTRY_COMPARE_WITH_TIMEOUT(paused.count(), 1, 30000);
    QElapsedTimer clock;
    clock.start();
    w.cancelRun();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 10000);
    QVERIFY2(clock.elapsed() < 5000, qPrintable(QString::number(clock.elapsed())));
    QCOMPARE(done.takeFirst().at(0).value<IlpResult>().status, IlpStatus::Cancelled);
    QTRY_VERIFY(!w.runner()->isRunning());
    // a runner destroyed while paused joins its worker instead of hanging
    auto* runner = new SolverRunner;
    QSignalSpy p2(runner, &SolverRunner::paused);
    runner->step(*w.scenario());
    QTRY_COMPARE_WITH_TIMEOUT(p2.count(), 1, 30000);
    clock.restart();
    delete runner;
    QVERIFY(clock.elapsed() < 5000);
}

void TstGui::actionsRightAfterEveryEnd_data() {
    QTest::addColumn<QString>("end");
    QTest::newRow("converged") << "converged";
    QTest::newRow("not converged (iteration cap)") << "capped";
    QTest::newRow("cancelled") << "cancelled";
    QTest::newRow("cannot be set up") << "failed";
}

void TstGui::actionsRightAfterEveryEnd() {
    // The moment a solve has ended, in the first slot that hears of it, the window's actions
    // say so: Cancel off, Run and Step on (Cancel once stayed enabled after every solve)
    QFETCH(QString, end);
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    QAction *run = nullptr, *cancel = nullptr, *step = nullptr;
    for (QAction* a : w.findChildren<QAction*>()) {
        const QString text = a->text().remove('&');
        if (text == "Run") run = a;
        if (text == "Cancel") cancel = a;
        if (text == "Step") step = a;
    }
    QVERIFY(run && cancel && step);
    Scenario sc = *w.scenario();
    if (end == "capped") sc.solver.maxIterations = 2;
    if (end == "failed") sc.task.goal = Vec3(9, 9, 9); // out of reach: no initial trajectory
    QList<bool> states; // cancel, run, step, isRunning: in the slot after the window's
    auto record = [&] {
        states = {cancel->isEnabled(), run->isEnabled(), step->isEnabled(),
                  w.runner()->isRunning()};
    };
    connect(w.runner(), &SolverRunner::finished, this, record);
    connect(w.runner(), &SolverRunner::failed, this, record);
    QSignalSpy its(w.runner(), &SolverRunner::iterationFinished);
    w.runner()->start(sc);
    QVERIFY(cancel->isEnabled()); // while it runs
    if (end == "cancelled") {
        QTRY_VERIFY_WITH_TIMEOUT(its.count() >= 1, 30000);
        w.runner()->cancel();
    }
    QTRY_VERIFY_WITH_TIMEOUT(!states.isEmpty(), 60000);
    QCOMPARE(states, (QList<bool>{false, true, true, false}));
}

void TstGui::actionsHaveIcons() {
    // run, step, cancel, open, save and export have icons (the theme's or the compiled-in
    // SVGs, which render), as has the app
    MainWindow w(kTestWindow);
    QVERIFY(!QApplication::windowIcon().isNull());
    QVERIFY(!QApplication::windowIcon().pixmap(64, 64).isNull());
    QStringList withIcon;
    for (QAction* a : w.findChildren<QAction*>())
        if (!a->icon().isNull() && !a->icon().pixmap(24, 24).isNull())
            withIcon << QString(a->text()).remove('&');
    for (const char* name :
         {"Open scene...", "Run", "Step", "Cancel", "Save scene", "Export trajectory..."})
        QVERIFY2(withIcon.contains(name), name);
    for (const char* svg : {"run", "step", "cancel", "open", "save", "export", "maxload"}) {
        const QImage img = QIcon(QString(":/icons/%1.svg").arg(svg)).pixmap(32, 32).toImage();
        QVERIFY2(!img.isNull(), svg);
        int opaque = 0; // the SVG is drawn, not an empty pixmap
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) opaque += qAlpha(img.pixel(x, y)) > 0;
        QVERIFY2(opaque > 60, svg);
    }
}

void TstGui::appAnswersWithoutDisplay_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<int>("exitCode");
    QTest::addColumn<QString>("says");
    QTest::newRow("--help") << QStringList{"--help"} << 0 << "--no-3d";
    QTest::newRow("--version") << QStringList{"--version"} << 0 << MAXLOAD_VERSION;
    QTest::newRow("a bad option") << QStringList{"--bogus"} << 1 << "Unknown option 'bogus'";
    QTest::newRow("a window") << QStringList{} << 2 << "no display";
}

void TstGui::appAnswersWithoutDisplay() {
    // on a server or over ssh, with no display and no platform chosen: --help and --version
    // answer, a bad option is named, and a window asked for says how to get one (the app
    // once aborted with status 134 in every case)
    QFETCH(QStringList, args);
    QFETCH(int, exitCode);
    QFETCH(QString, says);
    QProcess app;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    for (const char* var : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) env.remove(var);
    app.setProcessEnvironment(env);
    app.start(MAXLOAD_APP, args);
    QVERIFY(app.waitForFinished(20000));
    const QString out = QString::fromUtf8(app.readAllStandardOutput() + app.readAllStandardError());
    QCOMPARE(app.exitStatus(), QProcess::NormalExit);
    QVERIFY2(app.exitCode() == exitCode, qPrintable(QString::number(app.exitCode()) + ": " + out));
    QVERIFY2(out.contains(says), qPrintable(out));
}

void TstGui::appChecksItsExamples() {
    // the installed app's own check (packaging/test-clean-install.sh): from a folder with no
    // scene file, each example opens from the menu and shows the initial trajectory's capacity,
    // the core's figure
    QTemporaryDir empty;
    QProcess app;
    app.setWorkingDirectory(empty.path());
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("QT_QPA_PLATFORM", "offscreen");
    app.setProcessEnvironment(env);
    app.start(MAXLOAD_APP, {"--no-3d", "--check-examples"});
    QVERIFY(app.waitForFinished(60000));
    QCOMPARE(app.exitStatus(), QProcess::NormalExit);
    QCOMPARE(app.exitCode(), 0);
    const QStringList lines =
        QString::fromUtf8(app.readAllStandardOutput()).split('\n', Qt::SkipEmptyParts);
    const QStringList onDisk = standaloneScenes();
    QCOMPARE(lines.size(), onDisk.size());
    for (int k = 0; k < onDisk.size(); ++k) {
        const Scenario sc = loadScenarioFile(scenePath(onDisk[k].toStdString())).scenario;
        QVERIFY2(lines[k].startsWith(onDisk[k] + " (" + QString::fromStdString(sc.name) +
                                     "): "
                                     "Initial trajectory: "),
                 qPrintable(lines[k]));
        const FixedPathCapacity cap = fixedPathCapacity(sc, initialTrajectory(sc, 0.0));
        if (cap.feasible)
            QVERIFY2(lines[k].contains(QString("m_L = %1 kg").arg(cap.capacity, 0, 'f', 6)),
                     qPrintable(lines[k]));
        else
            QVERIFY2(lines[k].contains("infeasible even at m_L = 0"), qPrintable(lines[k]));
    }
}

namespace {
/// The summary's links (href, text of the link) in document order.
QList<QPair<QString, QString>> summaryLinks(QTextBrowser* b) {
    QList<QPair<QString, QString>> out;
    for (QTextBlock block = b->document()->begin(); block.isValid(); block = block.next())
        for (auto it = block.begin(); !it.atEnd(); ++it)
            if (it.fragment().charFormat().isAnchor()) {
                const QString href = it.fragment().charFormat().anchorHref();
                if (!out.isEmpty() && out.back().first == href)
                    out.back().second += it.fragment().text();
                else
                    out.append({href, it.fragment().text()});
            }
    return out;
}
} // namespace

void TstGui::summaryExplainsEachCheck() {
    // every titled section of the summary and every verdict badge links to its explanation,
    // which hovering shows as a tooltip; before a solve the preview's too
    MainWindow w(kTestWindow);
    w.show();
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    auto* browser = w.findChild<QTextBrowser*>("summary");
    QVERIFY(browser);
    QCOMPARE(summaryLinks(browser).size(), 1); // the preview: the initial trajectory
    solveInWindow(w);
    if (QTest::currentTestFailed()) return;
    const auto links = summaryLinks(browser);
    QStringList texts;
    for (const auto& l : links) texts << l.second;
    const ResultReport report = makeResultReport(*w.scenario(), *w.lastResult());
    int expected = 0;
    for (const ReportSection& s : report.sections) {
        if (!s.title.empty() && !s.badges) {
            QVERIFY2(!s.help.empty(), s.title.c_str()); // no titled section unexplained
            ++expected;
        }
        if (s.badges)
            for (const ReportLine& l : s.lines) {
                QVERIFY2(!l.help.empty(), l.text.c_str());
                ++expected;
            }
    }
    QCOMPARE(links.size(), expected);
    for (const char* label :
         {"Initial trajectory", "Result", "converged", "executable", "constraints met",
          "away from singularities", "Checks", "Constraints (largest violation)", "Closed loop"})
        QVERIFY2(
            std::any_of(texts.begin(), texts.end(),
                        [&](const QString& t) {
                            return QString(t).replace(QChar::Nbsp, ' ').trimmed().startsWith(label);
                        }),
            label);
    // hovering "Checks" shows what the checks mean; leaving hides it
    const auto checks = std::find_if(links.begin(), links.end(),
                                     [](const auto& l) { return l.second == "Checks"; });
    QVERIFY(checks != links.end());
    emit browser->highlighted(QUrl(checks->first));
    QTRY_VERIFY(QToolTip::isVisible());
    QVERIFY(QToolTip::text().contains("Torque reversals: node-to-node changes"));
    QVERIFY(QToolTip::text().contains("state units (rad, m, rad/s, m/s)"));
    emit browser->highlighted(QUrl());
    QTRY_VERIFY(!QToolTip::isVisible());
    // a click explains too, and does not navigate away
    emit browser->anchorClicked(QUrl(checks->first));
    QTRY_VERIFY(QToolTip::isVisible());
    QVERIFY(browser->toPlainText().contains("Checks"));
}

namespace {
/// A translation that marks every string it is asked for: what tr() did not see stays bare.
class MarkingTranslator : public QTranslator {
public:
    bool isEmpty() const override { return false; }
    QString translate(const char*, const char* source, const char* = nullptr,
                      int = -1) const override {
        return QString::fromUtf8("\u2039") + QString::fromUtf8(source) +
               QString::fromUtf8("\u203a");
    }
};

bool marked(const QString& s) {
    return s.contains(QChar(0x2039));
}
/// Text a translator must see: words of the interface, not numbers, units or scene data.
bool needsTranslation(const QString& s) {
    static const QRegularExpression word("[A-Za-z]{3,}");
    return word.match(QString(s).remove('&')).hasMatch();
}
} // namespace

void TstGui::everyVisibleStringTranslatable() {
    // every string of the interface goes through tr(): under a translator that marks what it
    // translates, no menu, action, tab, dock, button, header, label or chart title is left
    // bare (the scene's own data, the core's report and the editors' values aside)
    MarkingTranslator marking;
    QCoreApplication::installTranslator(&marking);
    {
        MainWindow w(kTestWindow);
        w.show();
        QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
        solveInWindow(w);
        if (QTest::currentTestFailed()) return;
        const Scenario& sc = *w.scenario();
        QStringList data; // what the scene itself names: shown as it is
        data << QString::fromStdString(sc.name);
        for (int i = 0; i < sc.model.dof(); ++i)
            data << QString::fromStdString(sc.model.joint(i).name);
        for (const auto& f : sc.model.redundancy()) data << QString::fromStdString(f.name);
        const auto isData = [&](const QString& t) {
            QString rest = t;
            for (const QString& d : data) rest.remove(d);
            return !needsTranslation(rest);
        };
        QStringList bare;
        const auto check = [&](const QString& where, const QString& text) {
            if (needsTranslation(text) && !marked(text) && !isData(text))
                bare << where + ": " + text;
        };
        // (the recent files and the examples are named by their files and scenes)
        QList<QAction*> named = w.findChild<QMenu*>("recentMenu")->actions();
        named += w.findChild<QMenu*>("examplesMenu")->actions();
        QVERIFY(!named.isEmpty());
        for (QAction* a : w.findChildren<QAction*>())
            if (!a->isSeparator() && !a->menu() && !named.contains(a)) check("action", a->text());
        for (QMenu* m : w.findChildren<QMenu*>()) check("menu", m->title());
        for (QTabWidget* t : w.findChildren<QTabWidget*>())
            for (int k = 0; k < t->count(); ++k) check("tab", t->tabText(k));
        for (QDockWidget* d : w.findChildren<QDockWidget*>()) check("dock", d->windowTitle());
        for (QAbstractButton* b : w.findChildren<QAbstractButton*>()) check("button", b->text());
        for (QTableWidget* t : w.findChildren<QTableWidget*>())
            for (int k = 0; k < t->columnCount(); ++k)
                if (t->horizontalHeaderItem(k)) check("column", t->horizontalHeaderItem(k)->text());
        for (QLabel* l : w.findChildren<QLabel*>()) check("label", l->text());
        for (QChartView* v : w.findChildren<QChartView*>()) {
            check("chart", v->chart()->title());
            for (QAbstractAxis* ax : v->chart()->axes()) check("axis", ax->titleText());
            for (QAbstractSeries* se : v->chart()->series()) check("series", se->name());
        }
        QVERIFY2(bare.isEmpty(), qPrintable(bare.join("\n")));
    }
    QCoreApplication::removeTranslator(&marking);
}

void TstGui::obstacleEditorFitsTheDock() {
    // the crate scene's obstacle in view without scrolling: only the size columns its shape has
    // (a box: half extents); a cylinder brings radius and half length, and the box's goes
    QSettings().remove("mainWindow/geometry");
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked_obstacle.json"))));
    w.show();
    w.showObstacleEditor();
    QTableWidget* t = w.obstacleTable()->table();
    QVERIFY(!t->isColumnHidden(ObstacleTable::HalfExtents));
    QVERIFY(t->isColumnHidden(ObstacleTable::Radius));
    QVERIFY(t->isColumnHidden(ObstacleTable::HalfLength));
    if (w.screen()->availableGeometry().width() >= 1280) { // tst_gui_1366x768
        QTest::qWait(20);
        QVERIFY(!t->horizontalScrollBar()->isVisible());
        for (int c = 0; c < ObstacleTable::ColumnCount; ++c)
            if (!t->isColumnHidden(c))
                QVERIFY2(t->viewport()->rect().contains(t->visualRect(t->model()->index(0, c))),
                         qPrintable(t->horizontalHeaderItem(c)->text()));
    }
    QVERIFY(w.obstacleTable()->setShape(0, "cylinder"));
    QTRY_VERIFY(t->isColumnHidden(ObstacleTable::HalfExtents));
    QVERIFY(!t->isColumnHidden(ObstacleTable::Radius));
    QVERIFY(!t->isColumnHidden(ObstacleTable::HalfLength));
    w.undoStack()->undo();
    QTRY_VERIFY(!t->isColumnHidden(ObstacleTable::HalfExtents));
    QVERIFY(t->isColumnHidden(ObstacleTable::Radius));
}

void TstGui::editorsFitTheDock_data() {
    QTest::addColumn<QString>("scene");
    for (const QString& f : openableScenes()) QTest::newRow(qPrintable(f)) << f;
}

void TstGui::editorsFitTheDock() {
    // each purpose-built editor of each bundled scene, in the dock as the window first starts
    // on a 1366x768 screen: no horizontal scrolling anywhere in it (the Joints table and the
    // All values tree show every value at once and scroll)
    QFETCH(QString, scene);
    QSettings().remove("mainWindow/geometry");
    QSettings().remove("mainWindow/state");
    MainWindow w(kTestWindow);
    QVERIFY(w.openScene(QString::fromStdString(scenePath(scene.toStdString()))));
    w.show();
    if (w.screen()->availableGeometry().width() < 1280)
        QSKIP("the suite's 800x800 screen: tst_gui_1366x768 runs this");
    const std::pair<void (MainWindow::*)(), QWidget*> editors[] = {
        {&MainWindow::showTaskEditor, w.taskEditor()},
        {&MainWindow::showRedundancyEditor, w.redundancyEditor()},
        {&MainWindow::showMotorEditor, w.motorEditor()},
        {&MainWindow::showLinksEditor, w.linksEditor()},
        {&MainWindow::showBaseEditor, w.baseEditor()},
        {&MainWindow::showObstacleEditor, w.obstacleTable()}};
    for (const auto& [show, editor] : editors) {
        (w.*show)();
        QTest::qWait(20);
        QVERIFY(editor->isVisible());
        for (QAbstractScrollArea* area : editor->findChildren<QAbstractScrollArea*>())
            if (area->isVisible())
                QVERIFY2(!area->horizontalScrollBar()->isVisible(),
                         qPrintable(QString("%1 in %2")
                                        .arg(area->metaObject()->className(),
                                             editor->metaObject()->className())));
        QVERIFY2(editor->minimumSizeHint().width() <= editor->width(),
                 qPrintable(QString("%1: %2 > %3")
                                .arg(editor->metaObject()->className())
                                .arg(editor->minimumSizeHint().width())
                                .arg(editor->width())));
    }
}
