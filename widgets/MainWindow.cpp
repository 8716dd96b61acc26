#include "MainWindow.h"

#include "SweepPanel.h"
#include "TaskEditor.h"
#include "WhyPanel.h"

#include "AnimationExport.h"
#include "BaseEditor.h"
#include "ChartExport.h"
#include "Icons.h"
#include "JointTable.h"
#include "LinksEditor.h"
#include "LoadHistoryChart.h"
#include "MotorEditor.h"
#include "ObstacleTable.h"
#include "PresentationView.h"
#include "RedundancyEditor.h"
#include "ResultCharts.h"
#include "RobotView.h"
#include "RunsPanel.h"
#include "SceneEditor.h"
#include "UrdfImportDialog.h"
#include "kinematics/Kinematics.h"
#include "report/Export.h"
#include "scene/SceneLoader.h"
#include "scene/UrdfScene.h"
#include "support/Versions.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressDialog>
#include <QSaveFile>
#include <QScreen>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTextBrowser>
#include <QToolBar>
#include <QToolTip>
#include <cmath>
#include <sstream>

/// resources/maxload.qrc lives in this static library: its registration must be referenced.
static void initResources() {
    Q_INIT_RESOURCE(maxload);
}

namespace maxload {

MainWindow::MainWindow(const MainWindowOptions& options, QWidget* parent)
    : QMainWindow(parent), options_(options), runner_(new SolverRunner(this)) {
    initResources();
    QApplication::setWindowIcon(appIcon()); // the windows' and dialogs' (and the task bar's)
    createResultViews();
    createEditorDock();
    createActions();
    createMenusAndToolBar();
    progress_ = new QLabel(tr("Ready"));
    progress_->setObjectName("progress");
    statusBar()->addWidget(progress_, 1);
    connect(runner_, &SolverRunner::started, this, &MainWindow::updateActions);
    connect(runner_, &SolverRunner::iterationFinished, this, &MainWindow::onIteration);
    connect(runner_, &SolverRunner::paused, this, &MainWindow::onPaused);
    connect(runner_, &SolverRunner::finished, this, &MainWindow::onFinished);
    connect(runner_, &SolverRunner::failed, this, &MainWindow::onFailed);
    setAcceptDrops(true);
    rebuildRecentMenu();
    QSettings settings;
    restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
    if (!settings.contains("mainWindow/geometry")) fitFirstStart();
    restoreState(settings.value("mainWindow/state").toByteArray()); // the dock and toolbar
    // the robot's column and the charts beside it, as the user left them
    // (once laid out: a splitter not yet shown hands its space out by stretch factors)
    if (!central_->restoreState(settings.value("mainWindow/central").toByteArray()) ||
        !column_->restoreState(settings.value("mainWindow/column").toByteArray()))
        QTimer::singleShot(0, this, &MainWindow::sizeCentralAtFirstStart);
    // the editors as wide as they ask, whatever split was restored (one saved on a smaller
    // screen squeezed the obstacle table into scrolling)
    QTimer::singleShot(0, this, [this] {
        auto* dock = findChild<QDockWidget*>("scenarioDock");
        if (dock && dock->isVisible() && !dock->isFloating() &&
            dock->width() < dock->sizeHint().width())
            resizeDocks({dock}, {dock->sizeHint().width()}, Qt::Horizontal);
    });
    editTabs_->setCurrentIndex(settings.value("mainWindow/editor", 0).toInt());
    updateActions();
    showSummary(nullptr);
}

/// The 3D view above the summary (unless MainWindowOptions::robotView is off), beside the
/// result tabs: m_L per iteration first, the sweep last. The robot stays in view whichever tab
/// is shown; its instant is a cursor on every time chart, and a click on one moves it there.
void MainWindow::createResultViews() {
    chart_ = new LoadHistoryChart;
    results_ = new ResultCharts;
    results_->insertTab(0, chart_, tr("m_L per iteration (Fig. 3)"));
    results_->setCurrentIndex(0);
    if (options_.robotView) {
        robot_ = new RobotView;
        robot_->setObjectName("robotView");
        connect(robot_, &RobotView::timeChanged, results_, &ResultCharts::setTimeCursor);
        connect(results_, &ResultCharts::timeClicked, robot_, [this](double t) {
            robot_->pause();
            robot_->setTime(t);
        });
    }
    // the iteration inspector: a point of the m_L chart draws its LP's candidate
    connect(chart_, &LoadHistoryChart::iterationSelected, this, &MainWindow::inspectIteration);
    why_ = new WhyPanel;
    why_->setObjectName("whyPanel");
    results_->addTab(why_, tr("Why this load"));
    sweep_ = new SweepPanel;
    results_->addTab(sweep_, tr("Sweep"));
    runs_ = new RunsPanel;
    runs_->setObjectName("runsPanel");
    results_->addTab(runs_, tr("Runs"));
    connect(runs_, &RunsPanel::compared, this, &MainWindow::compareRuns);
    connect(runs_, &RunsPanel::restoreRequested, this, &MainWindow::restoreRun);
    summary_ = new QTextBrowser;
    summary_->setObjectName("summary");
    summary_->setMinimumWidth(240);
    summary_->setMaximumWidth(420);
    // each section title and badge links to its explanation (ReportSection::help): shown as a
    // tooltip on hover, and on a click (no navigation)
    summary_->setOpenLinks(false);
    connect(summary_, &QTextBrowser::highlighted, this, &MainWindow::showSummaryHelp);
    connect(summary_, &QTextBrowser::anchorClicked, this, &MainWindow::showSummaryHelp);
    column_ = new QSplitter(Qt::Vertical);
    column_->setObjectName("robotColumn");
    column_->setChildrenCollapsible(false);
    if (robot_) column_->addWidget(robot_);
    column_->addWidget(summary_);
    central_ = new QSplitter;
    central_->setObjectName("centralSplit");
    central_->setChildrenCollapsible(false);
    central_->addWidget(column_);
    central_->addWidget(results_);
    central_->setStretchFactor(1, 1);
    // presentation mode's chart, in the tabs' place while presenting
    present_ = new PresentationView(results_, kPresentScale);
    present_->setObjectName("presentation");
    present_->hide();
    central_->addWidget(present_);
    if (robot_)
        connect(robot_, &RobotView::timeChanged, present_, &PresentationView::setTimeCursor);
    setCentralWidget(central_);
}

namespace {
/// The same joints, by name and kind: one run's trajectory means something on the other's
/// robot.
bool sameRobot(const RobotModel& a, const RobotModel& b) {
    if (a.dof() != b.dof()) return false;
    for (int i = 0; i < a.dof(); ++i)
        if (a.joint(i).name != b.joint(i).name || a.joint(i).type != b.joint(i).type) return false;
    return true;
}
} // namespace

/// Runs a and b of the Runs tab compared: b's result on the charts and in 3D, a's trajectory
/// beside it (the same robot only); (-1, -1): back to the last result, with its own scenario.
void MainWindow::compareRuns(int a, int b) {
    if (a < 0 || b < 0) {
        if (result_ && resultScenario_) {
            results_->showResult(*resultScenario_, *result_);
            if (robot_) robot_->setResult(*resultScenario_, *result_);
        }
        return;
    }
    const KeptRun& shown = runs_->run(b);
    const KeptRun& other = runs_->run(a);
    results_->showResult(shown.scenario, shown.result);
    if (robot_) robot_->setResult(shown.scenario, shown.result);
    QList<IterateOverlay> beside;
    if (sameRobot(other.scenario.model, shown.scenario.model))
        beside.append(
            {std::make_shared<const Trajectory>(other.result.optimal),
             tr("run %1 (m_L = %2 kg)").arg(other.number).arg(other.result.loadMass, 0, 'f', 4),
             tr("run %1").arg(other.number), false});
    results_->showIterates(shown.scenario, beside);
    if (robot_) robot_->showIterates(beside);
    progress_->setText(
        beside.isEmpty()
            ? tr("Run %1 shown; run %2 is of another robot: compared in the table only")
                  .arg(shown.number)
                  .arg(other.number)
            : tr("Run %1 shown, run %2 beside it (dash-dot) on every chart and in 3D")
                  .arg(shown.number)
                  .arg(other.number));
}

/// A kept run's scene back: as one undoable edit of the open scene when it was solved from
/// it, else as a new unsaved scene (Save asks where: the open file is not overwritten).
void MainWindow::restoreRun(int k) {
    const KeptRun run = runs_->run(k); // (a copy: opening a scene may change the panel)
    if (run.scenePath != scenePath_) {
        if (!maybeDiscard()) return;
        showDocument(SceneDocument{run.document, {}, -1}, QString(),
                     tr("run %1's scene").arg(run.number));
        progress_->setText(
            tr("Run %1's scene opened, unsaved (it was of %2)")
                .arg(run.number)
                .arg(run.scenePath.isEmpty() ? tr("an unsaved scene") : run.scenePath));
        return;
    }
    QString error;
    if (!editor_->setEditedDocument(run.document, tr("restore run %1's scene").arg(run.number),
                                    &error))
        QMessageBox::warning(this, tr("Restore a run's scene"), error);
    else
        progress_->setText(tr("Run %1's scene restored (Undo takes it back)").arg(run.number));
}

void MainWindow::exportAnimationDialog() {
    if (!robot_) return;
    QSettings settings;
    const QString folder =
        QFileDialog::getExistingDirectory(this, tr("Export animation: the folder for its frames"),
                                          settings.value("export/animationFolder").toString());
    if (folder.isEmpty()) return;
    bool ok = false;
    const int fps = QInputDialog::getInt(this, tr("Export animation"),
                                         tr("Frames per second of motion:"), 25, 1, 120, 1, &ok);
    if (!ok) return;
    settings.setValue("export/animationFolder", folder);
    exportAnimation(folder, fps);
}

AnimationExport* MainWindow::exportAnimation(const QString& folder, double fps) {
    if (!robot_) return nullptr;
    auto* job = new AnimationExport(robot_, folder, fps, this);
    if (!job->start()) {
        QMessageBox::warning(this, tr("Export animation"), job->error());
        delete job;
        return nullptr;
    }
    auto* dialog = new QProgressDialog(tr("Exporting the animation, frame by frame..."),
                                       tr("Cancel"), 0, job->frameCount(), this);
    dialog->setMinimumDuration(0);
    dialog->setWindowModality(Qt::WindowModal); // (no Play, scrub or solve under the frames)
    connect(job, &AnimationExport::progress, dialog, &QProgressDialog::setValue);
    connect(dialog, &QProgressDialog::canceled, job, &AnimationExport::cancel);
    connect(job, &AnimationExport::finished, this, [this, job, dialog](bool ok, const QString& m) {
        dialog->deleteLater();
        job->deleteLater();
        progress_->setText(ok ? tr("Animation exported: %1").arg(m)
                              : tr("Animation not exported: %1").arg(m));
    });
    return job;
}

void MainWindow::setPresenting(bool on) {
    if (on == presenting_) return;
    presenting_ = on;
    presentAct_->setChecked(on);
    auto scaled = [](QFont f, double k) {
        f.setPointSizeF(f.pointSizeF() * k);
        return f;
    };
    if (on) {
        beforePresenting_ = {saveGeometry(),        saveState(),
                             central_->saveState(), column_->saveState(),
                             summary_->font(),      robot_ ? robot_->font() : QFont(),
                             isMaximized()};
        for (QDockWidget* d : findChildren<QDockWidget*>()) d->hide();
        for (QToolBar* t : findChildren<QToolBar*>()) t->hide();
        menuBar()->hide();
        results_->hide();
        present_->refresh();
        present_->show();
        summary_->setFont(scaled(summary_->font(), kPresentScale));
        summary_->document()->setDefaultFont(summary_->font());
        summary_->setMaximumWidth(QWIDGETSIZE_MAX);
        if (robot_) robot_->setFont(scaled(robot_->font(), kPresentScale));
        setGeometry(screen()->geometry()); // (where no window manager does it)
        showFullScreen();
        // once laid out full screen: the robot and the chart half the screen each, the robot
        // over the summary's explanation of the last step
        QTimer::singleShot(0, this, [this] {
            if (!presenting_) return;
            const QRect area = screen()->geometry();
            central_->setSizes({area.width() / 2, 0, area.width() / 2});
            column_->setSizes({area.height() * 62 / 100, area.height() * 38 / 100});
        });
        progress_->setText(tr("Presenting: F11 ends it; F5 runs, F10 steps"));
        return;
    }
    present_->hide();
    results_->show();
    summary_->setFont(beforePresenting_.summaryFont);
    summary_->document()->setDefaultFont(beforePresenting_.summaryFont);
    summary_->setMaximumWidth(420);
    if (robot_) robot_->setFont(beforePresenting_.infoFont);
    menuBar()->show();
    beforePresenting_.maximized ? showMaximized() : showNormal();
    restoreGeometry(beforePresenting_.geometry);
    restoreState(beforePresenting_.state); // (the dock and the toolbar where they were)
    central_->restoreState(beforePresenting_.central);
    column_->restoreState(beforePresenting_.column);
}

/// At first start: the robot 45 % of its column's height, the column as wide as the summary
/// allows (420 px) when the charts keep 560 px, else down to its least (the view's controls).
void MainWindow::sizeCentralAtFirstStart() {
    const int h = column_->height();
    if (robot_) column_->setSizes({h * 45 / 100, h - h * 45 / 100});
    const int w = central_->width();
    const int col = std::clamp(w - 560, 240, 420);
    central_->setSizes({col, std::max(200, w - col)});
}

/// The scene's editors in a dock: every value, the links and motors, the obstacles; one undo
/// stack for all.
void MainWindow::createEditorDock() {
    undo_ = new QUndoStack(this);
    editor_ = new SceneEditor(undo_);
    auto* dock = new QDockWidget(tr("Scenario"), this);
    dock->setObjectName("scenarioDock");
    joints_ = new JointTable(editor_);
    obstacles_ = new ObstacleTable(editor_);
    editTabs_ = new QTabWidget;
    // the purpose-built editors first; the joint table and the tree of every value last
    task_ = new TaskEditor(editor_);
    redundancy_ = new RedundancyEditor(editor_);
    motors_ = new MotorEditor(editor_);
    links_ = new LinksEditor(editor_);
    base_ = new BaseEditor(editor_);
    editTabs_->addTab(task_, tr("Task"));
    editTabs_->addTab(redundancy_, tr("Redundancy"));
    editTabs_->addTab(motors_, tr("Motors"));
    editTabs_->addTab(links_, tr("Links"));
    editTabs_->addTab(base_, tr("Base"));
    editTabs_->addTab(obstacles_, tr("Obstacles"));
    editTabs_->addTab(joints_, tr("Joints"));
    editTabs_->addTab(editor_, tr("All values"));
    dock->setWidget(editTabs_);
    editor_->setMinimumWidth(380);
    addDockWidget(Qt::LeftDockWidgetArea, dock);
    connect(editor_, &SceneEditor::documentChanged, this, &MainWindow::onDocumentEdited);
    connect(undo_, &QUndoStack::cleanChanged, this,
            [this](bool clean) { setWindowModified(!clean); });
}

void MainWindow::createActions() {
    openAct_ = new QAction(actionIcon(ActionIcon::Open), tr("&Open scene..."), this);
    openAct_->setShortcut(QKeySequence::Open);
    connect(openAct_, &QAction::triggered, this, &MainWindow::openDialog);
    runAct_ = new QAction(actionIcon(ActionIcon::Run), tr("&Run"), this);
    runAct_->setShortcut(Qt::Key_F5);
    runAct_->setToolTip(tr("Run the ILP to its end (F5); after Step, go on from the pause"));
    connect(runAct_, &QAction::triggered, this, &MainWindow::run);
    stepAct_ = new QAction(actionIcon(ActionIcon::Step), tr("S&tep"), this);
    stepAct_->setShortcut(Qt::Key_F10);
    stepAct_->setToolTip(tr("Solve one LP of the ILP, then pause (F10): watch the method "
                            "iteration by iteration"));
    connect(stepAct_, &QAction::triggered, this, &MainWindow::step);
    cancelAct_ = new QAction(actionIcon(ActionIcon::Cancel), tr("&Cancel"), this);
    cancelAct_->setShortcut(Qt::Key_Escape);
    connect(cancelAct_, &QAction::triggered, this, &MainWindow::cancelRun);
    importUrdfAct_ = new QAction(tr("&Import URDF..."), this);
    importUrdfAct_->setToolTip(tr("A robot from its URDF as a new scene, with a starter task"));
    connect(importUrdfAct_, &QAction::triggered, this, &MainWindow::importUrdfFromDialog);
    exportCsvAct_ = new QAction(actionIcon(ActionIcon::Export), tr("Export &trajectory..."), this);
    exportCsvAct_->setToolTip(tr("The trajectory as CSV at the nodes, or at a controller's cycle "
                                 "as CSV or a ROS JointTrajectory (YAML)"));
    connect(exportCsvAct_, &QAction::triggered, this, &MainWindow::exportCsv);
    exportJsonAct_ = new QAction(tr("Export summary as &JSON..."), this);
    connect(exportJsonAct_, &QAction::triggered, this, &MainWindow::exportJson);
    exportAnimationAct_ = new QAction(tr("Export &animation..."), this);
    exportAnimationAct_->setToolTip(tr("The 3D animation as PNG frames for slides, and as a "
                                       "video where ffmpeg is installed"));
    exportAnimationAct_->setEnabled(options_.robotView);
    connect(exportAnimationAct_, &QAction::triggered, this, &MainWindow::exportAnimationDialog);
    saveAsAct_ = new QAction(tr("Save scene &as..."), this);
    saveAsAct_->setShortcut(QKeySequence::SaveAs);
    connect(saveAsAct_, &QAction::triggered, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Save scene"), scenePath_,
                                                          tr("Scene files (*.json)"));
        if (!path.isEmpty()) saveSceneAs(path);
    });
    saveAct_ = new QAction(actionIcon(ActionIcon::Save), tr("&Save scene"), this);
    saveAct_->setShortcut(QKeySequence::Save);
    connect(saveAct_, &QAction::triggered, this, [this] {
        if (scenePath_.isEmpty())
            saveAsAct_->trigger();
        else
            saveSceneAs(scenePath_);
    });
    resetAct_ = new QAction(tr("Re&set to the initial trajectory"), this);
    connect(resetAct_, &QAction::triggered, this, &MainWindow::resetToInitial);
    quitAct_ = new QAction(tr("&Quit"), this);
    quitAct_->setShortcut(QKeySequence::Quit);
    connect(quitAct_, &QAction::triggered, this, &QWidget::close);
    presentAct_ = new QAction(tr("&Present"), this);
    presentAct_->setShortcut(Qt::Key_F11);
    presentAct_->setCheckable(true);
    presentAct_->setToolTip(tr("Full screen for a projector: the robot and one chart large, the "
                               "step explanation in large type (F11 again ends it)"));
    connect(presentAct_, &QAction::toggled, this, &MainWindow::setPresenting);
    // (on the window too: their shortcuts work with the menu bar and tool bar hidden)
    addActions({runAct_, stepAct_, cancelAct_, presentAct_});
}

