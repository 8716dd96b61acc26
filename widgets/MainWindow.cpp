#include "MainWindow.h"

#include "SweepPanel.h"

#include "JointTable.h"
#include "LoadHistoryChart.h"
#include "ObstacleTable.h"
#include "ResultCharts.h"
#include "RobotView.h"
#include "SceneEditor.h"
#include "io/Export.h"
#include "kinematics/Kinematics.h"
#include "scene/SceneLoader.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSaveFile>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTextBrowser>
#include <QToolBar>
#include <cmath>
#include <sstream>

namespace maxload {

MainWindow::MainWindow(const MainWindowOptions& options, QWidget* parent)
    : QMainWindow(parent), options_(options), runner_(new SolverRunner(this)) {
    chart_ = new LoadHistoryChart;
    results_ = new ResultCharts;
    results_->insertTab(0, chart_, tr("m_L per iteration (Fig. 3)"));
    results_->setCurrentIndex(0);
    if (options_.robotView) {
        robot_ = new RobotView;
        results_->addTab(robot_, tr("Robot (3D)"));
    }
    sweep_ = new SweepPanel;
    results_->addTab(sweep_, tr("Sweep"));
    summary_ = new QTextBrowser;
    summary_->setMinimumWidth(240);
    summary_->setMaximumWidth(420);
    auto* split = new QSplitter;
    split->addWidget(summary_);
    split->addWidget(results_);
    split->setStretchFactor(1, 1);
    setCentralWidget(split);

    undo_ = new QUndoStack(this);
    editor_ = new SceneEditor(undo_);
    auto* dock = new QDockWidget(tr("Scenario"), this);
    dock->setObjectName("scenarioDock");
    joints_ = new JointTable(editor_);
    obstacles_ = new ObstacleTable(editor_);
    editTabs_ = new QTabWidget;
    editTabs_->addTab(editor_, tr("All values"));
    editTabs_->addTab(joints_, tr("Links and motors"));
    editTabs_->addTab(obstacles_, tr("Obstacles"));
    dock->setWidget(editTabs_);
    editor_->setMinimumWidth(380);
    addDockWidget(Qt::LeftDockWidgetArea, dock);
    connect(editor_, &SceneEditor::documentChanged, this, &MainWindow::onDocumentEdited);
    connect(undo_, &QUndoStack::cleanChanged, this,
            [this](bool clean) { setWindowModified(!clean); });

    openAct_ = new QAction(tr("&Open scene..."), this);
    openAct_->setShortcut(QKeySequence::Open);
    connect(openAct_, &QAction::triggered, this, &MainWindow::openDialog);
    runAct_ = new QAction(tr("&Run"), this);
    runAct_->setShortcut(Qt::Key_F5);
    connect(runAct_, &QAction::triggered, this, &MainWindow::run);
    cancelAct_ = new QAction(tr("&Cancel"), this);
    cancelAct_->setShortcut(Qt::Key_Escape);
    connect(cancelAct_, &QAction::triggered, this, &MainWindow::cancelRun);
    exportCsvAct_ = new QAction(tr("Export trajectory as &CSV..."), this);
    connect(exportCsvAct_, &QAction::triggered, this, &MainWindow::exportCsv);
    exportJsonAct_ = new QAction(tr("Export summary as &JSON..."), this);
    connect(exportJsonAct_, &QAction::triggered, this, &MainWindow::exportJson);
    auto* saveAs = new QAction(tr("Save scene &as..."), this);
    saveAs->setShortcut(QKeySequence::SaveAs);
    connect(saveAs, &QAction::triggered, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Save scene"), scenePath_,
                                                          tr("Scene files (*.json)"));
        if (!path.isEmpty()) saveSceneAs(path);
    });
    auto* save = new QAction(tr("&Save scene"), this);
    save->setShortcut(QKeySequence::Save);
    connect(save, &QAction::triggered, this, [this, saveAs] {
        if (scenePath_.isEmpty())
            saveAs->trigger();
        else
            saveSceneAs(scenePath_);
    });
    auto* resetAct = new QAction(tr("Re&set to the initial trajectory"), this);
    connect(resetAct, &QAction::triggered, this, &MainWindow::resetToInitial);
    auto* quit = new QAction(tr("&Quit"), this);
    quit->setShortcut(QKeySequence::Quit);
    connect(quit, &QAction::triggered, this, &QWidget::close);

    auto* file = menuBar()->addMenu(tr("&File"));
    file->addAction(openAct_);
    recentMenu_ = file->addMenu(tr("Open &recent"));
    file->addAction(save);
    file->addAction(saveAs);
    file->addSeparator();
    file->addAction(exportCsvAct_);
    file->addAction(exportJsonAct_);
    file->addSeparator();
    file->addAction(quit);
    auto* editMenu = menuBar()->addMenu(tr("&Edit"));
    auto* undoAct = undo_->createUndoAction(this, tr("&Undo"));
    undoAct->setShortcut(QKeySequence::Undo);
    auto* redoAct = undo_->createRedoAction(this, tr("&Redo"));
    redoAct->setShortcut(QKeySequence::Redo);
    editMenu->addAction(undoAct);
    editMenu->addAction(redoAct);
    auto* solve = menuBar()->addMenu(tr("&Solve"));
    solve->addAction(runAct_);
    solve->addAction(cancelAct_);
    solve->addAction(resetAct);
    auto* tb = addToolBar(tr("Solve"));
    tb->setObjectName("solveToolBar");
    tb->addAction(openAct_);
    tb->addAction(runAct_);
    tb->addAction(cancelAct_);

    progress_ = new QLabel(tr("Ready"));
    statusBar()->addWidget(progress_, 1);

    connect(runner_, &SolverRunner::iterationFinished, this, &MainWindow::onIteration);
    connect(runner_, &SolverRunner::finished, this, &MainWindow::onFinished);
    connect(runner_, &SolverRunner::failed, this, &MainWindow::onFailed);

    setAcceptDrops(true);
    rebuildRecentMenu();
    QSettings settings;
    restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
    if (!settings.contains("mainWindow/geometry")) resize(1200, 720);
    updateActions();
    showSummary(nullptr);
}

