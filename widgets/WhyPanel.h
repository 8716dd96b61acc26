#pragma once
// "Why this load": what the optimum says about itself (issue: "what would a bigger shoulder
// motor buy me?"). The optimality verdict (ilp/Optimality.h); a bar per parameter with the
// load change its +1 % would buy to first order (sensitivity/Sensitivity.h, from the multipliers of
// the certified optimum); clicking a bar re-solves the scene with that change in the
// background, warm from the optimum (sensitivity/WhatIf.h), and shows the new objective beside the
// prediction. The sensitivities are computed in the background too, after each result; the GUI
// thread never waits on either.

#include "ilp/IlpSolver.h"
#include "sensitivity/Sensitivity.h"
#include "sensitivity/WhatIf.h"

#include <QWidget>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>

class QBarSet;
class QChartView;
class QLabel;
class QTableWidget;
class QThread;

namespace maxload {

class WhyPanel : public QWidget {
    Q_OBJECT
public:
    explicit WhyPanel(QWidget* parent = nullptr);
    ~WhyPanel() override; ///< cancels and joins its background work

    /// A new result of the scene `doc` (expanded, as the editor holds it) and its scenario:
    /// shows the verdict and starts the sensitivities (a certified result only).
    void setResult(const Json& doc, const Scenario& sc, const IlpResult& r);
    void clear();

    /// Parameters with a bar (for tests), and the what-if of the `index`-th of them (from the
    /// top, as the table lists them) as a click on its bar runs it.
    int barCount() const;
    void runWhatIf(int index);
    /// A background computation going (the sensitivities or a what-if).
    bool busy() const { return thread_ != nullptr; }
    QTableWidget* table() const { return table_; }

signals:
    void sensitivitiesShown(int count);
    /// A what-if finished: its row in the table has the load.
    void whatIfShown(int index, double objective);

private:
    void showSensitivities(const SensitivityReport& s);
    void showWhatIf(int index, const WhatIfOutcome& w);
    /// `work` on a thread of its own with a fresh cancel flag; the previous work is cancelled,
    /// not waited for (its thread deletes itself when it ends).
    void startWork(std::function<void(std::shared_ptr<std::atomic<bool>>)> work);
    void stopWork(); ///< cancels the work going; the GUI thread does not wait for it

    QLabel* verdict_;
    QChartView* chart_;
    QTableWidget* table_;
    QLabel* note_;
    QBarSet *bars_ = nullptr, *resolved_ = nullptr; ///< bottom-up: the last parameter first
    struct Run; ///< the result the panel explains: document, scenario, result, sensitivities
    std::shared_ptr<Run> run_;
    QThread* thread_ = nullptr;     ///< the work whose result the panel waits for
    std::vector<QThread*> threads_; ///< every thread not yet finished (cancelled ones too)
    std::shared_ptr<std::atomic<bool>> cancel_;
    std::vector<int> barItem_; ///< per bar: its index in the sensitivities
    int pendingItem_ = -1;     ///< the row of the what-if going (-1: none)
};

} // namespace maxload
