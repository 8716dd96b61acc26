// The 3D view (Qt 3D, under Xvfb with Mesa's software OpenGL): it follows the trajectory, sizes
// the load by m_L, highlights joints at a torque limit, and animates.

#include "TestSupport.h"

#include "AnimationExport.h"
#include "LoadHistoryChart.h"
#include "MainWindow.h"
#include "ObstacleTable.h"
#include "PresentationView.h"
#include "ResultCharts.h"
#include "RobotView.h"
#include "SolverRunner.h"
#include "TimeCursor.h"
#include "ilp/IlpSolver.h"
#include "kinematics/Kinematics.h"
#include "transcription/Transcription.h"

#include <QChartView>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QImage>
#include <QLabel>
#include <QScreen>
#include <QSettings>
#include <QSplitter>
#include <QTextBrowser>
#include <Qt3DExtras/Qt3DWindow>
#include <QtTest>

using namespace maxload;
using namespace maxload::test;

namespace {
/// The view shown at `size` and exposed (its 3D scene renders).
bool shownAt(RobotView& v, QSize size = {900, 600}) {
    v.resize(size);
    v.show();
    return QTest::qWaitForWindowExposed(&v);
}
} // namespace

class TstRobotView : public QObject {
    Q_OBJECT
    Scenario sc = paperScenario();
    IlpResult r;

private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true); // settings away from the user's
        IlpSolver solver(sc);
        r = solver.solve();
        QCOMPARE(r.status, IlpStatus::Converged);
    }
    void followsTheTrajectory();
    void animates();
    void obstaclesDrawnAndTooCloseTurnRed();
    void previewAndEditedScene();
    void mainWindowViewFollowsObstacleEdits();
    void toolPathsAreLines();
    void supportPolygonAndZmp();
    void iteratesBesideTheResult();
    void mainWindowInspectorDrawsIn3d();
    void firstStartShowsTheRobot();
    void timeCursorFollowsTheRobot();
    void presentationWithTheRobot();
    void animationExportedFrameByFrame();
};

void TstRobotView::followsTheTrajectory() {
    RobotView v;
    QVERIFY(shownAt(v));
    v.setResult(sc, r);
    for (int j : {0, 10, 25, 50}) {
        v.setTime(r.optimal.time(j));
        const Vec3 p = toolPosition(sc.model, r.optimal.q.col(j));
        QVERIFY((v.loadPosition() - QVector3D(float(p.x()), float(p.y()), float(p.z()))).length() <
                1e-5f);
    }
    // the load sphere's volume follows m_L at the density of aluminium
    const double expect = std::cbrt(3.0 * r.loadMass / (4.0 * M_PI * 2700.0));
    QVERIFY(std::fabs(v.loadRadius() - expect) < 1e-6);
    // the base force is at its limit from the start (bang-bang)
    v.setTime(0.0);
    const auto lim = v.jointsAtLimit();
    QVERIFY(std::find(lim.begin(), lim.end(), 3) != lim.end());
    v.setShowOptimal(false);
    v.setTime(r.initial.duration);
    const Vec3 g = toolPosition(sc.model, r.initial.q.col(r.initial.points));
    QVERIFY((v.loadPosition() - QVector3D(float(g.x()), float(g.y()), float(g.z()))).length() <
            1e-5f);
}

void TstRobotView::animates() {
    RobotView v;
    QVERIFY(shownAt(v, {1000, 640}));
    v.setResult(sc, r);
    v.play();
    QTRY_VERIFY_WITH_TIMEOUT(v.time() > 0.5, 5000);
    v.pause();
    const double t = v.time();
    QTest::qWait(100);
    QCOMPARE(v.time(), t);
    if (qEnvironmentVariableIsSet("MAXLOAD_SCREENSHOT")) { // the 3D view mid-animation
        QTest::qWait(500);
        QGuiApplication::primaryScreen()->grabWindow(v.winId()).save(
            qEnvironmentVariable("MAXLOAD_SCREENSHOT"));
    }
}

namespace {
int bodyNamed(const RobotView& v, const QString& name) {
    for (int b = 0; b < v.geometryBodyCount(); ++b)
        if (v.bodyName(b) == name) return b;
    return -1;
}
bool has(const std::vector<int>& v, int x) {
    return std::find(v.begin(), v.end(), x) != v.end();
}
} // namespace