void MainWindow::showObstacleEditor() {
    editTabs_->setCurrentWidget(obstacles_);
}

bool MainWindow::openScene(const QString& path) {
    if (!maybeDiscard()) return false;
    try {
        const Json doc = readSceneFile(path.toStdString());
        LoadedScenario ls = scenarioFromJson(doc);
        dropCurrentRun();
        scenario_ = std::move(ls.scenario);
        scenePath_ = path;
        lastError_.clear();
        chart_->clear();
        results_->clearResult();
        if (robot_) robot_->clearResult();
        result_.reset();
        setWindowTitle(tr("%1[*] - MaxLoad").arg(QFileInfo(path).fileName()));
        editor_->setDocument(doc);
        sweep_->setDocument(doc);
        if (robot_) robot_->setScenario(*scenario_); // the scene and its initial trajectory
        rememberRecent(path);
        undo_->clear();
        setWindowModified(false);
        QString warn;
        for (const auto& w : ls.warnings) warn += QString::fromStdString(w.text()) + "\n";
        progress_->setText(warn.isEmpty()
                               ? tr("Loaded %1").arg(QString::fromStdString(scenario_->name))
                               : tr("Loaded with warnings: %1").arg(warn.trimmed()));
        showSummary(nullptr);
        updateActions();
        return true;
    } catch (const ScenarioError& e) {
        lastError_ = QString::fromStdString(e.what());
        // keep the current scene; say what is wrong, field by field, in a window-modal box that
        // does not block (the app stays usable; a test can read and close it)
        showOpenError(path, lastError_);
        progress_->setText(tr("Cannot open %1: %2")
                               .arg(QFileInfo(path).fileName(), lastError_.section('\n', 0, 0)));
        return false;
    }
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
    try {
        scenario_ = scenarioFromJson(doc).scenario; // the editor validated it already
        sweep_->setDocument(doc);
        if (robot_) robot_->setScenario(*scenario_);
    } catch (const ScenarioError& e) {
        progress_->setText(QString::fromStdString(e.what()));
        return;
    }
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
    chart_->clear();
    runClock_.start();
    runner_->start(*scenario_);
    progress_->setText(tr("Solving..."));
    updateActions();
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
    results_->clearResult();
    if (robot_) robot_->clearResult();
    if (robot_ && scenario_) robot_->setScenario(*scenario_);
    result_.reset();
    showSummary(nullptr);
    progress_->setText(tr("Reset to the initial trajectory"));
    updateActions();
}