void MainWindow::createMenusAndToolBar() {
    auto* file = menuBar()->addMenu(tr("&File"));
    file->addAction(openAct_);
    recentMenu_ = file->addMenu(tr("Open &recent"));
    recentMenu_->setObjectName("recentMenu");
    examplesMenu_ = file->addMenu(tr("Open &example"));
    examplesMenu_->setObjectName("examplesMenu");
    for (const QString& resource : exampleScenes())
        examplesMenu_->addAction(exampleTitle(resource), this,
                                 [this, resource] { openExample(resource); });
    file->addAction(importUrdfAct_);
    file->addAction(saveAct_);
    file->addAction(saveAsAct_);
    file->addSeparator();
    file->addAction(exportCsvAct_);
    file->addAction(exportJsonAct_);
    file->addAction(exportAnimationAct_);
    file->addSeparator();
    file->addAction(quitAct_);
    auto* editMenu = menuBar()->addMenu(tr("&Edit"));
    auto* undoAct = undo_->createUndoAction(this, tr("&Undo"));
    undoAct->setShortcut(QKeySequence::Undo);
    auto* redoAct = undo_->createRedoAction(this, tr("&Redo"));
    redoAct->setShortcut(QKeySequence::Redo);
    editMenu->addAction(undoAct);
    editMenu->addAction(redoAct);
    auto* solve = menuBar()->addMenu(tr("&Solve"));
    solve->addAction(runAct_);
    solve->addAction(stepAct_);
    solve->addAction(cancelAct_);
    solve->addAction(resetAct_);
    auto* view = menuBar()->addMenu(tr("&View"));
    view->addAction(presentAct_);
    auto* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&Keyboard shortcuts"), this, &MainWindow::showShortcuts);
    help->addAction(tr("&About MaxLoad"), this, &MainWindow::showAbout);
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
    auto* tb = addToolBar(tr("Solve"));
    tb->setObjectName("solveToolBar");
    tb->addAction(openAct_);
    tb->addAction(saveAct_);
    tb->addSeparator();
    tb->addAction(runAct_);
    tb->addAction(stepAct_);
    tb->addAction(cancelAct_);
    tb->addSeparator();
    tb->addAction(exportCsvAct_);
}