void TstRobotView::obstaclesDrawnAndTooCloseTurnRed() {
    // The crate scene: its collision bodies are drawn (the base box, 3 link capsules, the load,
    // the crate, the floor, the track). On the initial trajectory, where it runs through the crate,
    // the crate, the forearm and the load are closer than d_min (red); on the optimal one no body
    // is, at any node.
    const Scenario obstacle = loadScenarioFile(scenePath("puma_tracked_obstacle.json")).scenario;
    IlpSolver solver(obstacle);
    const IlpResult res = solver.solve();
    QCOMPARE(res.status, IlpStatus::Converged);
    RobotView v;
    QVERIFY(shownAt(v));
    v.setResult(obstacle, res);
    QCOMPARE(v.geometryBodyCount(), 8);
    const int crate = bodyNamed(v, "obstacle crate"), forearm = bodyNamed(v, "link theta2"),
              load = bodyNamed(v, "load");
    QVERIFY(crate >= 0 && forearm >= 0 && load >= 0);
    QCOMPARE(v.loadRadius(), 0.05f); // the load's collision sphere
    v.setShowOptimal(false);
    v.setTime(res.initial.time(res.initialClearance.minNode));
    QVERIFY(has(v.tooCloseBodies(), crate));
    QVERIFY(has(v.tooCloseBodies(), forearm));
    QVERIFY(has(v.tooCloseBodies(), load));
    QVERIFY2(v.infoText().contains("closer than d_min = 0.02 m"), qPrintable(v.infoText()));
    v.setShowOptimal(true);
    for (int j = 0; j <= res.optimal.points; ++j) {
        v.setTime(res.optimal.time(j));
        QVERIFY2(v.tooCloseBodies().empty(), qPrintable(v.infoText()));
    }
    if (qEnvironmentVariableIsSet("MAXLOAD_SCREENSHOT_OBSTACLE")) {
        v.setShowOptimal(false);
        v.setTime(res.initial.time(res.initialClearance.minNode));
        QTest::qWait(500);
        QGuiApplication::primaryScreen()->grabWindow(v.winId()).save(
            qEnvironmentVariable("MAXLOAD_SCREENSHOT_OBSTACLE"));
    }
}

void TstRobotView::previewAndEditedScene() {
    // Without a result the view shows the scene on its initial trajectory; an edited scene
    // with the same joints keeps the result, so a crate moved onto the optimal path turns red.
    Scenario obstacle = loadScenarioFile(scenePath("puma_tracked_obstacle.json")).scenario;
    RobotView v;
    QVERIFY(shownAt(v));
    v.setScenario(obstacle);
    QVERIFY(!v.hasResult());
    QCOMPARE(v.geometryBodyCount(), 8);
    QVERIFY2(v.infoText().contains("not solved yet"), qPrintable(v.infoText()));
    const Trajectory t0 = initialTrajectory(obstacle);
    v.setTime(t0.duration);
    const Vec3 g = toolPosition(obstacle.model, t0.q.col(t0.points));
    QVERIFY((v.loadPosition() - QVector3D(float(g.x()), float(g.y()), float(g.z()))).length() <
            1e-5f);

    IlpSolver solver(obstacle);
    const IlpResult res = solver.solve();
    v.setResult(obstacle, res);
    const int j = res.optimal.points / 2;
    v.setTime(res.optimal.time(j));
    QVERIFY(v.tooCloseBodies().empty());
    Scenario moved = obstacle;
    moved.geometry.obstacles[0].position = toolPosition(obstacle.model, res.optimal.q.col(j));
    v.setScenario(moved);
    QVERIFY(v.hasResult());
    v.setTime(res.optimal.time(j));
    QVERIFY(has(v.tooCloseBodies(), bodyNamed(v, "obstacle crate")));
    // a scene with other joints drops the result and previews its own initial trajectory
    const Scenario six = loadScenarioFile(scenePath("puma_wrist_planar_base.json")).scenario;
    v.setScenario(six);
    QVERIFY(!v.hasResult());
    QCOMPARE(v.geometryBodyCount(), 0);
}

