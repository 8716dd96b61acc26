#include "SolverRunner.h"

#include "scene/SceneError.h"

namespace maxload {

SolverRunner::SolverRunner(QObject* parent) : QObject(parent) {
    // results cross threads as values through queued signals (Qt 6 needs no declaration)
    qRegisterMetaType<maxload::IterationReport>();
    qRegisterMetaType<maxload::IlpResult>();
}

SolverRunner::~SolverRunner() {
    pending_.reset();
    if (thread_) {
        cancel_->store(true);
        thread_->wait(); // within one LP solve
        delete thread_;
    }
}

void SolverRunner::start(const Scenario& scenario) {
    if (thread_) { // restart: stop the current run, start the new one when it has returned
        pending_ = scenario;
        cancel_->store(true);
        return;
    }
    launch(scenario);
}

void SolverRunner::cancel() {
    pending_.reset();
    if (cancel_) cancel_->store(true);
}

void SolverRunner::launch(Scenario scenario) {
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    auto flag = cancel_;
    thread_ = QThread::create([this, flag, sc = std::move(scenario)]() {
        try {
            IlpSolver solver(sc);
            IlpResult r = solver.solve(
                [this](const IterationReport& it) { emit iterationFinished(it); }, flag.get());
            emit finished(r);
        } catch (const ScenarioError& e) {
            emit failed(QString::fromStdString(e.what()));
        } catch (const std::exception& e) {
            emit failed(QStringLiteral("the solve failed: ") + QString::fromStdString(e.what()));
        }
    });
    connect(thread_, &QThread::finished, this, &SolverRunner::onThreadDone);
    thread_->start();
    emit started();
}

void SolverRunner::onThreadDone() {
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
    if (pending_) {
        Scenario next = std::move(*pending_);
        pending_.reset();
        launch(std::move(next));
    }
}

} // namespace maxload
