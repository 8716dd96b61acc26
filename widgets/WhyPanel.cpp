#include "WhyPanel.h"

#include "report/ResultReport.h"

#include <QBarCategoryAxis>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QHorizontalBarSeries>
#include <QLabel>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace maxload {

struct WhyPanel::Run {
    SceneDocument sd;
    Scenario sc;
    IlpResult result;
    std::optional<SensitivityReport> sens;
};

namespace {
enum Column { Parameter, Value, Prediction, WhatIf, Lps, Columns };
}

WhyPanel::WhyPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    verdict_ = new QLabel(this);
    verdict_->setWordWrap(true);
    verdict_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(verdict_);
    chart_ = new QChartView(new QChart, this);
    chart_->setRenderHint(QPainter::Antialiasing);
    chart_->setMinimumHeight(220);
    layout->addWidget(chart_, 3);
    table_ = new QTableWidget(0, Columns, this);
    table_->setHorizontalHeaderLabels({tr("parameter"), tr("value"), tr("+1 %: predicted"),
                                       tr("+1 %: re-solved"), tr("LPs (warm)")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    layout->addWidget(table_, 2);
    note_ = new QLabel(this);
    note_->setWordWrap(true);
    layout->addWidget(note_);
    connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
        for (int b = 0; b < int(barItem_.size()); ++b)
            if (barItem_[size_t(b)] == row) runWhatIf(b);
    });
    clear();
}

WhyPanel::~WhyPanel() {
    // the only wait: its work posts to this panel, which must outlive it (a cancelled solve
    // returns within one LP, the sensitivities within one parameter)
    stopWork();
    for (QThread* t : threads_) {
        t->wait();
        delete t;
    }
}

void WhyPanel::stopWork() {
    if (cancel_) cancel_->store(true); // the work going ends early and posts nothing
    thread_ = nullptr;                 // (it deletes itself when done: startWork)
}

void WhyPanel::startWork(std::function<void(std::shared_ptr<std::atomic<bool>>)> work) {
    stopWork();
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    auto* t = QThread::create([work = std::move(work), cancel = cancel_] { work(cancel); });
    threads_.push_back(t);
    connect(t, &QThread::finished, this, [this, t] {
        threads_.erase(std::remove(threads_.begin(), threads_.end(), t), threads_.end());
        if (thread_ == t) thread_ = nullptr;
        t->deleteLater();
    });
    thread_ = t;
    t->start();
}

void WhyPanel::clear() {
    stopWork();
    run_.reset();
    verdict_->setText(tr("Solve the scene: the optimum's certificate and what each parameter "
                         "would buy appear here."));
    chart_->chart()->removeAllSeries();
    for (auto* a : chart_->chart()->axes()) chart_->chart()->removeAxis(a);
    chart_->chart()->setTitle(QString());
    bars_ = resolved_ = nullptr;
    pendingItem_ = -1;
    barItem_.clear();
    table_->setRowCount(0);
    note_->clear();
}

int WhyPanel::barCount() const {
    return int(barItem_.size());
}

void WhyPanel::setResult(const Json& doc, const Scenario& sc, const IlpResult& r) {
    clear();
    const OptimalityReport& o = r.optimality;
    if (!o.computed) {
        verdict_->setText(tr("The result is no converged optimum: nothing to explain."));
        return;
    }
    verdict_->setText((o.certified
                           ? tr("Local optimum certified: KKT residual %1 (tolerance %2).")
                           : tr("Not certified: KKT residual %1 (tolerance %2); the ILP's last LP "
                                "still wanted to move. Set Solver > refine to \"ipopt\" for a "
                                "certified optimum and its sensitivities."))
                          .arg(o.kkt.residual(), 0, 'g', 3)
                          .arg(o.tolerance, 0, 'g', 3));
    if (!o.certified) return;
    auto run = std::make_shared<Run>();
    run->sd.doc = doc;
    run->sc = sc;
    run->result = r;
    run_ = run;
    note_->setText(tr("Computing the sensitivities..."));
    startWork([this, run](std::shared_ptr<std::atomic<bool>> cancel) {
        SensitivityReport s = sensitivities(run->sd, run->sc, run->result, cancel.get());
        QMetaObject::invokeMethod(
            this,
            [this, run, cancel, s = std::move(s)] {
                if (cancel->load() || run_ != run) return; // cancelled, or a newer result
                run->sens = s;
                showSensitivities(s);
            },
            Qt::QueuedConnection);
    });
}