void TstRobotView::mainWindowViewFollowsObstacleEdits() {
    // In the app: the paper scene opens with its initial trajectory in 3D (no geometry); an
    // obstacle added in the Obstacles editor appears at once, red where the straight path runs
    // through it; undo takes it away again.
    MainWindow w;
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    RobotView* v = w.robotView();
    QVERIFY(v);
    QVERIFY(!v->hasResult());
    QCOMPARE(v->geometryBodyCount(), 0);
    QVERIFY(w.obstacleTable()->addObstacle("box"));
    QVERIFY(v->geometryBodyCount() > 0);
    const int box = [&] {
        for (int b = 0; b < v->geometryBodyCount(); ++b)
            if (v->bodyName(b) == "obstacle obstacle 1") return b;
        return -1;
    }();
    QVERIFY(box >= 0);
    v->setTime(0.5 * w.scenario()->task.duration); // the tool at the middle of the line
    QVERIFY2(std::find(v->tooCloseBodies().begin(), v->tooCloseBodies().end(), box) !=
                 v->tooCloseBodies().end(),
             qPrintable(v->infoText()));
    if (qEnvironmentVariableIsSet("MAXLOAD_SCREENSHOT_EDITOR")) {
        w.showObstacleEditor();
        w.resultCharts()->setCurrentWidget(v);
        QTest::qWait(800);
        w.screen()->grabWindow(w.winId()).save(qEnvironmentVariable("MAXLOAD_SCREENSHOT_EDITOR"));
    }
    w.undoStack()->undo();
    QCOMPARE(v->geometryBodyCount(), 0);
}

void TstRobotView::supportPolygonAndZmp() {
    // the tip-over scene without its stability rows: the support polygon's four edges on the
    // floor, the ZMP outside it where the result tips (and inside at rest); the paper scene has
    // no polygon
    Scenario tip = loadScenarioFile(scenePath("puma_diffdrive_tipover.json")).scenario;
    tip.stability.enabled = false;
    const IlpResult res = IlpSolver(tip).solve();
    QVERIFY(res.stability.minMargin < 0);
    RobotView v;
    QVERIFY(shownAt(v));
    v.setResult(tip, res);
    QCOMPARE(v.supportEdgeCount(), 4);
    v.setTime(res.stability.time);
    QVERIFY(v.zmpOutside());
    v.setTime(0.0);
    QVERIFY(!v.zmpOutside());
    v.setResult(sc, r);
    QCOMPARE(v.supportEdgeCount(), 0);
}

void TstRobotView::toolPathsAreLines() {
    // the tool paths are drawn as connected lines through the tool point at the nodes, from
    // the start point to the goal: the initial trajectory's before a solve, both after one; a
    // long trajectory is drawn with at most 120 segments, its goal node included
    RobotView v;
    QVERIFY(shownAt(v));
    v.setScenario(sc);
    QCOMPARE(v.toolPathLines().size(), size_t(1));
    v.setResult(sc, r);
    const auto& lines = v.toolPathLines();
    QCOMPARE(lines.size(), size_t(2));
    const auto at = [&](const Vec3& p) {
        return QVector3D(float(p.x()), float(p.y()), float(p.z()));
    };
    for (const Trajectory* t : {&r.initial, &r.optimal}) {
        const auto& line = lines[t == &r.initial ? 0 : 1];
        QCOMPARE(line.size(), size_t(t->points + 1)); // m = 50: every node
        for (int j = 0; j <= t->points; ++j)
            QVERIFY((line[size_t(j)] - at(toolPosition(sc.model, t->q.col(j)))).length() < 1e-5f);
        QVERIFY((line.front() - at(sc.task.start)).length() < 1e-4f);
        QVERIFY((line.back() - at(sc.task.goal)).length() < 1e-4f);
    }
    // the optimal path leaves the straight line (the initial one is the straight line)
    float farthest = 0;
    const QVector3D a = at(sc.task.start), b = at(sc.task.goal);
    for (const QVector3D& p : lines[1])
        farthest = std::max(farthest, p.distanceToLine(a, (b - a).normalized()));
    QVERIFY(farthest > 0.01f);
    Scenario fine = sc;
    fine.task.points = 250;
    v.clearResult();
    v.setScenario(fine); // another node count: the preview of its initial trajectory
    const auto& preview = v.toolPathLines();
    QCOMPARE(preview.size(), size_t(1));
    QCOMPARE(preview[0].size(), size_t(250 / 3 + 2)); // every 3rd node and the goal
    QVERIFY((preview[0].back() - at(fine.task.goal)).length() < 1e-4f);
}