void MainWindow::showObstacleEditor() {
    editTabs_->setCurrentWidget(obstacles_);
}

void MainWindow::showMotorEditor() {
    editTabs_->setCurrentWidget(motors_);
}

void MainWindow::showTaskEditor() {
    editTabs_->setCurrentWidget(task_);
}

void MainWindow::showRedundancyEditor() {
    editTabs_->setCurrentWidget(redundancy_);
}

void MainWindow::showLinksEditor() {
    editTabs_->setCurrentWidget(links_);
}

void MainWindow::showBaseEditor() {
    editTabs_->setCurrentWidget(base_);
}

bool MainWindow::openScene(const QString& path) {
    if (!maybeDiscard()) return false;
    try {
        // a URDF robot is expanded into the scene's joints here: the editors edit those, and
        // Save writes them (docs/urdf.md)
        showDocument(readSceneDocument(path.toStdString()), path, QFileInfo(path).fileName());
        rememberRecent(path);
        return true;
    } catch (const ScenarioError& e) {
        refuseScene(path, QString::fromStdString(e.what()));
        return false;
    }
}

QStringList MainWindow::exampleScenes() {
    QStringList paths;
    for (const QString& f : QDir(":/examples").entryList({"*.json"}, QDir::Files, QDir::Name))
        paths << ":/examples/" + f;
    return paths;
}

