// maxload-screenshots: the app's windows as docs/screenshots shows them (used by
// tools/make-screenshots.sh under xvfb-run). Solves SCENE in the main window, saves the window
// with each result tab as NAME-TAB.png (NAME: main-window), runs a 25-point duration sweep (and
// with --reserve-sweep a 21-point sweep of the torque reserve) and saves the Sweep tab after
// each, and the summary with the Checks explanation as its tooltip; then quits. Not installed: a
// tool of the source tree, not of the app.
//
// Usage: maxload-screenshots DIR [--prefix NAME] [--reserve-sweep] SCENE
//        maxload-screenshots DIR --import-dialog URDF   (File > Import URDF's dialog, as
//        NAME-urdf-import.png)

#include "LoadHistoryChart.h"
#include "MainWindow.h"
#include "ResultCharts.h"
#include "RobotView.h"
#include "RunsPanel.h"
#include "SceneEditor.h"
#include "SweepPanel.h"
#include "UrdfImportDialog.h"
#include "WhyPanel.h"

#include <QApplication>
#include <QComboBox>
#include <QCursor>
#include <QDir>
#include <QDoubleSpinBox>
#include <QPalette>
#include <QScreen>
#include <QSpinBox>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTextCursor>
#include <QThread>
#include <QTimer>
#include <QToolTip>
#include <cstdio>
#include <iterator>
#include <memory>
#include <utility>

