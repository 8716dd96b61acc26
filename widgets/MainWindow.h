#pragma once
// The main window: open a scene, run the ILP on a worker thread, watch m_L grow, read the
// result and its checks. (The scene editors, the result charts and the 3D view build on this.)

#include "SolverRunner.h"
#include "model/Scenario.h"
#include "report/ResultReport.h"

#include "scene/SceneLoader.h"
#include "urdf/UrdfImporter.h"

#include <QByteArray>
#include <QElapsedTimer>
#include <QFont>
#include <QMainWindow>
#include <QUndoStack>
#include <optional>

class QAction;
class QLabel;
class QSplitter;
class QTextBrowser;

namespace maxload {

class LoadHistoryChart;
class SceneEditor;
class AnimationExport;
class PresentationView;
class RunsPanel;
class RobotView;
class JointTable;
class MotorEditor;
class TaskEditor;
class RedundancyEditor;
class LinksEditor;
class BaseEditor;
class ResultCharts;
class SweepPanel;
class ObstacleTable;

/// What the window shows and asks, set by whoever builds it: the app from its command line,
/// a test through the API. (Asking whether to restart a running solve after an edit is the
/// user's own choice, the QSettings key solver/restartOnEdit: ask, always or never.)
struct MainWindowOptions {
    /// The Qt 3D robot view. It needs OpenGL (a display, or Xvfb with Mesa): the app's
    /// --no-3d turns it off, e.g. over a remote X connection without GLX.
    bool robotView = true;
    /// Ask before unsaved changes are discarded (opening a scene, closing the window).
    bool confirmDiscard = true;
};

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr) : MainWindow(MainWindowOptions{}, parent) {}
    explicit MainWindow(const MainWindowOptions& options, QWidget* parent = nullptr);

    /// Load a scene; on error show it and keep the current scene. Returns success.
    bool openScene(const QString& path);
    const std::optional<Scenario>& scenario() const { return scenario_; }
    LoadHistoryChart* loadChart() const { return chart_; }
    ResultCharts* resultCharts() const { return results_; }
    SceneEditor* sceneEditor() const { return editor_; }
    RobotView* robotView() const { return robot_; }
    JointTable* jointTable() const { return joints_; }
    SweepPanel* sweepPanel() const { return sweep_; }
    ObstacleTable* obstacleTable() const { return obstacles_; }
    /// Bring the Obstacles editor to the front of the Scenario dock.
    void showObstacleEditor();
    void showMotorEditor();
    void showTaskEditor();
    void showRedundancyEditor();
    void showLinksEditor();
    void showBaseEditor();
    MotorEditor* motorEditor() const { return motors_; }
    TaskEditor* taskEditor() const { return task_; }
    RedundancyEditor* redundancyEditor() const { return redundancy_; }
    LinksEditor* linksEditor() const { return links_; }
    BaseEditor* baseEditor() const { return base_; }
    /// The scenes compiled into the app (resources/maxload.qrc), as resource paths.
    static QStringList exampleScenes();
    /// Opens a compiled-in example (a path of exampleScenes()); it has no file until saved.
    bool openExample(const QString& resource);
    QUndoStack* undoStack() const { return undo_; }
    /// Write the scene document (QSaveFile). Returns success.
    bool saveSceneAs(const QString& path);
    /// File > Import URDF: the URDF's robot as a new scene (scene/UrdfScene.h, with a starter
    /// task), unsaved and without a file (Save asks where); on error the current scene is kept
    /// and the error shown; `collisionBodies`: its <collision> shapes as link bodies. Returns
    /// success.
    bool importUrdf(const QString& path, const UrdfImportOptions& options,
                    bool collisionBodies = false);
    /// What File > Export trajectory writes: the nodes as CSV, or samples at `rate` Hz for a
    /// controller, as CSV or as a ROS JointTrajectory YAML (report/Export.h). Returns success.
    enum class TrajectoryFormat { NodesCsv, ControllerCsv, JointTrajectory };
    bool exportTrajectory(const QString& path, TrajectoryFormat format, double rate);
    const std::optional<IlpResult>& lastResult() const { return result_; }
    SolverRunner* runner() const { return runner_; }
    QString lastError() const { return lastError_; }
    /// The summary panel as plain text (what it shows: the preview before a solve).
    QString summaryText() const;
    /// File > Open example: one action per compiled-in scene.
    QList<QAction*> exampleActions() const;
    /// View > Present (F11): full screen, the 3D view and one chart large (PresentationView),
    /// the summary (the step explanation) in large type; off: the layout as it was.
    void setPresenting(bool on);
    bool isPresenting() const { return presenting_; }
    PresentationView* presentation() const { return present_; }
    RunsPanel* runsPanel() const { return runs_; }
    /// File > Export animation: the 3D animation as PNG frames (and a video with ffmpeg) in
    /// `folder` at `fps`; the running export (null, its error shown, if it cannot start; and
    /// without a 3D view). Its end is said in the status line.
    AnimationExport* exportAnimation(const QString& folder, double fps);
    /// Fonts and lines in presentation mode against the normal ones.
    static constexpr double kPresentScale = 1.6;