namespace {
QVector3D q3(const Vec3& p) {
    return QVector3D(float(p.x()), float(p.y()), float(p.z()));
}

/// The window shown, the default scene opened and solved in it.
void solveDefaultScene(MainWindow& w) {
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastResult().has_value(), 5000);
}
} // namespace

void TstRobotView::iteratesBesideTheResult() {
    // the inspector's trajectories as see-through robots beside the optimal one: at each instant
    // their tool point is their own trajectory's (between nodes, as the transcription
    // interpolates), their tool path is drawn; a new list replaces them, a new result drops them
    RobotView v;
    QVERIFY(shownAt(v));
    v.setResult(sc, r);
    QCOMPARE(v.iterateCount(), 0);
    auto initial = std::make_shared<const Trajectory>(r.initial);
    Trajectory shifted = r.initial;
    shifted.q.row(1).array() += 0.2; // theta1 turned: another path
    auto other = std::make_shared<const Trajectory>(shifted);
    v.showIterates({{initial, "initial (LP 0)", "LP 0", false},
                    {other, "LP 2 (ascent, rejected)", "LP 2", true}});
    QCOMPARE(v.iterateCount(), 2);
    for (int j : {0, 17, 50}) {
        v.setTime(r.optimal.time(j));
        QVERIFY(
            (v.iterateToolPosition(0) - q3(toolPosition(sc.model, r.initial.q.col(j)))).length() <
            1e-5f);
        QVERIFY((v.iterateToolPosition(1) - q3(toolPosition(sc.model, shifted.q.col(j)))).length() <
                1e-5f);
        // the robot shown is still the optimal one
        QVERIFY((v.loadPosition() - q3(toolPosition(sc.model, r.optimal.q.col(j)))).length() <
                1e-5f);
    }
    v.setTime(0.5 * r.optimal.h() + r.optimal.time(20)); // between two nodes
    const VecX mid = positionAt(r.initial, 20, 0.5);
    QVERIFY((v.iterateToolPosition(0) - q3(toolPosition(sc.model, mid))).length() < 1e-5f);
    QCOMPARE(v.iteratePath(1).size(), size_t(r.initial.points + 1));
    QVERIFY((v.iteratePath(1).back() - q3(toolPosition(sc.model, shifted.q.col(shifted.points))))
                .length() < 1e-5f);
    QVERIFY2(v.infoText().contains("beside it: initial (LP 0) (purple, see-through), LP 2 "
                                   "(ascent, rejected) (pink, see-through)"),
             qPrintable(v.infoText()));
    v.showIterates({{other, "LP 2", "LP 2", true}});
    QCOMPARE(v.iterateCount(), 1);
    v.play();
    QTest::qWait(200); // animating moves them with the result
    v.pause();
    const double s = v.time() / shifted.h();
    const int j = std::min(int(s), shifted.points - 1);
    QVERIFY((v.iterateToolPosition(0) - q3(toolPosition(sc.model, positionAt(shifted, j, s - j))))
                .length() < 1e-5f);
    v.showIterates({});
    QCOMPARE(v.iterateCount(), 0);
    QVERIFY(!v.infoText().contains("beside it"));
    v.showIterates({{other, "LP 2", "LP 2", true}});
    v.setResult(sc, r);
    QCOMPARE(v.iterateCount(), 0);
}

