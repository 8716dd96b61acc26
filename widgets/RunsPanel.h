#pragma once
// The Runs tab: every solve since the app started, kept with its scene (time, what changed in
// the scene against the run before, m_L, verdicts, seconds). Two selected runs are compared
// side by side (m_L, executable, largest deviation, the limiting joint, LPs, time) and the
// other one's trajectory is drawn beside the result on every chart; a run's scene can be put
// back (one undoable edit).

#include "ilp/IlpSolver.h"
#include "scene/SceneLoader.h"

#include <QDateTime>
#include <QWidget>
#include <vector>

class QLabel;
class QPushButton;
class QTableWidget;

namespace maxload {

struct KeptRun {
    int number = 0; ///< 1, 2, ... in the order solved
    QDateTime when;
    Json document;     ///< the scene as solved
    Scenario scenario; ///< of `document`
    IlpResult result;  ///< its iterations' candidates dropped (memory)
    QString change;    ///< against the run before, in words
    QString scenePath; ///< the file it was solved from (empty: an unsaved scene)
};

class RunsPanel : public QWidget {
    Q_OBJECT
public:
    explicit RunsPanel(QWidget* parent = nullptr);
    /// Keeps a finished solve of `document`.
    void addRun(const Json& document, const Scenario& sc, const IlpResult& r,
                const QString& scenePath = QString());
    int runCount() const { return int(runs_.size()); }
    const KeptRun& run(int k) const { return runs_[size_t(k)]; }
    /// Selects runs a and b (indices) and compares them.
    void compare(int a, int b);
    QTableWidget* list() const { return list_; }
    QTableWidget* comparison() const { return table_; }
    /// The comparison's rows, by name (for tests).
    static QStringList comparedQuantities();

signals:
    /// Runs a < b selected: show b, with a beside it; (-1, -1): the comparison ended.
    void compared(int a, int b);
    /// Put run k's scene back.
    void restoreRequested(int k);

private:
    void selectionChanged();
    void fillComparison(int a, int b);
    std::vector<KeptRun> runs_;
    QTableWidget* list_;
    QTableWidget* table_;
    QPushButton* restore_;
    bool comparing_ = false; ///< two runs are selected (compared(a, b) was sent)
};

} // namespace maxload