namespace {
/// The summary with the explanation of its "Checks" section as a user sees it on hovering the
/// title: the pointer on the link, the tooltip up, the screen grabbed (a tooltip is a window of
/// its own, not in the main window's grab).
void shotSummaryHelp(maxload::MainWindow& w, const QString& path) {
    auto* summary = w.findChild<QTextBrowser*>("summary");
    if (!summary) return;
    for (QTextBlock b = summary->document()->begin(); b.isValid(); b = b.next())
        for (auto it = b.begin(); !it.atEnd(); ++it) {
            const QTextFragment f = it.fragment();
            if (!f.charFormat().isAnchor() || f.text() != "Checks") continue;
            QTextCursor c(summary->document());
            c.setPosition(f.position() + 1);
            const QPoint at = summary->viewport()->mapToGlobal(summary->cursorRect(c).center());
            QCursor::setPos(at);
            for (int k = 0; k < 8; ++k) QApplication::processEvents(), QThread::msleep(25);
            emit summary->highlighted(QUrl(f.charFormat().anchorHref()));
            for (int k = 0; k < 12; ++k) QApplication::processEvents(), QThread::msleep(25);
            const QRect frame = w.frameGeometry();
            w.screen()
                ->grabWindow(0, frame.x(), frame.y(), frame.width(), frame.height())
                .save(path);
            QToolTip::hideText();
            return;
        }
}
} // namespace

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName("MaxLoad");
    QApplication::setOrganizationName("MaxLoad");
    QStringList args = QApplication::arguments().mid(1);
    QString prefix = "main-window";
    if (const auto k = args.indexOf("--prefix"); k >= 0 && k + 1 < args.size()) {
        prefix = args[k + 1];
        args.remove(k, 2);
    }
    const bool reserveSweep = args.removeAll("--reserve-sweep") > 0;
    // --why: the scene solved (with its refinement), then the Why this load tab once its
    // sensitivities are in and a bar's what-if has run: PREFIX-why-this-load.png, and exit
    const bool why = args.removeAll("--why") > 0;
    // --inspect N: the scene solved, LP N's point of the m_L chart selected, the Joints tab
    // with its candidate beside the result, in 3D too: PREFIX-iteration-inspector.png, and
    // exit
    int inspect = -1;
    // --compare PATH=VALUE: the scene solved, then again with PATH set to VALUE; the Runs tab
    // comparing the two (PREFIX-runs-compared.png) and the Torques tab with the first run
    // beside the second (PREFIX-runs-overlaid.png), and exit
    QString compareEdit;
    if (const auto k = args.indexOf("--compare"); k >= 0 && k + 1 < args.size()) {
        compareEdit = args[k + 1];
        args.remove(k, 2);
    }
    // --step N: Solve > Step N times; the summary then says what LP N did:
    // PREFIX-step-explanation.png, and exit
    int steps = 0;
    if (const auto k = args.indexOf("--step"); k >= 0 && k + 1 < args.size()) {
        steps = args[k + 1].toInt();
        args.remove(k, 2);
    }
    if (const auto k = args.indexOf("--inspect"); k >= 0 && k + 1 < args.size()) {
        inspect = args[k + 1].toInt();
        args.remove(k, 2);
    }
    // --dark: a dark desktop's palette (Fusion), to show the app following it
    if (args.removeAll("--dark") > 0) {
        QApplication::setStyle("Fusion");
        QPalette p;
        p.setColor(QPalette::Window, QColor(45, 45, 48));
        p.setColor(QPalette::WindowText, QColor(230, 230, 230));
        p.setColor(QPalette::Base, QColor(30, 30, 32));
        p.setColor(QPalette::AlternateBase, QColor(45, 45, 48));
        p.setColor(QPalette::Text, QColor(230, 230, 230));
        p.setColor(QPalette::Button, QColor(55, 55, 58));
        p.setColor(QPalette::ButtonText, QColor(230, 230, 230));
        p.setColor(QPalette::Highlight, QColor(38, 110, 190));
        p.setColor(QPalette::HighlightedText, Qt::white);
        p.setColor(QPalette::ToolTipBase, QColor(30, 30, 32));
        p.setColor(QPalette::ToolTipText, QColor(230, 230, 230));
        p.setColor(QPalette::PlaceholderText, QColor(140, 140, 140));
        QApplication::setPalette(p);
    }
    if (const auto k = args.indexOf("--import-dialog"); k >= 0 && k + 1 < args.size()) {
        const QString urdf = args[k + 1];
        maxload::UrdfImportDialog d(urdf, maxload::summarizeUrdfFile(urdf.toStdString()));
        d.show();
        for (int i = 0; i < 20; ++i) QApplication::processEvents(), QThread::msleep(25);
        QDir().mkpath(args[0]);
        return d.grab().save(QDir(args[0]).filePath(prefix + "-urdf-import.png")) ? 0 : 1;
    }
    if (args.size() != 2) {
        std::fprintf(
            stderr,
            "usage: maxload-screenshots DIR [--prefix NAME] [--reserve-sweep] [--dark] SCENE\n");
        return 2;
    }
    const QString shotDir = args[0], scene = args[1];
    maxload::MainWindow w;
    if (!w.openScene(scene)) {
        std::fprintf(stderr, "maxload-screenshots: cannot open %s: %s\n", qPrintable(scene),
                     qPrintable(w.lastError()));
        return 2;
    }
    w.show();
    QDir().mkpath(shotDir);
    w.resize(1600, 960);
    w.move(0, 0); // (on the 1600x1000 screen whole: the screen is grabbed, not the widget)
    // the editor that scene is about: its obstacles, else its motors (their windows fill in
    // with the result's operating points)
    if (w.scenario() && !w.scenario()->geometry.obstacles.empty())
        w.showObstacleEditor();
    else
        w.showMotorEditor();
    if (steps > 0) {
        QObject::connect(w.runner(), &maxload::SolverRunner::paused, &w,
                         [&w, shotDir, prefix, steps](int lps) {
                             QTimer::singleShot(300, &w, [&w, shotDir, prefix, steps, lps] {
                                 if (lps < steps) {
                                     w.step();
                                     return;
                                 }
                                 QApplication::processEvents();
                                 w.screen()->grabWindow(w.winId()).save(
                                     QDir(shotDir).filePath(prefix + "-step-explanation.png"));
                                 QApplication::quit();
                             });
                         });
        QTimer::singleShot(200, &w, [&w] { w.step(); });
        return app.exec();
    }
    if (!compareEdit.isEmpty()) {
        const QString path = compareEdit.section('=', 0, 0), value = compareEdit.section('=', 1);
        QObject::connect(
            w.runner(), &maxload::SolverRunner::finished, &w, [&w, shotDir, prefix, path, value] {
                QTimer::singleShot(300, &w, [&w, shotDir, prefix, path, value] {
                    maxload::RunsPanel* runs = w.runsPanel();
                    if (runs->runCount() == 1) { // the first run: the change, solved again
                        if (!w.sceneEditor()->setValue(path, value)) {
                            std::fprintf(stderr, "maxload-screenshots: %s\n",
                                         qPrintable(w.sceneEditor()->lastError()));
                            QApplication::exit(2);
                        }
                        w.run();
                        return;
                    }
                    auto settle = [] {
                        for (int k = 0; k < 16; ++k)
                            QApplication::processEvents(), QThread::msleep(25);
                    };
                    runs->compare(0, 1);
                    w.resultCharts()->setCurrentWidget(runs);
                    settle();
                    w.screen()->grabWindow(w.winId()).save(
                        QDir(shotDir).filePath(prefix + "-runs-compared.png"));
                    w.resultCharts()->setCurrentIndex(3); // Torques (Figs. 6-8)
                    if (auto* v = w.robotView()) v->setTime(1.0);
                    settle();
                    w.screen()->grabWindow(w.winId()).save(
                        QDir(shotDir).filePath(prefix + "-runs-overlaid.png"));
                    QApplication::quit();
                });
            });
        QTimer::singleShot(200, &w, [&w] { w.run(); });
        return app.exec();
    }
    if (inspect >= 0) {
        QObject::connect(w.runner(), &maxload::SolverRunner::finished, &w,
                         [&w, shotDir, prefix, inspect] {
                             QTimer::singleShot(300, &w, [&w, shotDir, prefix, inspect] {
                                 w.loadChart()->selectIteration(inspect);
                                 w.resultCharts()->setCurrentIndex(1); // Joints (Fig. 4)
                                 // the 3D view mid-motion: the candidate's robot see-through beside
                                 // the result
                                 if (auto* v = w.robotView()) {
                                     v->setTime(0.45 * w.scenario()->task.duration);
                                     v->play(); // (its first frames draw the scene)
                                     for (int k = 0; k < 12; ++k)
                                         QApplication::processEvents(), QThread::msleep(25);
                                     v->pause();
                                 }
                                 for (int k = 0; k < 12; ++k)
                                     QApplication::processEvents(), QThread::msleep(25);
                                 w.screen()->grabWindow(w.winId()).save(
                                     QDir(shotDir).filePath(prefix + "-iteration-inspector.png"));
                                 QApplication::quit();
                             });
                         });
        QTimer::singleShot(200, &w, [&w] { w.run(); });
        return app.exec();
    }
    if (why) {
        auto* panel = w.findChild<maxload::WhyPanel*>("whyPanel");
        auto* tabs = w.resultCharts();
        QObject::connect(panel, &maxload::WhyPanel::sensitivitiesShown, panel, [panel, tabs] {
            tabs->setCurrentWidget(panel);
            panel->runWhatIf(2); // the third bar: the default scene's theta1 K1
        });
        QObject::connect(panel, &maxload::WhyPanel::whatIfShown, panel, [&w, shotDir, prefix] {
            QTimer::singleShot(300, &w, [&w, shotDir, prefix] {
                QApplication::processEvents();
                w.screen()->grabWindow(w.winId()).save(
                    QDir(shotDir).filePath(prefix + "-why-this-load.png"));
                QApplication::quit();
            });
        });
        QTimer::singleShot(200, &w, [&w] { w.run(); });
        return app.exec();
    }
    QObject::connect(
        w.runner(), &maxload::SolverRunner::finished, &w, [&w, shotDir, prefix, reserveSweep] {
            QTimer::singleShot(300, &w, [&w, shotDir, prefix, reserveSweep] {
                auto* tabs = w.resultCharts();
                const char* names[] = {
                    "load-per-iteration", "joints",     "path",      "torques",
                    "motor-lines",        "det-Ja",     "clearance", "closed-loop",
                    "stability",          "utilization"};
                const int shots = static_cast<int>(std::size(names));
                auto file = [shotDir, prefix](const QString& tab) {
                    return QDir(shotDir).filePath(QString("%1-%2.png").arg(prefix, tab));
                };
                auto settle = [](int ms) {
                    for (int k = 0; k < ms / 25; ++k)
                        QApplication::processEvents(), QThread::msleep(25);
                };
                // the screen, not the widget: the 3D view beside the charts is OpenGL
                auto grab = [&w](const QString& path) {
                    w.screen()->grabWindow(w.winId()).save(path);
                };
                for (int t = 0; t < tabs->count() && t < shots; ++t) {
                    tabs->setCurrentIndex(t);
                    settle(100);
                    grab(file(names[t]));
                }
                if (auto* rv = w.robotView()) {
                    // mid-animation, beside the torques
                    tabs->setCurrentIndex(3);
                    rv->setTime(0.8);
                    rv->play();
                    settle(300);
                    rv->pause();
                    settle(300);
                    grab(file("robot-3d"));
                    if (const auto& r = w.lastResult(); r && !r->initialClearance.nodes.empty()) {
                        // the initial trajectory where it comes closest: red bodies
                        rv->setShowOptimal(false);
                        rv->setTime(r->initial.time(r->initialClearance.minNode));
                        settle(400);
                        grab(file("robot-3d-initial"));
                        rv->setShowOptimal(true);
                    }
                }
                // The purpose-built editors, beside the first result tab
                tabs->setCurrentIndex(0);
                using Show = void (maxload::MainWindow::*)();
                const std::pair<Show, const char*> editors[] = {
                    {&maxload::MainWindow::showTaskEditor, "editor-task"},
                    {&maxload::MainWindow::showMotorEditor, "editor-motors"},
                    {&maxload::MainWindow::showRedundancyEditor, "editor-redundancy"},
                    {&maxload::MainWindow::showLinksEditor, "editor-links"},
                    {&maxload::MainWindow::showBaseEditor, "editor-base"}};
                for (const auto& [show, name] : editors) {
                    (w.*show)();
                    settle(100);
                    w.screen()->grabWindow(w.winId()).save(file(name));
                }
                shotSummaryHelp(w, file("summary-help"));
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
                                     "maxload-screenshots: the sweep of %s did not "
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
                            w.screen()->grabWindow(w.winId()).save(
                                file(*round == 0 ? "sweep" : "sweep-torque-reserve"));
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
    return app.exec();
}