public slots:
    void run();
    /// Solve > Step: one LP solve of the ILP, then pause (Run goes on to the end).
    void step();
    void cancelRun();
    /// Back to the initial trajectory: cancel a run and clear its results.
    void resetToInitial();

    QStringList recentFiles() const;

protected:
    void closeEvent(QCloseEvent* e) override;
    void dragEnterEvent(QDragEnterEvent* e) override;
    void dropEvent(QDropEvent* e) override;

private:
    // the window's parts, as the constructor builds them
    void createResultViews();
    void createEditorDock();
    void createActions();
    void createMenusAndToolBar();
    void showOpenError(const QString& path, const QString& error);
    void showDocument(const SceneDocument& sd, const QString& path, const QString& title);
    void refuseScene(const QString& path, const QString& error);
    void fitFirstStart();
    void sizeCentralAtFirstStart();
    static QString exampleTitle(const QString& resource);
    void showShortcuts();
    void showAbout();
    void openDialog();
    void onIteration(const IterationReport& it);
    /// The iteration inspector: LP `lp`'s candidate (0: the initial trajectory) drawn beside
    /// the result on the result charts.
    void inspectIteration(int lp);
    /// Paused after a Step: the summary says what that LP did (iterationExplanation).
    void showStepExplanation();
    void onPaused(int lpSolves);
    void onFinished(const IlpResult& r);
    void onFailed(const QString& message);
    void updateActions();
    void rememberRecent(const QString& path);
    void rebuildRecentMenu();
    QMenu* recentMenu_ = nullptr;
    QMenu* examplesMenu_ = nullptr;
    void showSummary(const ResultReport* report);
    void showSummaryHelp(const QUrl& link);
    QStringList summaryHelp_; ///< the explanations the summary links to (help:K)

    bool askToRestart();

    MainWindowOptions options_;
    std::optional<Scenario> scenario_;
    QString scenePath_, lastError_;
    SolverRunner* runner_;
    LoadHistoryChart* chart_;
    ResultCharts* results_;
    QSplitter* column_ = nullptr;         ///< the 3D view over the summary
    QSplitter* central_ = nullptr;        ///< that column beside the result tabs
    PresentationView* present_ = nullptr; ///< in the result tabs' place while presenting
    QAction* presentAct_ = nullptr;
    QAction* exportAnimationAct_ = nullptr;
    RunsPanel* runs_ = nullptr;
    void compareRuns(int a, int b);
    void restoreRun(int k);
    bool presenting_ = false;
    /// what presentation mode changed, to put back
    struct BeforePresenting {
        QByteArray geometry, state, central, column;
        QFont summaryFont, infoFont;
        bool maximized = false;
    } beforePresenting_;
    std::optional<IlpResult> result_;
    std::optional<Scenario> resultScenario_; ///< the scenario result_ was solved with
    std::optional<ResultReport> report_;     ///< of result_ (report/ResultReport.h)
    SceneEditor* editor_;
    JointTable* joints_;
    RobotView* robot_ = nullptr; ///< null with MainWindowOptions::robotView off
    SweepPanel* sweep_ = nullptr;
    class WhyPanel* why_ = nullptr;
    ObstacleTable* obstacles_ = nullptr;
    MotorEditor* motors_ = nullptr;
    TaskEditor* task_ = nullptr;
    RedundancyEditor* redundancy_ = nullptr;
    LinksEditor* links_ = nullptr;
    BaseEditor* base_ = nullptr;
    class QTabWidget* editTabs_ = nullptr;
    QUndoStack* undo_;
    void onDocumentEdited(const Json& doc);
    bool maybeDiscard();
    QTextBrowser* summary_;
    /// this run's last two LP reports, for the step explanation
    std::optional<IterationReport> lastIteration_, previousIteration_;
    std::vector<IterationReport> runIterations_; ///< this run's, with their candidates
    QLabel* progress_;
    QAction *openAct_, *runAct_, *stepAct_, *cancelAct_, *exportCsvAct_, *exportJsonAct_;
    QAction* importUrdfAct_ = nullptr;
    QAction *saveAct_, *saveAsAct_, *resetAct_, *quitAct_;
    void exportCsv();
    void exportJson();
    void exportAnimationDialog();
    void importUrdfFromDialog();
    bool saveText(const QString& path, const std::string& text);
    QElapsedTimer runClock_;
    /// Runs cancelled by opening another scene or a reset: their result (or failure) still
    /// arrives and is dropped, as it belongs to what is no longer shown.
    int staleRuns_ = 0;
    void dropCurrentRun();
};

} // namespace maxload
