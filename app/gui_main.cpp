// maxload: the desktop app. Opens the scene given on the command line, or the bundled paper
// scene. Without a display, run it under xvfb-run or with QT_QPA_PLATFORM=offscreen.

#include "MainWindow.h"
#include "SweepPanel.h"

#include "ResultCharts.h"
#include "RobotView.h"

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QScreen>
#include <QSpinBox>
#include <QThread>
#include <QTimer>

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName("MaxLoad");
    QApplication::setOrganizationName("MaxLoad");
    QApplication::setApplicationVersion(MAXLOAD_VERSION);
    maxload::MainWindow w;
    // --screenshots DIR: solve the scene, save the window with each result tab, quit (used by
    // tools/make-screenshots.sh under xvfb-run)
    QStringList args = QApplication::arguments().mid(1);
    QString shotDir;
    if (const auto k = args.indexOf("--screenshots"); k >= 0 && k + 1 < args.size()) {
        shotDir = args[k + 1];
        args.remove(k, 2);
    }
    QString scene = args.isEmpty() ? QString() : args.front();
    if (scene.isEmpty()) {
        const QDir bin(QCoreApplication::applicationDirPath());
        for (const char* rel : {"../share/maxload/scenes/puma_tracked.json",
                                "../../scenes/puma_tracked.json", "../scenes/puma_tracked.json"})
            if (QFileInfo::exists(bin.filePath(rel))) {
                scene = bin.filePath(rel);
                break;
            }
    }
    if (!scene.isEmpty()) w.openScene(scene);
    w.show();
    if (!shotDir.isEmpty()) {
        QDir().mkpath(shotDir);
        w.resize(1600, 960);
        QObject::connect(w.runner(), &maxload::SolverRunner::finished, &w, [&w, shotDir] {
            QTimer::singleShot(300, &w, [&w, shotDir] {
                auto* tabs = w.resultCharts();
                const char* names[] = {"load-per-iteration", "joints", "path",    "torques",
                                       "motor-lines",        "det-Ja", "robot-3d"};
                for (int t = 0; t < tabs->count() && t < 7; ++t) {
                    tabs->setCurrentIndex(t);
                    const QString file =
                        QDir(shotDir).filePath(QString("main-window-%1.png").arg(names[t]));
                    if (tabs->widget(t) ==
                        w.robotView()) { // OpenGL: grab the screen, mid-animation
                        w.robotView()->setTime(0.9);
                        w.robotView()->play();
                        for (int k = 0; k < 40; ++k)
                            QApplication::processEvents(), QThread::msleep(25);
                        w.robotView()->pause();
                        for (int k = 0; k < 10; ++k)
                            QApplication::processEvents(), QThread::msleep(20);
                        w.screen()->grabWindow(w.winId()).save(file);
                        continue;
                    }
                    QApplication::processEvents();
                    w.grab().save(file);
                }
                // Last, the Sweep tab: a 25-point duration sweep, grabbed when it is done.
                auto* sp = w.sweepPanel();
                tabs->setCurrentWidget(sp);
                sp->parameterBox()->setCurrentIndex(0);
                sp->fromBox()->setValue(1.6);
                sp->toBox()->setValue(4.0);
                sp->stepsBox()->setValue(25);
                QObject::connect(sp, &maxload::SweepPanel::sweepFinished, &w, [&w, shotDir] {
                    QTimer::singleShot(300, &w, [&w, shotDir] {
                        w.grab().save(QDir(shotDir).filePath("main-window-sweep.png"));
                        QApplication::quit();
                    });
                });
                sp->start();
            });
        });
        QTimer::singleShot(200, &w, &maxload::MainWindow::run);
    }
    return app.exec();
}
