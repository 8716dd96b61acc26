#pragma once
// Runs the ILP on a worker thread and reports through Qt signals: the core's progress callback
// and atomic cancel flag, adapted. The GUI thread never waits on the solver: start() returns at
// once, results arrive as values (queued signals), and cancel() only sets the flag; a new
// start() while a run is going cancels it and queues the new one (Qt's Mandelbrot pattern).
// Stepping (a teacher's Solve > Step): the worker pauses after each LP solve until step() lets
// one more run or resume() lets the rest; the waiting is the worker's, never the GUI's.

#include "ilp/IlpSolver.h"
#include "model/Scenario.h"

#include <QObject>
#include <QThread>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

namespace maxload {

/// Where a stepping run waits between LP solves: the worker blocks in pass(), the GUI posts
/// permits (allowOne) or lets the run go on (release); a cancel wakes it.
class StepGate {
public:
    explicit StepGate(bool stepping) : stepping_(stepping) {}
    /// Worker side, after each LP solve: returns when a permit is there, stepping is off or
    /// the run is cancelled. Tells `onPause` before it waits.
    template <class OnPause> void pass(const std::atomic<bool>& cancel, OnPause onPause) {
        std::unique_lock lock(mu_);
        if (!stepping_ || cancel.load()) return;
        if (permits_ == 0) {
            paused_ = true;
            lock.unlock();
            onPause();
            lock.lock();
            cv_.wait(lock, [&] { return permits_ > 0 || !stepping_ || cancel.load(); });
            paused_ = false;
        }
        if (permits_ > 0) --permits_;
    }
    void allowOne();
    void release();   ///< stepping off: the run goes on to its end
    void pauseNext(); ///< stepping on: pause after the LP solve under way
    void wake();      ///< after a cancel (under the lock, so a worker about to wait sees it)
    bool paused() const;
    bool stepping() const;

private:
    mutable std::mutex mu_;
    std::condition_variable cv_;
    bool stepping_ = false, paused_ = false;
    int permits_ = 0;
};

class SolverRunner : public QObject {
    Q_OBJECT
public:
    explicit SolverRunner(QObject* parent = nullptr);
    ~SolverRunner() override; ///< cancels and joins: never leaves a thread behind

    bool isRunning() const { return thread_ != nullptr; }
    /// A stepping run waiting for step() or resume().
    bool isPaused() const { return gate_ && gate_->paused(); }
    /// A run going in steps: paused, or solving the LP that Step let through.
    bool isStepping() const { return thread_ && gate_ && gate_->stepping(); }

public slots:
    void start(const maxload::Scenario& scenario);
    void cancel();
    /// One more LP solve, then pause: starts a stepping run of `scenario` if none is going,
    /// lets a paused one take its next LP, pauses a running one after its current LP.
    void step(const maxload::Scenario& scenario);
    /// A stepping run goes on to its end.
    void resume();

signals:
    void started();
    /// One LP solve done (the paper's Fig. 3 grows by accepted ones).
    void iterationFinished(const maxload::IterationReport& report);
    /// A stepping run waits after its LP solve number `lpSolves`.
    void paused(int lpSolves);
    /// The run ended (converged or not, cancelled): emitted on the runner's thread once the
    /// worker has returned, so isRunning() is false in its slots (unless a restart is going).
    void finished(const maxload::IlpResult& result);
    /// The scenario could not be set up (unreachable points, singular path...); emitted as
    /// finished() is.
    void failed(const QString& message);

private:
    void launch(Scenario scenario, bool stepping = false);
    void onThreadDone();

    /// What the worker returned, handed over when its thread has ended.
    struct Outcome {
        std::optional<IlpResult> result;
        QString error;
    };

    QThread* thread_ = nullptr;
    std::shared_ptr<Outcome> outcome_; ///< of the run going
    std::shared_ptr<std::atomic<bool>> cancel_;
    std::shared_ptr<StepGate> gate_;  ///< of the run going
    std::optional<Scenario> pending_; ///< queued by start() while a run was cancelling
};

} // namespace maxload