bool MainWindow::openExample(const QString& resource) {
    if (!maybeDiscard()) return false;
    QFile f(resource);
    try {
        if (!f.open(QIODevice::ReadOnly))
            throw ScenarioError("",
                                tr("the example %1 is not in the app").arg(resource).toStdString());
        // no file behind it: Save asks where to put it
        showDocument(SceneDocument{parseSceneText(f.readAll().toStdString()), {}, -1}, QString(),
                     QFileInfo(resource).fileName());
        return true;
    } catch (const ScenarioError& e) {
        refuseScene(resource, QString::fromStdString(e.what()));
        return false;
    }
}

/// A scene document becomes the current scene (throws ScenarioError, the current one kept):
/// the editors, the views and the title follow; undo history and the last result go.
void MainWindow::showDocument(const SceneDocument& sd, const QString& path, const QString& title) {
    LoadedScenario ls = scenarioFromDocument(sd);
    const Json& doc = sd.doc;
    dropCurrentRun();
    scenario_ = std::move(ls.scenario);
    scenePath_ = path;
    lastError_.clear();
    chart_->clear();
    runIterations_.clear();
    results_->clearResult();
    if (presenting_) present_->refresh();
    why_->clear();
    if (robot_) robot_->clearResult();
    result_.reset();
    resultScenario_.reset();
    report_.reset();
    motors_->setResult(nullptr);
    setWindowTitle(tr("%1[*] - MaxLoad").arg(title));
    editor_->setDocument(doc);
    sweep_->setDocument(doc, *scenario_);
    if (robot_) robot_->setScenario(*scenario_, &editor_->initial()); // and its initial trajectory
    undo_->clear();
    setWindowModified(false);
    QString warn;
    for (const auto& w : ls.warnings) warn += QString::fromStdString(w.text()) + "\n";
    progress_->setText(warn.isEmpty() ? tr("Loaded %1").arg(QString::fromStdString(scenario_->name))
                                      : tr("Loaded with warnings: %1").arg(warn.trimmed()));
    showSummary(nullptr);
    updateActions();
}