void WhyPanel::showSensitivities(const SensitivityReport& s) {
    note_->clear();
    if (!s.computed) {
        note_->setText(tr("No sensitivities: %1").arg(QString::fromStdString(s.why)));
        return;
    }
    auto* chart = chart_->chart();
    chart->setTitle(tr("What +1 % of each parameter buys [kg]"));
    bars_ = new QBarSet(tr("predicted (first order)"));
    resolved_ = new QBarSet(tr("re-solved (click a bar)"));
    auto* series = new QHorizontalBarSeries;
    QStringList names;
    table_->setRowCount(int(s.items.size()));
    for (int k = 0; k < int(s.items.size()); ++k) {
        const Sensitivity& x = s.items[size_t(k)];
        auto cell = [&](int col, const QString& text) {
            table_->setItem(k, col, new QTableWidgetItem(text));
        };
        cell(Parameter, QString::fromStdString(x.label));
        cell(Value, QString::number(x.value, 'g', 6) + " " + QString::fromStdString(x.unit));
        cell(Prediction,
             x.degenerate ? tr("degenerate") : QString::asprintf("%+.4g kg", x.perPercent()));
        if (x.degenerate || x.value == 0.0) continue; // no bar: nothing to buy per percent
        barItem_.push_back(k);
        // (the chart's categories run bottom-up: the first parameter on top, as in the table)
        bars_->insert(0, x.perPercent());
        resolved_->insert(0, 0.0);
        names.prepend(QString::fromStdString(x.label));
    }
    series->append(bars_);
    series->append(resolved_);
    chart->addSeries(series);
    auto* y = new QBarCategoryAxis;
    y->append(names);
    chart->addAxis(y, Qt::AlignLeft);
    series->attachAxis(y);
    auto* x = new QValueAxis;
    x->setTitleText(tr("d objective for +1 % [kg]"));
    chart->addAxis(x, Qt::AlignBottom);
    series->attachAxis(x);
    x->applyNiceNumbers();
    for (QBarSet* set : {bars_, resolved_})
        connect(set, &QBarSet::clicked, this, [this](int i) { runWhatIf(barCount() - 1 - i); });
    chart->legend()->setVisible(true);
    chart->legend()->setAlignment(Qt::AlignBottom);
    note_->setText(tr("Click a bar (or double-click a row) to re-solve with that +1 %, warm "
                      "from this optimum."));
    emit sensitivitiesShown(barCount());
}

void WhyPanel::runWhatIf(int index) {
    if (!run_ || !run_->sens || index < 0 || index >= barCount()) return;
    const int item = barItem_[size_t(index)];
    const Sensitivity& x = run_->sens->items[size_t(item)];
    const std::vector<std::pair<std::string, std::string>> change{
        {x.parameter, QString::number(x.value * 1.01, 'g', 17).toStdString()}};
    if (pendingItem_ >= 0 && busy()) // the what-if going is cancelled for this one
        table_->setItem(pendingItem_, WhatIf, new QTableWidgetItem(tr("cancelled")));
    pendingItem_ = item;
    table_->setItem(item, WhatIf, new QTableWidgetItem(tr("solving...")));
    note_->setText(tr("Re-solving with %1 = %2...")
                       .arg(QString::fromStdString(x.parameter))
                       .arg(x.value * 1.01, 0, 'g', 6));
    auto run = run_;
    startWork([this, run, change, index](std::shared_ptr<std::atomic<bool>> cancel) {
        WhatIfOutcome w =
            whatIf(run->sd, run->sc, run->result, *run->sens, change, {}, cancel.get());
        QMetaObject::invokeMethod(
            this,
            [this, run, cancel, index, w = std::move(w)] {
                if (!cancel->load() && run_ == run) showWhatIf(index, w);
            },
            Qt::QueuedConnection);
    });
}

void WhyPanel::showWhatIf(int index, const WhatIfOutcome& w) {
    const int item = barItem_[size_t(index)];
    pendingItem_ = -1;
    const IlpResult& r = w.result;
    const double base = run_->result.optimality.objective;
    const bool ok = r.status == IlpStatus::Converged && r.optimality.computed;
    table_->setItem(
        item, WhatIf,
        new QTableWidgetItem(ok ? QString::asprintf("%+.4g kg (m_L %.6f kg)",
                                                    r.optimality.objective - base, r.loadMass)
                                : QString::fromStdString(ilpStatusName(r.status))));
    table_->setItem(item, Lps, new QTableWidgetItem(QString::number(r.lpSolves)));
    if (ok && resolved_) resolved_->replace(barCount() - 1 - index, r.optimality.objective - base);
    note_->setText(
        ok ? tr("Predicted %1 kg, re-solved %2 kg (%3 LPs, %4 s).")
                 .arg(w.predicted - base, 0, 'g', 4)
                 .arg(r.optimality.objective - base, 0, 'g', 4)
                 .arg(r.lpSolves)
                 .arg(w.seconds, 0, 'f', 2)
           : tr("The re-solve did not converge: %1").arg(QString::fromStdString(r.message)));
    emit whatIfShown(index, ok ? r.optimality.objective : std::nan(""));
}

} // namespace maxload