void MainWindow::onIteration(const IterationReport& it) {
    chart_->addIteration(it);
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
    if (scenario_) results_->showResult(*scenario_, r);
    if (scenario_ && robot_) robot_->setResult(*scenario_, r);
    progress_->setText(tr("%1: m_L = %2 kg after %3 LP solves (%4 s)")
                           .arg(QString::fromStdString(ilpStatusName(r.status)))
                           .arg(r.loadMass, 0, 'f', 4)
                           .arg(r.lpSolves)
                           .arg(r.solveSeconds, 0, 'f', 2));
    showSummary(&r);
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
    cancelAct_->setEnabled(running);
    exportCsvAct_->setEnabled(result_.has_value());
    exportJsonAct_->setEnabled(result_.has_value());
}

namespace {
/// The closed-loop verdict, green or red (checks/Tracking.h).
QString trackingParagraph(const Scenario& sc, const TrackingReport& t) {
    if (!t.ran) return {};
    QString clipped = MainWindow::tr("no torque clipped");
    if (t.saturatedJoint >= 0 && t.saturatedFraction > 0)
        clipped = MainWindow::tr("%1 clipped %2 % of the time")
                      .arg(QString::fromStdString(sc.model.joint(t.saturatedJoint).name))
                      .arg(100 * t.saturatedFraction, 0, 'f', 1);
    const QString how =
        !std::isfinite(t.maxDeviation)
            ? MainWindow::tr("the simulation diverged")
            : (t.executable ? MainWindow::tr("the tool within %1 mm of the plan")
                            : MainWindow::tr("the tool strays up to %1 mm from the plan"))
                      .arg(1e3 * t.maxDeviation, 0, 'g', 3) +
                  MainWindow::tr(", %1 mm from the goal at T").arg(1e3 * t.finalError, 0, 'g', 3);
    return MainWindow::tr("<p><b>Closed loop</b> (computed-torque PD, %1 rad/s, motors' full "
                          "windows)<br><span style='color:%2'><b>%3</b>: %4</span><br>%5</p>")
        .arg(t.naturalFrequency)
        .arg(t.executable ? "#1a7f37" : "#c62828")
        .arg(t.executable ? MainWindow::tr("executable") : MainWindow::tr("NOT executable"))
        .arg(how)
        .arg(clipped);
}
} // namespace