/// The current scene is kept; what is wrong is said field by field, in a window-modal box that
/// does not block (the app stays usable; a test can read and close it).
void MainWindow::refuseScene(const QString& path, const QString& error) {
    lastError_ = error;
    showOpenError(path, lastError_);
    progress_->setText(
        tr("Cannot open %1: %2").arg(QFileInfo(path).fileName(), lastError_.section('\n', 0, 0)));
}

void MainWindow::showOpenError(const QString& path, const QString& error) {
    constexpr int kShownLines = 12; // the rest in "Show Details..."
    const QStringList lines = error.split('\n');
    QString text = tr("%1 cannot be opened; the current scene is kept.\n\n%2")
                       .arg(QFileInfo(path).fileName(), lines.mid(0, kShownLines).join('\n'));
    if (lines.size() > kShownLines)
        text += tr("\n... and %1 more (Show Details...)").arg(lines.size() - kShownLines);
    auto* box =
        new QMessageBox(QMessageBox::Warning, tr("Cannot open scene"), text, QMessageBox::Ok, this);
    box->setObjectName("openSceneError");
    box->setAttribute(Qt::WA_DeleteOnClose);
    if (lines.size() > kShownLines) box->setDetailedText(error);
    box->open();
}

void MainWindow::onDocumentEdited(const Json& doc) {
    const Scenario* edited = editor_->scenario(); // the editor validated it already
    if (!edited) {
        progress_->setText(editor_->scenarioError());
        return;
    }
    scenario_ = *edited;
    sweep_->setDocument(doc, *scenario_);
    if (robot_) robot_->setScenario(*scenario_, &editor_->initial());
    showSummary(nullptr);
    if (runner_->isRunning() && askToRestart()) run();
}

/// Whether an edit restarts the running solve: the user's standing answer (QSettings
/// solver/restartOnEdit: always, never), else a question with "Do not ask again".
bool MainWindow::askToRestart() {
    QSettings settings;
    const QString standing = settings.value("solver/restartOnEdit", "ask").toString();
    if (standing == "always") return true;
    if (standing == "never") return false;
    QMessageBox box(QMessageBox::Question, tr("Restart the solve?"),
                    tr("The scenario changed while the solver runs. Restart with the new values?"),
                    QMessageBox::Yes | QMessageBox::No, this);
    auto* remember = new QCheckBox(tr("Do not ask again"), &box);
    box.setCheckBox(remember);
    const bool yes = box.exec() == QMessageBox::Yes;
    if (remember->isChecked()) settings.setValue("solver/restartOnEdit", yes ? "always" : "never");
    return yes;
}

bool MainWindow::saveSceneAs(const QString& path) {
    if (!saveText(path, jsonFileText(editor_->document()))) return false;
    scenePath_ = path;
    undo_->setClean();
    setWindowTitle(tr("%1[*] - MaxLoad").arg(QFileInfo(path).fileName()));
    return true;
}

bool MainWindow::maybeDiscard() {
    if (!isWindowModified() || !options_.confirmDiscard) return true;
    const auto answer = QMessageBox::warning(
        this, tr("Unsaved changes"), tr("The scenario has unsaved changes. Save them?"),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Save) return scenePath_.isEmpty() ? false : saveSceneAs(scenePath_);
    return answer == QMessageBox::Discard;
}

QStringList MainWindow::recentFiles() const {
    return QSettings().value("recentFiles").toStringList();
}

void MainWindow::rememberRecent(const QString& path) {
    QStringList files = recentFiles();
    const QString abs = QFileInfo(path).absoluteFilePath();
    files.removeAll(abs);
    files.prepend(abs);
    while (files.size() > 8) files.removeLast();
    QSettings().setValue("recentFiles", files);
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
    if (!recentMenu_) return;
    recentMenu_->clear();
    for (const QString& f : recentFiles())
        recentMenu_->addAction(QFileInfo(f).fileName(), this, [this, f] { openScene(f); })
            ->setToolTip(f);
    recentMenu_->setEnabled(!recentMenu_->isEmpty());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
    if (e->mimeData()->hasUrls() && e->mimeData()->urls().size() == 1 &&
        e->mimeData()->urls().front().toLocalFile().endsWith(".json", Qt::CaseInsensitive))
        e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
    const QString f = e->mimeData()->urls().front().toLocalFile();
    if (openScene(f)) e->acceptProposedAction();
}

void MainWindow::openDialog() {
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Open scene"), QFileInfo(scenePath_).path(), tr("Scene files (*.json)"));
    if (!path.isEmpty()) openScene(path);
}

void MainWindow::run() {
    if (!scenario_) return;
    if (runner_->isStepping()) { // after Step, paused or not: go on to the end
        runner_->resume();
        progress_->setText(tr("Solving..."));
        updateActions();
        return;
    }
    chart_->clear();
    runIterations_.clear();
    runClock_.start();
    runner_->start(*scenario_);
    progress_->setText(tr("Solving..."));
    updateActions();
}

void MainWindow::step() {
    if (!scenario_) return;
    if (!runner_->isRunning()) {
        chart_->clear();
        runIterations_.clear();
        runClock_.start();
    }
    runner_->step(*scenario_);
    progress_->setText(tr("Solving one LP..."));
    updateActions();
}

void MainWindow::onPaused(int lpSolves) {
    progress_->setText(progress_->text() + tr(" | paused after LP %1: Step (F10) for the next, "
                                              "Run (F5) to go on")
                                               .arg(lpSolves));
    showStepExplanation();
    updateActions();
}

namespace {
QString sectionHtml(const ReportSection& s, QStringList& helps); // (below, with the summary)
} // namespace