void TstRobotView::mainWindowInspectorDrawsIn3d() {
    // in the app: a point of the m_L chart puts that LP's candidate in 3D beside the result
    MainWindow w;
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openScene(QString::fromStdString(scenePath("puma_tracked.json"))));
    QSignalSpy its(w.runner(), &SolverRunner::iterationFinished);
    QSignalSpy done(w.runner(), &SolverRunner::finished);
    w.run();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 120000);
    QTRY_VERIFY_WITH_TIMEOUT(w.lastResult().has_value(), 5000);
    const auto lp3 = its.at(2).at(0).value<IterationReport>();
    QVERIFY(lp3.candidate);
    w.loadChart()->selectIteration(3);
    RobotView* v = w.robotView();
    QCOMPARE(v->iterateCount(), 1);
    v->setTime(lp3.candidate->time(10));
    QVERIFY((v->iterateToolPosition(0) -
             q3(toolPosition(w.scenario()->model, lp3.candidate->q.col(10))))
                .length() < 1e-5f);
    QVERIFY(v->infoText().contains("beside it: LP 3 (ascent, accepted)"));
    if (qEnvironmentVariableIsSet("MAXLOAD_SCREENSHOT_INSPECTOR_3D")) {
        w.resultCharts()->setCurrentWidget(v);
        v->setTime(0.45 * w.scenario()->task.duration);
        QTest::qWait(800);
        w.screen()->grabWindow(w.winId()).save(
            qEnvironmentVariable("MAXLOAD_SCREENSHOT_INSPECTOR_3D"));
    }
}

void TstRobotView::firstStartShowsTheRobot() {
    // at first start (no saved layout) the 3D view is in view beside the charts, on whatever
    // screen this runs (tst_robotview_1366x768, tst_robotview_1920x1080), and no result tab
    // hides it; the layout the user leaves comes back
    for (const char* key :
         {"mainWindow/geometry", "mainWindow/state", "mainWindow/central", "mainWindow/column"})
        QSettings().remove(key);
    QList<int> sizes;
    {
        MainWindow w;
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        RobotView* v = w.robotView();
        QVERIFY(v);
        const QRect area = w.screen()->availableGeometry();
        qInfo("screen %dx%d: window %dx%d, editors %d wide, 3D view %dx%d, charts %dx%d",
              area.width(), area.height(), w.width(), w.height(),
              w.findChild<QDockWidget*>("scenarioDock")->width(), v->width(), v->height(),
              w.resultCharts()->width(), w.resultCharts()->height());
        QVERIFY(area.contains(w.frameGeometry()) || area.contains(w.geometry()));
        ResultCharts* charts = w.resultCharts();
        for (int k = 0; k < charts->count(); ++k) {
            charts->setCurrentIndex(k);
            QCoreApplication::processEvents();
            QVERIFY2(v->isVisible() && v->width() >= 240 && v->height() >= 180,
                     qPrintable(QString("tab %1: %2x%3")
                                    .arg(charts->tabText(k))
                                    .arg(v->width())
                                    .arg(v->height())));
            const QRect robot(v->mapTo(&w, QPoint(0, 0)), v->size());
            const QRect tabs(charts->mapTo(&w, QPoint(0, 0)), charts->size());
            QVERIFY(!robot.intersects(tabs));
            QVERIFY(w.rect().contains(robot));
        }
        // the charts keep their room: at 1366x768 the editors need 506 px (the obstacle
        // table's columns), the column 264 (the view's controls), the charts 381 of 1161
        QVERIFY(charts->width() >= 3 * w.width() / 10);
        auto* column = w.findChild<QSplitter*>("robotColumn");
        QVERIFY(column);
        column->setSizes({300, 200});
        sizes = column->sizes();
        w.close();
    }
    MainWindow again;
    again.show();
    QVERIFY(QTest::qWaitForWindowExposed(&again));
    QCOMPARE(again.findChild<QSplitter*>("robotColumn")->sizes(), sizes);
}

