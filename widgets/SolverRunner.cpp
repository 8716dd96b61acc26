#include "SolverRunner.h"

#include "support/SceneError.h"

namespace maxload {

void StepGate::allowOne() {
    {
        std::lock_guard lock(mu_);
        ++permits_;
    }
    cv_.notify_all();
}

void StepGate::release() {
    {
        std::lock_guard lock(mu_);
        stepping_ = false;
    }
    cv_.notify_all();
}

void StepGate::pauseNext() {
    std::lock_guard lock(mu_);
    stepping_ = true;
    permits_ = 0;
}

void StepGate::wake() {
    { std::lock_guard lock(mu_); }
    cv_.notify_all();
}

bool StepGate::stepping() const {
    std::lock_guard lock(mu_);
    return stepping_;
}

bool StepGate::paused() const {
    std::lock_guard lock(mu_);
    return paused_;
}

SolverRunner::SolverRunner(QObject* parent) : QObject(parent) {
    // results cross threads as values through queued signals (Qt 6 needs no declaration)
    qRegisterMetaType<maxload::IterationReport>();
    qRegisterMetaType<maxload::IlpResult>();
}

SolverRunner::~SolverRunner() {
    pending_.reset();
    if (thread_) {
        cancel_->store(true);
        gate_->wake();
        thread_->wait(); // within one LP solve
        delete thread_;
    }
}

void SolverRunner::start(const Scenario& scenario) {
    if (thread_) { // restart: stop the current run, start the new one when it has returned
        pending_ = scenario;
        cancel_->store(true);
        gate_->wake();
        return;
    }
    launch(scenario);
}

void SolverRunner::cancel() {
    pending_.reset();
    if (cancel_) cancel_->store(true);
    if (gate_) gate_->wake();
}

void SolverRunner::step(const Scenario& scenario) {
    if (!thread_) {
        launch(scenario, true);
        return;
    }
    if (gate_->paused())
        gate_->allowOne();
    else
        gate_->pauseNext();
}

void SolverRunner::resume() {
    if (gate_) gate_->release();
}

void SolverRunner::launch(Scenario scenario, bool stepping) {
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    gate_ = std::make_shared<StepGate>(stepping);
    outcome_ = std::make_shared<Outcome>();
    auto flag = cancel_;
    auto gate = gate_;
    auto outcome = outcome_;
    scenario.solver.keepIterates = true; // for the iteration inspector
    thread_ = QThread::create([this, flag, gate, outcome, sc = std::move(scenario)]() {
        try {
            IlpSolver solver(sc);
            outcome->result = solver.solve(
                [this, flag, gate](const IterationReport& it) {
                    emit iterationFinished(it);
                    gate->pass(*flag, [this, &it] { emit paused(it.index); });
                },
                flag.get());
        } catch (const ScenarioError& e) {
            outcome->error = QString::fromStdString(e.what());
        } catch (const std::exception& e) {
            outcome->error = tr("the solve failed: %1").arg(QString::fromStdString(e.what()));
        }
    });
    connect(thread_, &QThread::finished, this, &SolverRunner::onThreadDone);
    thread_->start();
    emit started();
}

void SolverRunner::onThreadDone() {
    // The run's end is told only now, with its thread joined: a slot of finished() or failed()
    // that asks isRunning() learns the truth (a queued signal from the worker arrived while
    // the thread was still set, and the window kept Cancel enabled after a solve).
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
    const std::shared_ptr<Outcome> outcome = std::move(outcome_);
    if (pending_) { // a restart: the new run is going before the old one's end is told
        Scenario next = std::move(*pending_);
        pending_.reset();
        launch(std::move(next));
    }
    if (outcome->result)
        emit finished(*outcome->result);
    else
        emit failed(outcome->error);
}

} // namespace maxload