void MainWindow::showStepExplanation() {
    if (!scenario_ || !lastIteration_) return;
    const ReportSection s = iterationExplanation(
        *scenario_, *lastIteration_, previousIteration_ ? &*previousIteration_ : nullptr);
    QString h = QString("<h3>%1</h3><p>%2</p>")
                    .arg(QString::fromStdString(scenario_->name).toHtmlEscaped(),
                         QString::fromStdString(scenarioSetup(*scenario_)).toHtmlEscaped());
    summaryHelp_.clear();
    h += sectionHtml(s, summaryHelp_);
    h += tr("<p>Step (F10) solves the next LP, Run (F5) goes on to the end.</p>");
    summary_->setHtml(h);
}

void MainWindow::cancelRun() {
    runner_->cancel();
    progress_->setText(tr("Cancelling (returns within one LP solve)..."));
}

void MainWindow::dropCurrentRun() {
    if (!runner_->isRunning()) return;
    runner_->cancel(); // also drops a queued restart: exactly one run still reports
    ++staleRuns_;
}

void MainWindow::resetToInitial() {
    dropCurrentRun();
    chart_->clear();
    runIterations_.clear();
    results_->clearResult();
    if (presenting_) present_->refresh();
    why_->clear();
    if (robot_) robot_->clearResult();
    if (robot_ && scenario_) robot_->setScenario(*scenario_, &editor_->initial());
    motors_->setResult(nullptr);
    result_.reset();
    resultScenario_.reset();
    report_.reset();
    showSummary(nullptr);
    progress_->setText(tr("Reset to the initial trajectory"));
    updateActions();
}

/// The iteration inspector: LP `lp`'s candidate beside the result (LP 0: the initial
/// trajectory), and where the ILP rejected it, the trajectory that LP linearized about (the one
/// accepted last before it), on the charts and in 3D.
void MainWindow::inspectIteration(int lp) {
    if (!scenario_ || !result_) return;
    QList<IterateOverlay> shown;
    auto initial = [this] { return std::make_shared<const Trajectory>(result_->initial); };
    if (lp == 0) shown.append({initial(), tr("initial (LP 0)"), tr("LP 0"), false});
    for (size_t k = 0; k < runIterations_.size() && lp > 0; ++k) {
        const IterationReport& it = runIterations_[k];
        if (it.index != lp || !it.candidate) continue;
        const QString phase = QString::fromStdString(ilpPhaseName(it.phase));
        shown.append({it.candidate,
                      it.accepted ? tr("LP %1 (%2, accepted)").arg(lp).arg(phase)
                                  : tr("LP %1 (%2, rejected)").arg(lp).arg(phase),
                      tr("LP %1").arg(lp), !it.accepted});
        QString about;
        if (!it.accepted) {
            // (after a rejection the ILP keeps the trajectory it had: the last accepted one;
            // the refinement, no LP, starts from the ILP's result)
            const QString how =
                it.phase == IlpPhase::Refine ? tr("started from") : tr("linearized about");
            IterateOverlay from{initial(), tr("%1: the initial trajectory").arg(how), tr("LP 0"),
                                false};
            for (size_t b = k; b-- > 0;)
                if (runIterations_[b].accepted && runIterations_[b].candidate) {
                    const int index = runIterations_[b].index;
                    from = {runIterations_[b].candidate,
                            tr("%1: LP %2's result").arg(how).arg(index), tr("LP %1").arg(index),
                            false};
                    break;
                }
            shown.append(from);
            about = tr("; %1 (dash-dot)").arg(from.name);
        }
        progress_->setText(tr("LP %1's candidate (%2): m_L = %3 kg, defect %4, %5%6; beside the "
                              "result on the Joints, Path and Torques tabs and in 3D")
                               .arg(lp)
                               .arg(it.accepted ? tr("dash-dot") : tr("dotted"))
                               .arg(it.loadMass, 0, 'f', 4)
                               .arg(it.defect, 0, 'e', 1)
                               .arg(it.accepted ? tr("accepted") : tr("rejected"))
                               .arg(about));
        break;
    }
    results_->showIterates(*scenario_, shown);
    if (robot_) robot_->showIterates(shown);
}

void MainWindow::onIteration(const IterationReport& it) {
    chart_->addIteration(it);
    runIterations_.push_back(it);
    previousIteration_ = it.index > 1 ? lastIteration_ : std::nullopt;
    lastIteration_ = it;
    progress_->setText(tr("LP %1 (%2): m_L = %3 kg, %4, trust radius %5, defect %6")
                           .arg(it.index)
                           .arg(ilpPhaseName(it.phase))
                           .arg(it.loadMass, 0, 'f', 4)
                           .arg(it.accepted ? tr("accepted") : tr("rejected"))
                           .arg(it.radius, 0, 'g', 3)
                           .arg(it.defect, 0, 'e', 1));
    updateActions();
}

void MainWindow::onFinished(const IlpResult& r) {
    if (staleRuns_ > 0) { // a run of a scene no longer shown
        --staleRuns_;
        updateActions();
        return;
    }
    chart_->flush();
    if (r.optimalSource == ResultSource::Ilp) chart_->setFinalLoad(r.lpSolves, r.loadMass);
    result_ = r;
    resultScenario_ = scenario_;
    if (scenario_) report_ = makeResultReport(*scenario_, r);
    if (scenario_) results_->showResult(*scenario_, r);
    if (presenting_) present_->refresh(); // (the chosen chart, of the new result)
    if (scenario_) runs_->addRun(editor_->document(), *scenario_, r, scenePath_);
    if (scenario_) why_->setResult(editor_->document(), *scenario_, r);
    if (scenario_ && robot_) robot_->setResult(*scenario_, r);
    motors_->setResult(&r);
    progress_->setText(tr("%1: m_L = %2 kg after %3 LP solves (%4 s)")
                           .arg(QString::fromStdString(ilpStatusName(r.status)))
                           .arg(r.loadMass, 0, 'f', 4)
                           .arg(r.lpSolves)
                           .arg(r.solveSeconds, 0, 'f', 2));
    showSummary(report_ ? &*report_ : nullptr);
    updateActions();
}

void MainWindow::onFailed(const QString& message) {
    if (staleRuns_ > 0) {
        --staleRuns_;
        updateActions();
        return;
    }
    progress_->setText(tr("The task cannot be set up: %1").arg(message.section('\n', 0, 0)));
    summary_->setPlainText(message);
    updateActions();
}