void TstRobotView::timeCursorFollowsTheRobot() {
    // the 3D view's instant is a vertical line on every chart over time (the joints, the
    // torques and their strips, det(J_a), the closed loop, the utilization), where Qt's own
    // axis maps that time; a click on such a chart moves the robot to the time under it
    MainWindow w;
    w.resize(1600, 960);
    solveDefaultScene(w);
    if (QTest::currentTestFailed()) return;
    ResultCharts* charts = w.resultCharts();
    RobotView* v = w.robotView();
    for (int k = 0; k < charts->count(); ++k)
        if (charts->tabText(k).startsWith("Torques")) charts->setCurrentIndex(k);
    QTest::qWait(100);
    const auto timeCharts = charts->timeCharts();
    // 4 joints x 2, 3 torques and their strips, det, 2 closed loop, utilization and its strip
    QVERIFY2(timeCharts.size() >= 2 * 4 + 3 + 3 + 1 + 2 + 2,
             qPrintable(QString::number(timeCharts.size())));
    v->setTime(1.2);
    QCOMPARE(charts->timeCursor(), 1.2);
    int checked = 0;
    for (QChart* c : timeCharts) {
        if (!c->isVisible() || c->plotArea().width() <= 0) continue;
        const double x = c->mapToPosition(QPointF(1.2, 0), c->series().front()).x();
        QVERIFY2(std::fabs(charts->cursorX(c) - x) < 0.5,
                 qPrintable(QString("%1: cursor at %2, t = 1.2 s at %3")
                                .arg(c->title())
                                .arg(charts->cursorX(c))
                                .arg(x)));
        ++checked;
    }
    QVERIFY(checked >= 6); // the Torques tab's, shown
    // the reverse: a click on the first torque chart at t = 0.6 s
    QChartView* view = nullptr;
    for (QChartView* cv : charts->chartViews())
        if (cv->isVisible() && timeCharts.contains(cv->chart()) && !view) view = cv;
    QVERIFY(view);
    QChart* c = view->chart();
    const QPointF at = c->mapToPosition(QPointF(0.6, 0), c->series().front());
    const QPoint pixel = view->mapFromScene(c->mapToScene(at));
    QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, pixel);
    const double perPixel = w.scenario()->task.duration / c->plotArea().width();
    QVERIFY2(std::fabs(v->time() - 0.6) <= 1.5 * perPixel, qPrintable(QString::number(v->time())));
    QVERIFY(std::fabs(charts->timeCursor() - v->time()) < 1e-12);
    // a drag is the rubber band's zoom, not a click: the time stays
    const double before = v->time();
    QTest::mousePress(view->viewport(), Qt::LeftButton, {}, pixel);
    QTest::mouseMove(view->viewport(), pixel + QPoint(40, 30));
    QTest::mouseRelease(view->viewport(), Qt::LeftButton, {}, pixel + QPoint(40, 30));
    QCOMPARE(v->time(), before);
}

void TstRobotView::presentationWithTheRobot() {
    // View > Present with the 3D view: the robot and the chosen chart share the screen, the
    // chart's cursor moves with the robot; Solve > Step explains the step in large type
    MainWindow w;
    solveDefaultScene(w);
    if (QTest::currentTestFailed()) return;
    w.setPresenting(true);
    QTRY_VERIFY(w.isFullScreen());
    PresentationView* p = w.presentation();
    QVERIFY(p->choose("Torques (Figs. 6-8): theta1"));
    RobotView* v = w.robotView();
    const QRect screen = w.screen()->geometry();
    QTRY_VERIFY2(v->width() >= 40 * screen.width() / 100 &&
                     v->height() >= 50 * screen.height() / 100 &&
                     p->view()->width() >= 40 * screen.width() / 100 &&
                     v->width() + p->view()->width() >= 90 * screen.width() / 100,
                 qPrintable(QString("robot %1x%2, chart %3x%4 on %5x%6")
                                .arg(v->width())
                                .arg(v->height())
                                .arg(p->view()->width())
                                .arg(p->view()->height())
                                .arg(screen.width())
                                .arg(screen.height())));
    v->setTime(1.0);
    QChart* c = p->view()->chart();
    QTRY_VERIFY(std::fabs(timeCursorX(c) -
                          c->mapToPosition(QPointF(1.0, 0), c->series().front()).x()) < 0.5);
    // a step, explained in large type
    QSignalSpy paused(w.runner(), &SolverRunner::paused);
    w.step();
    QTRY_COMPARE_WITH_TIMEOUT(paused.count(), 1, 30000);
    QTRY_VERIFY(w.summaryText().contains("LP 1 (ascent)"));
    QVERIFY(w.findChild<QTextBrowser*>("summary")->font().pointSizeF() >=
            1.5 * QApplication::font().pointSizeF());
    if (qEnvironmentVariableIsSet("MAXLOAD_SCREENSHOT_PRESENT")) {
        v->setTime(1.0);
        QTest::qWait(800);
        w.screen()->grabWindow(w.winId()).save(qEnvironmentVariable("MAXLOAD_SCREENSHOT_PRESENT"));
    }
    w.cancelRun();
    w.setPresenting(false);
    QTRY_VERIFY(!w.isFullScreen());
}

