#pragma once
// Runs the ILP on a worker thread and reports through Qt signals: the core's progress callback
// and atomic cancel flag, adapted. The GUI thread never waits on the solver: start() returns at
// once, results arrive as values (queued signals), and cancel() only sets the flag; a new
// start() while a run is going cancels it and queues the new one (Qt's Mandelbrot pattern).

#include "ilp/IlpSolver.h"
#include "model/Scenario.h"

#include <QObject>
#include <QThread>
#include <atomic>
#include <memory>
#include <optional>

namespace maxload {

class SolverRunner : public QObject {
    Q_OBJECT
public:
    explicit SolverRunner(QObject* parent = nullptr);
    ~SolverRunner() override; ///< cancels and joins: never leaves a thread behind

    bool isRunning() const { return thread_ != nullptr; }

public slots:
    void start(const maxload::Scenario& scenario);
    void cancel();

signals:
    void started();
    /// One LP solve done (the paper's Fig. 3 grows by accepted ones).
    void iterationFinished(const maxload::IterationReport& report);
    void finished(const maxload::IlpResult& result);
    /// The scenario could not be set up (unreachable points, singular path...).
    void failed(const QString& message);

private:
    void launch(Scenario scenario);
    void onThreadDone();

    QThread* thread_ = nullptr;
    std::shared_ptr<std::atomic<bool>> cancel_;
    std::optional<Scenario> pending_; ///< queued by start() while a run was cancelling
};

} // namespace maxload