void MainWindow::updateActions() {
    const bool running = runner_->isRunning();
    runAct_->setEnabled(scenario_.has_value());
    stepAct_->setEnabled(scenario_.has_value());
    cancelAct_->setEnabled(running);
    exportCsvAct_->setEnabled(result_.has_value());
    exportJsonAct_->setEnabled(result_.has_value());
}

namespace {
/// A tone's colour, readable on the palette (lighter shades on a dark desktop; a badge, white
/// text on the colour, keeps the deep ones).
QString toneColour(ReportTone tone, bool forBadge = false) {
    const bool dark = darkPalette() && !forBadge;
    if (tone == ReportTone::Good) return dark ? "#3fb950" : "#1a7f37";
    if (tone == ReportTone::Bad) return dark ? "#ff6b6b" : "#c62828";
    return tone == ReportTone::Warning ? (dark ? "#e3a33b" : "#a15c00") : QString();
}

QString lineHtml(const ReportLine& l) {
    const QString text = QString::fromStdString(l.text).toHtmlEscaped();
    const QString colour = toneColour(l.tone);
    return colour.isEmpty() ? text : QString("<span style='color:%1'>%2</span>").arg(colour, text);
}

/// `html` as a link to explanation number k of `helps` (MainWindow::showSummaryHelp), in the
/// text's own colour; none without an explanation.
QString helpLink(const QString& html, const std::string& help, QStringList& helps,
                 const QString& colour) {
    if (help.empty()) return html;
    helps << QString::fromStdString(help);
    return QString("<a href='help:%1' style='color:%2; text-decoration:none'>%3</a>")
        .arg(helps.size() - 1)
        .arg(colour, html);
}

/// A section of the report (report/ResultReport.h) as a paragraph: its title in bold, capitalized
/// as a heading, its statements one per line; the untitled headline larger. The title and each
/// badge link to their explanations, appended to `helps`.
QString sectionHtml(const ReportSection& s, QStringList& helps) {
    QStringList lines;
    for (const ReportLine& l : s.lines) lines << lineHtml(l);
    if (s.title.empty()) return "<p style='font-size:large'><b>" + lines.join("<br>") + "</b></p>";
    if (s.badges) { // each badge unbroken, the row wrapping between them
        QStringList badges;
        for (const ReportLine& l : s.lines) {
            const QString text =
                QString::fromStdString(l.text).toHtmlEscaped().replace(' ', "&nbsp;");
            const QString colour = toneColour(l.tone, true);
            badges << QString(
                          "<span style='background-color:%1; color:white'>&nbsp;%2&nbsp;</span>")
                          .arg(colour.isEmpty() ? "#555" : colour,
                               helpLink(text, l.help, helps, "white"));
        }
        // spaced rows, so that wrapped badges read as separate ones, not as one block
        return "<p style='line-height:150%'>" + badges.join(" ") + "</p>";
    }
    QString title = QString::fromStdString(s.title).toHtmlEscaped();
    title[0] = title[0].toUpper();
    title = helpLink(title, s.help, helps, qApp->palette().color(QPalette::Text).name());
    if (s.list)
        return "<p><b>" + title + "</b>:</p><ul><li>" + lines.join("</li><li>") + "</li></ul>";
    return "<p><b>" + title + "</b>: " + lines.join("<br>") + "</p>";
}
} // namespace

void MainWindow::showSummaryHelp(const QUrl& link) {
    bool ok = false;
    const int k = link.scheme() == "help" ? link.path().toInt(&ok) : -1;
    if (!ok || k < 0 || k >= summaryHelp_.size()) {
        QToolTip::hideText();
        return;
    }
    // rich text, so that the tooltip wraps
    QToolTip::showText(QCursor::pos(), "<p>" + summaryHelp_[k].toHtmlEscaped() + "</p>", summary_);
}

QString MainWindow::summaryText() const {
    return summary_->toPlainText();
}

QList<QAction*> MainWindow::exampleActions() const {
    return examplesMenu_->actions();
}

void MainWindow::showSummary(const ResultReport* report) {
    if (!scenario_) {
        summary_->setHtml(tr("<p>Open a scene file (<b>File &gt; Open</b>) to begin.</p>"));
        return;
    }
    QString h = QString("<h3>%1</h3><p>%2</p>")
                    .arg(QString::fromStdString(scenario_->name).toHtmlEscaped(),
                         QString::fromStdString(scenarioSetup(*scenario_)).toHtmlEscaped());
    summaryHelp_.clear();
    if (report) {
        for (const ReportSection& s : report->sections) h += sectionHtml(s, summaryHelp_);
    } else { // before a solve: what the scene says without the ILP, as it is edited
        for (const ReportSection& s : makePreviewReport(*scenario_, editor_->initial()).sections)
            h += sectionHtml(s, summaryHelp_);
        h += tr("<p>Press <b>Run</b> (F5) to find the heaviest load.</p>");
    }
    summary_->setHtml(h);
}

bool MainWindow::saveText(const QString& path, const std::string& text) {
    QSaveFile f(path); // all or nothing: an interrupted write never leaves half a file
    if (!f.open(QIODevice::WriteOnly) ||
        f.write(text.data(), static_cast<qint64>(text.size())) < 0 || !f.commit()) {
        lastError_ = tr("Cannot write %1: %2").arg(path, f.errorString());
        progress_->setText(lastError_);
        return false;
    }
    progress_->setText(tr("Wrote %1").arg(path));
    return true;
}

void MainWindow::exportCsv() {
    if (!result_ || !scenario_) return;
    const QString nodes = tr("CSV at the nodes (*.csv)");
    const QString controller = tr("CSV at a controller's cycle (*.csv)");
    const QString ros = tr("ROS JointTrajectory at a controller's cycle (*.yaml *.yml)");
    QSettings settings;
    QString filter = settings.value("export/trajectoryFilter", nodes).toString();
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export trajectory"), QString(),
                                     QStringList{nodes, controller, ros}.join(";;"), &filter);
    if (path.isEmpty()) return;
    settings.setValue("export/trajectoryFilter", filter);
    const TrajectoryFormat format = filter == ros          ? TrajectoryFormat::JointTrajectory
                                    : filter == controller ? TrajectoryFormat::ControllerCsv
                                                           : TrajectoryFormat::NodesCsv;
    double rate = 0.0;
    if (format != TrajectoryFormat::NodesCsv) {
        bool ok = false;
        rate = QInputDialog::getDouble(
            this, tr("Export trajectory"),
            tr("The controller's cycle (Hz): states and torques on the transcription's own "
               "interpolant"),
            settings.value("export/sampleRate", 1000.0).toDouble(), 0.001, 1e6, 3, &ok);
        if (!ok) return;
        settings.setValue("export/sampleRate", rate);
    }
    exportTrajectory(path, format, rate);
}