namespace {
/// Whether the frame shows the load's orange (kLoad, lit) within 4 px of `at`.
bool orangeNear(const QImage& frame, QPointF at) {
    for (int dy = -4; dy <= 4; ++dy)
        for (int dx = -4; dx <= 4; ++dx) {
            const QPoint p(int(std::lround(at.x())) + dx, int(std::lround(at.y())) + dy);
            if (!frame.rect().contains(p)) continue;
            const QColor c = frame.pixelColor(p);
            if (c.red() > 150 && c.red() - c.blue() > 100 && c.green() > c.blue() + 40 &&
                c.red() > c.green())
                return true;
        }
    return false;
}
} // namespace

void TstRobotView::animationExportedFrameByFrame() {
    // File > Export animation at 10 frames per second of the default scene (T = 2.4 s): 25
    // PNG frames, frame k at t = k / 10: the load sphere is where the optimal trajectory puts
    // the tool at that time (projected by the view's camera) and not where it is 1.2 s later;
    // without ffmpeg the video is skipped and the status line says so
    MainWindow w;
    w.resize(1400, 900);
    solveDefaultScene(w);
    if (QTest::currentTestFailed()) return;
    TemporaryDir dir;
    const QString folder = qEnvironmentVariableIsSet("MAXLOAD_KEEP_FRAMES")
                               ? qEnvironmentVariable("MAXLOAD_KEEP_FRAMES")
                               : QString::fromStdString(dir.filePath("frames"));
    AnimationExport* job = w.exportAnimation(folder, 10);
    QVERIFY(job);
    QCOMPARE(job->frameCount(), 25);
    QSignalSpy finished(job, &AnimationExport::finished);
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 120000);
    const QString message = finished.at(0).at(1).toString();
    QVERIFY2(finished.at(0).at(0).toBool(), qPrintable(message));
    QCOMPARE(QDir(folder).entryList({"frame_*.png"}, QDir::Files).size(), 25);
    if (AnimationExport::ffmpeg().isEmpty()) {
        QVERIFY2(message.contains("the video was skipped: ffmpeg is not installed"),
                 qPrintable(message));
        QTRY_VERIFY(w.findChild<QLabel*>("progress")->text().contains("ffmpeg is not installed"));
    } else {
        QVERIFY(QFileInfo(QDir(folder).filePath("animation.mp4")).size() > 0);
    }
    const Trajectory& t = w.lastResult()->optimal;
    RobotView* v = w.robotView();
    for (int k : {0, 7, 12, 24}) {
        const QImage frame(
            QDir(folder).filePath(QString("frame_%1.png").arg(k, 5, 10, QChar('0'))));
        QVERIFY(!frame.isNull());
        auto toolAt = [&](double time) {
            const double s = std::min(time / t.h(), double(t.points));
            const int j = std::min(int(s), t.points - 1);
            return q3(toolPosition(w.scenario()->model, positionAt(t, j, s - j)));
        };
        const QPointF here = v->projectToFrame(toolAt(0.1 * k), frame.size());
        const QPointF later =
            v->projectToFrame(toolAt(std::fmod(0.1 * k + 1.2, 2.4)), frame.size());
        QVERIFY2(
            orangeNear(frame, here),
            qPrintable(QString("frame %1: no load at %2, %3").arg(k).arg(here.x()).arg(here.y())));
        if (QLineF(here, later).length() > 30)
            QVERIFY2(!orangeNear(frame, later),
                     qPrintable(QString("frame %1: the load 1.2 s away too").arg(k)));
    }
    // again into the same folder at 5 per second: 13 frames there, none left of the 25
    AnimationExport* again = w.exportAnimation(folder, 5);
    QVERIFY(again);
    QSignalSpy second(again, &AnimationExport::finished);
    QTRY_COMPARE_WITH_TIMEOUT(second.count(), 1, 120000);
    QVERIFY(second.at(0).at(0).toBool());
    QCOMPARE(QDir(folder).entryList({"frame_*.png"}, QDir::Files).size(), 13);
    // a bad rate: refused, nothing started
    AnimationExport bad(v, folder, 0);
    QVERIFY(!bad.start());
    QVERIFY(bad.error().contains("1 to 120"));
}

QTEST_MAIN(TstRobotView)
#include "tst_robotview.moc"
