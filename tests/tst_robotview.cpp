// The 3D view (Qt 3D, under Xvfb with Mesa's software OpenGL): it follows the trajectory, sizes
// the load by m_L, highlights joints at a torque limit, and animates.

#include "TestSupport.h"

#include "RobotView.h"
#include "kinematics/Kinematics.h"

#include <QScreen>
#include <Qt3DExtras/Qt3DWindow>
#include <QtTest>

using namespace maxload;
using namespace maxload::test;

class TstRobotView : public QObject {
    Q_OBJECT
    Scenario sc = paperScenario();
    IlpResult r;

private slots:
    void initTestCase() {
        IlpSolver solver(sc);
        r = solver.solve();
        QCOMPARE(r.status, IlpStatus::Converged);
    }
    void followsTheTrajectory();
    void animates();
};

void TstRobotView::followsTheTrajectory() {
    RobotView v;
    v.resize(900, 600);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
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
    v.resize(1000, 640);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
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

QTEST_MAIN(TstRobotView)
#include "tst_robotview.moc"
