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
#include <cstdio>
#include <iterator>
#include <memory>

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName("MaxLoad");
    QApplication::setOrganizationName("MaxLoad");
    QApplication::setApplicationVersion(MAXLOAD_VERSION);
    maxload::MainWindow w;
    // --screenshots DIR [--prefix NAME]: solve the scene, save the window with each result tab
    // as NAME-TAB.png (NAME: main-window), quit (used by tools/make-screenshots.sh under
    // xvfb-run)
    QStringList args = QApplication::arguments().mid(1);
    QString shotDir, prefix = "main-window";
    if (const auto k = args.indexOf("--screenshots"); k >= 0 && k + 1 < args.size()) {
        shotDir = args[k + 1];
        args.remove(k, 2);
    }
    if (const auto k = args.indexOf("--prefix"); k >= 0 && k + 1 < args.size()) {
        prefix = args[k + 1];
        args.remove(k, 2);
    }
    const bool reserveSweep = args.removeAll("--reserve-sweep") > 0;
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
        if (w.scenario() && !w.scenario()->geometry.obstacles.empty()) w.showObstacleEditor();
        QObject::connect(
            w.runner(), &maxload::SolverRunner::finished, &w, [&w, shotDir, prefix, reserveSweep] {
                QTimer::singleShot(300, &w, [&w, shotDir, prefix, reserveSweep] {
                    auto* tabs = w.resultCharts();
                    const char* names[] = {"load-per-iteration",
                                           "joints",
                                           "path",
                                           "torques",
                                           "motor-lines",
                                           "det-Ja",
                                           "clearance",
                                           "closed-loop",
                                           "robot-3d"};
                    const int shots = static_cast<int>(std::size(names));
                    auto file = [shotDir, prefix](const QString& tab) {
                        return QDir(shotDir).filePath(QString("%1-%2.png").arg(prefix, tab));
                    };
                    auto settle = [](int ms) {
                        for (int k = 0; k < ms / 25; ++k)
                            QApplication::processEvents(), QThread::msleep(25);
                    };
                    for (int t = 0; t < tabs->count() && t < shots; ++t) {
                        tabs->setCurrentIndex(t);
                        if (auto* rv = w.robotView(); tabs->widget(t) == rv) {
                            // OpenGL: grab the screen, mid-animation
                            rv->setTime(0.8);
                            rv->play();
                            settle(300);
                            rv->pause();
                            settle(300);
                            w.screen()->grabWindow(w.winId()).save(file(names[t]));
                            if (const auto& r = w.lastResult();
                                r && !r->initialClearance.nodes.empty()) {
                                // the initial trajectory where it comes closest: red bodies
                                rv->setShowOptimal(false);
                                rv->setTime(r->initial.time(r->initialClearance.minNode));
                                settle(400);
                                w.screen()->grabWindow(w.winId()).save(file("robot-3d-initial"));
                                rv->setShowOptimal(true);
                            }
                            continue;
                        }
                        QApplication::processEvents();
                        w.grab().save(file(names[t]));
                    }
                    // Last, the Sweep tab: a 25-point duration sweep, then a 21-point sweep of the
                    // torque reserve from 0 to 0.2 (--reserve-sweep), each grabbed when it is done.
                    auto* sp = w.sweepPanel();
                    tabs->setCurrentWidget(sp);
                    auto sweep = [sp](const QString& path, double from, double to, int steps) {
                        sp->parameterBox()->setCurrentIndex(sp->parameterBox()->findData(path));
                        sp->fromBox()->setValue(from);
                        sp->toBox()->setValue(to);
                        sp->stepsBox()->setValue(steps);
                        sp->start();
                        if (!sp->isRunning()) { // refused (the panel says why): do not wait
                            std::fprintf(stderr,
                                         "maxload --screenshots: the sweep of %s did not "
                                         "start\n",
                                         qPrintable(path));
                            QApplication::exit(1);
                        }
                    };
                    auto round = std::make_shared<int>(0);
                    QObject::connect(
                        sp, &maxload::SweepPanel::sweepFinished, &w,
                        [&w, file, sweep, round, reserveSweep] {
                            QTimer::singleShot(300, &w, [&w, file, sweep, round, reserveSweep] {
                                w.grab().save(file(*round == 0 ? "sweep" : "sweep-torque-reserve"));
                                if ((*round)++ == 0 && reserveSweep) {
                                    sweep("task.torque_reserve", 0.0, 0.2, 21);
                                    return;
                                }
                                QApplication::quit();
                            });
                        });
                    sweep("task.duration", 1.6, 4.0, 25);
                });
            });
        QTimer::singleShot(200, &w, &maxload::MainWindow::run);
    }
    return app.exec();
}