void MainWindow::showSummary(const IlpResult* r) {
    if (!scenario_) {
        summary_->setHtml(tr("<p>Open a scene file (<b>File &gt; Open</b>) to begin.</p>"));
        return;
    }
    const Scenario& sc = *scenario_;
    QString h = tr("<h3>%1</h3><p>m = %2 intervals, T = %3 s, transcription: %4, torque "
                   "reserve %5 %, LP form: %6</p>")
                    .arg(QString::fromStdString(sc.name).toHtmlEscaped())
                    .arg(sc.task.points)
                    .arg(sc.task.duration)
                    .arg(transcriptionName(sc.solver.transcription))
                    .arg(100 * sc.task.torqueReserve)
                    .arg(sc.solver.lp == LpForm::Sparse ? "sparse" : "condensed");
    if (r) {
        const auto& c = r->initialCapacity;
        h += tr("<p><b>Initial trajectory:</b> %1</p>")
                 .arg(c.feasible ? tr("capacity %1 kg (%2)")
                                       .arg(c.capacity, 0, 'f', 4)
                                       .arg(QString::fromStdString(c.message))
                                 : QString::fromStdString(c.message));
        h += tr("<p><b>Result:</b> %1, m_L = <b>%2 kg</b> (%3), %4 LP solves, %5 s</p>")
                 .arg(QString::fromStdString(ilpStatusName(r->status)))
                 .arg(r->loadMass, 0, 'f', 4)
                 .arg(resultSourceName(r->optimalSource))
                 .arg(r->lpSolves)
                 .arg(r->solveSeconds, 0, 'f', 2);
        h += tr("<p>%1</p>").arg(QString::fromStdString(r->message).toHtmlEscaped());
        h += trackingParagraph(sc, r->tracking);
        const QString simulations =
            r->checks.simulated
                ? tr("20x finer grid: %1<br>open-loop RK4 %2 (information)")
                      .arg(r->checks.maxTorqueViolationFine, 0, 'g', 3)
                      .arg(std::isfinite(r->checks.rk4TipError)
                               ? tr("tip drift %1 m").arg(r->checks.rk4TipError, 0, 'g', 3)
                               : tr("diverges"))
                : tr("finer grid, RK4 and closed loop: not run (cancelled)");
        h += tr("<p><b>Checks</b><br>%1 defect %2<br>torque windows (less the reserve) at the "
                "nodes: %3<br>torque reversals: %4<br>%5</p>")
                 .arg(transcriptionName(r->checks.transcription))
                 .arg(r->checks.defect, 0, 'e', 2)
                 .arg(r->checks.maxTorqueViolationNodes, 0, 'e', 2)
                 .arg(r->checks.torqueReversals)
                 .arg(simulations);
        if (!r->clearance.nodes.empty()) {
            const ClearanceReport& c = r->clearance;
            const ClearanceReport& c0 = r->initialClearance;
            const double dMin = sc.geometry.clearance;
            const bool ok = c.collidingNodes == 0 && c.closeNodes == 0;
            h += tr("<p><b>Clearance</b> (d_min = %1 m)<br><span style='color:%2'>result: "
                    "smallest %3 m (%4) at t = %5 s; %6 node(s) colliding, %7 closer than "
                    "d_min</span><br>between the nodes (%8x grid): %9 m<br>initial trajectory: "
                    "smallest %10 m, %11 node(s) colliding</p>")
                     .arg(dMin)
                     .arg(ok ? "#000" : "#b00")
                     .arg(c.minimum, 0, 'f', 4)
                     .arg(QString::fromStdString(c.minPair).toHtmlEscaped())
                     .arg(r->optimal.time(c.minNode), 0, 'g', 4)
                     .arg(c.collidingNodes)
                     .arg(c.closeNodes)
                     .arg(kFineGrid)
                     .arg(c.fineMinimum, 0, 'f', 4)
                     .arg(c0.minimum, 0, 'f', 4)
                     .arg(c0.collidingNodes);
        }
        if (!r->singularities.nearNodes.empty()) {
            const SingularityDirection d =
                singularityDirection(scenario_->model, r->optimal.q.col(r->singularities.minNode));
            h += tr("<p style='color:#b00'>Near a %5 singularity of J_a at %1 node(s); smallest "
                    "|det J_a| = %2 at t = %3 s, where %4.</p>")
                     .arg(r->singularities.nearNodes.size())
                     .arg(r->singularities.minAbsDet, 0, 'g', 3)
                     .arg(r->optimal.time(r->singularities.minNode), 0, 'g', 4)
                     .arg(QString::fromStdString(d.text))
                     .arg(QString::fromStdString(d.kind));
        }
    } else {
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
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export trajectory"), QString(), tr("CSV (*.csv)"));
    if (path.isEmpty()) return;
    std::ostringstream os;
    writeTrajectoryCsv(os, *scenario_, result_->optimal);
    saveText(path, os.str());
}

void MainWindow::exportJson() {
    if (!result_ || !scenario_) return;
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export summary"), QString(), tr("JSON (*.json)"));
    if (path.isEmpty()) return;
    saveText(path, jsonFileText(resultSummaryJson(*scenario_, *result_)));
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!maybeDiscard()) {
        e->ignore();
        return;
    }
    QSettings().setValue("mainWindow/geometry", saveGeometry());
    runner_->cancel();
    e->accept();
}

} // namespace maxload