bool MainWindow::exportTrajectory(const QString& path, TrajectoryFormat format, double rate) {
    if (!result_ || !scenario_) return false;
    std::ostringstream os;
    try {
        if (format == TrajectoryFormat::NodesCsv) {
            writeTrajectoryCsv(os, *scenario_, result_->optimal);
        } else {
            const ControllerSamples s = controllerSamples(*scenario_, result_->optimal, rate);
            if (format == TrajectoryFormat::JointTrajectory)
                writeJointTrajectoryYaml(os, *scenario_, s);
            else
                writeControllerCsv(os, *scenario_, s);
        }
    } catch (const std::exception& e) { // a sampling too long for a file
        lastError_ = tr("Cannot export: %1").arg(QString::fromStdString(e.what()));
        progress_->setText(lastError_);
        return false;
    }
    return saveText(path, os.str());
}

void MainWindow::importUrdfFromDialog() {
    if (!maybeDiscard()) return;
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Import URDF"), QSettings().value("import/urdfFolder").toString(),
        tr("URDF (*.urdf *.xml);;All files (*)"));
    if (path.isEmpty()) return;
    QSettings().setValue("import/urdfFolder", QFileInfo(path).path());
    UrdfSummary summary;
    try {
        summary = summarizeUrdfFile(path.toStdString());
    } catch (const UrdfError& e) {
        refuseScene(path, QString::fromStdString(e.what()));
        return;
    }
    UrdfImportDialog dialog(path, summary, this);
    if (dialog.exec() != QDialog::Accepted) return;
    importUrdf(path, dialog.options(), dialog.collisionBodies());
}

bool MainWindow::importUrdf(const QString& path, const UrdfImportOptions& options,
                            bool collisionBodies) {
    SceneDocument sd;
    try {
        sd = sceneFromUrdf(path.toStdString(), options, nullptr, collisionBodies);
        showDocument(sd, QString(),
                     QString::fromStdString(sd.doc.value("name", std::string("robot"))));
    } catch (const ScenarioError& e) {
        refuseScene(path, QString::fromStdString(e.what()));
        return false;
    }
    setWindowModified(true); // a scene with no file yet: closing asks to save it
    return true;
}

void MainWindow::exportJson() {
    if (!result_ || !report_ || !scenario_) return;
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export summary"), QString(), tr("JSON (*.json)"));
    if (path.isEmpty()) return;
    saveText(path, jsonFileText(report_->json));
}

/// The first start (no saved geometry): 85 % of the screen's available area, at most
/// 1600x1000, but not below the window's minimum where the screen has room for it (a 1024 px
/// screen), centred on it.
void MainWindow::fitFirstStart() {
    const QRect area = screen()->availableGeometry();
    const QSize least = minimumSizeHint().boundedTo(area.size());
    const QSize size =
        QSize(std::min(1600, area.width() * 85 / 100), std::min(1000, area.height() * 85 / 100))
            .expandedTo(least);
    resize(size);
    move(area.center() - QPoint(size.width() / 2, size.height() / 2));
}

/// An example's menu entry: the scene's name, or its file name where it has none.
QString MainWindow::exampleTitle(const QString& resource) {
    QFile f(resource);
    if (f.open(QIODevice::ReadOnly)) try {
            const Json doc = parseSceneText(f.readAll().toStdString());
            if (doc.contains("name") && doc["name"].is_string())
                return QString::fromStdString(doc["name"].get<std::string>());
        } catch (const ScenarioError&) {
        }
    return QFileInfo(resource).fileName();
}

/// Every action with a shortcut, as a table.
void MainWindow::showShortcuts() {
    QString rows;
    for (QAction* a : findChildren<QAction*>()) {
        if (a->shortcut().isEmpty()) continue;
        rows += QString("<tr><td>%1</td><td><b>%2</b></td></tr>")
                    .arg(a->text().remove('&').remove("...").toHtmlEscaped(),
                         a->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped());
    }
    auto* box =
        new QMessageBox(QMessageBox::NoIcon, tr("Keyboard shortcuts"),
                        "<table cellspacing='6'>" + rows + "</table>", QMessageBox::Close, this);
    box->setObjectName("shortcutsDialog");
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
}

void MainWindow::showAbout() {
    QString libraries = QString("<li>Qt %1</li>").arg(qVersion());
    for (const auto& [name, version] : engineLibraries())
        libraries += QString("<li>%1 %2</li>")
                         .arg(QString::fromStdString(name), QString::fromStdString(version));
    auto* box = new QMessageBox(
        QMessageBox::NoIcon, tr("About MaxLoad"),
        tr("<h3>MaxLoad %1</h3><p>The heaviest payload a mobile manipulator can carry between "
           "two points, and the trajectory that carries it: Iterative Linear Programming on the "
           "linearized dynamics, under DC-motor torque-speed limits, joint limits and end-state "
           "tolerances.</p><p>Built with:</p><ul>%2</ul>")
            .arg(QApplication::applicationVersion(), libraries),
        QMessageBox::Close, this);
    box->setObjectName("aboutDialog");
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!maybeDiscard()) {
        e->ignore();
        return;
    }
    setPresenting(false); // (the layout to keep is the one it replaced)
    QSettings settings;
    settings.setValue("mainWindow/geometry", saveGeometry());
    settings.setValue("mainWindow/state", saveState());
    settings.setValue("mainWindow/central", central_->saveState());
    settings.setValue("mainWindow/column", column_->saveState());
    settings.setValue("mainWindow/editor", editTabs_->currentIndex());
    runner_->cancel();
    e->accept();
}

} // namespace maxload
