#include "RunsPanel.h"

#include "checks/Utilization.h"
#include "scene/SceneDiff.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelection>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

namespace maxload {

namespace {
QString verdictOf(const IlpResult& r) {
    QStringList v;
    v << QString::fromStdString(ilpStatusName(r.status));
    if (r.tracking.ran)
        v << (r.tracking.executable ? RunsPanel::tr("executable")
                                    : RunsPanel::tr("NOT executable"));
    if (r.optimality.computed)
        v << (r.optimality.certified ? RunsPanel::tr("certified") : RunsPanel::tr("not certified"));
    return v.join(", ");
}

/// The actuator longest at the plan's limit, and for how long ("theta1, 0.94 s at its limit").
QString limitingJoint(const Scenario& sc, const IlpResult& r) {
    if (r.optimal.tau.cols() == 0) return RunsPanel::tr("-");
    const ActuatorUtilization* longest = nullptr;
    for (const ActuatorUtilization& a : utilization(sc, r.optimal).actuators)
        if (a.limited && (!longest || a.secondsAtLimit > longest->secondsAtLimit)) longest = &a;
    if (!longest || longest->secondsAtLimit <= 0) return RunsPanel::tr("none at its limit");
    return RunsPanel::tr("%1, %2 s at its limit")
        .arg(QString::fromStdString(longest->name))
        .arg(longest->secondsAtLimit, 0, 'f', 3);
}

QTableWidgetItem* cell(const QString& text) {
    auto* item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
    return item;
}
} // namespace

QStringList RunsPanel::comparedQuantities() {
    return {tr("m_L [kg]"),       tr("executable"), tr("largest deviation [mm]"),
            tr("limiting joint"), tr("LP solves"),  tr("solve time [s]"),
            tr("scene change")};
}

RunsPanel::RunsPanel(QWidget* parent)
    : QWidget(parent), list_(new QTableWidget(0, 6)), table_(new QTableWidget(0, 3)),
      restore_(new QPushButton(tr("Restore its scene"))) {
    list_->setObjectName("runList");
    list_->setHorizontalHeaderLabels({tr("run"), tr("time"), tr("change against the run before"),
                                      tr("m_L [kg]"), tr("verdicts"), tr("seconds")});
    list_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    list_->horizontalHeader()->setSectionResizeMode(2, QHeaderView::Stretch);
    list_->verticalHeader()->hide();
    list_->setSelectionBehavior(QAbstractItemView::SelectRows);
    list_->setSelectionMode(QAbstractItemView::MultiSelection);
    table_->setObjectName("runComparison");
    table_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    auto* hint = new QLabel;
    hint->setWordWrap(true);
    hint->setText(tr("Every solve is kept here. Select two runs to compare them: their "
                     "figures side by side, and the other run's trajectory drawn beside the "
                     "result on every chart."));
    restore_->setEnabled(false);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(hint, 1);
    buttons->addWidget(restore_);
    auto* split = new QSplitter(Qt::Vertical);
    split->addWidget(list_);
    split->addWidget(table_);
    auto* lay = new QVBoxLayout(this);
    lay->addLayout(buttons);
    lay->addWidget(split, 1);
    connect(list_, &QTableWidget::itemSelectionChanged, this, &RunsPanel::selectionChanged);
    connect(restore_, &QPushButton::clicked, this, [this] {
        const auto rows = list_->selectionModel()->selectedRows();
        if (rows.size() == 1) emit restoreRequested(rows.front().row());
    });
}

void RunsPanel::addRun(const Json& document, const Scenario& sc, const IlpResult& r,
                       const QString& scenePath) {
    KeptRun run{
        int(runs_.size()) + 1, QDateTime::currentDateTime(), document, sc, r, {}, scenePath};
    for (IterationReport& it : run.result.iterations) it.candidate.reset();
    if (runs_.empty()) {
        run.change = tr("the first run");
    } else {
        const std::vector<std::string> changes = sceneChanges(runs_.back().document, document);
        QStringList words;
        for (const std::string& c : changes) words << QString::fromStdString(c);
        run.change = words.isEmpty() ? tr("the same scene") : words.join("; ");
    }
    runs_.push_back(std::move(run));
    const KeptRun& k = runs_.back();
    const int row = list_->rowCount();
    list_->insertRow(row);
    list_->setItem(row, 0, cell(QString::number(k.number)));
    list_->setItem(row, 1, cell(k.when.toString("HH:mm:ss")));
    list_->setItem(row, 2, cell(k.change));
    list_->item(row, 2)->setToolTip(k.change);
    list_->setItem(row, 3, cell(QString::number(k.result.loadMass, 'f', 6)));
    list_->setItem(row, 4, cell(verdictOf(k.result)));
    list_->setItem(row, 5, cell(QString::number(k.result.solveSeconds, 'f', 3)));
}

void RunsPanel::compare(int a, int b) {
    // (one selection change, not three)
    QItemSelection both;
    for (int row : {a, b})
        both.select(list_->model()->index(row, 0),
                    list_->model()->index(row, list_->columnCount() - 1));
    list_->selectionModel()->select(both, QItemSelectionModel::ClearAndSelect);
}

void RunsPanel::selectionChanged() {
    const auto rows = list_->selectionModel()->selectedRows();
    restore_->setEnabled(rows.size() == 1);
    if (rows.size() != 2) {
        table_->setRowCount(0);
        if (comparing_) emit compared(-1, -1); // (only a comparison that ends redraws)
        comparing_ = false;
        return;
    }
    comparing_ = true;
    const int a = std::min(rows[0].row(), rows[1].row()),
              b = std::max(rows[0].row(), rows[1].row());
    fillComparison(a, b);
    emit compared(a, b);
}

void RunsPanel::fillComparison(int a, int b) {
    const KeptRun &A = runs_[size_t(a)], &B = runs_[size_t(b)];
    const QStringList names = comparedQuantities();
    table_->clear();
    table_->setRowCount(names.size());
    table_->setColumnCount(3);
    table_->setHorizontalHeaderLabels(
        {tr("run %1").arg(A.number), tr("run %1").arg(B.number), tr("difference")});
    table_->setVerticalHeaderLabels(names);
    auto deviation = [](const KeptRun& k) {
        return k.result.tracking.ran
                   ? QString::number(1000 * k.result.tracking.maxDeviation, 'f', 3)
                   : tr("not simulated");
    };
    auto executable = [](const KeptRun& k) {
        return !k.result.tracking.ran         ? tr("not simulated")
               : k.result.tracking.executable ? tr("yes")
                                              : tr("no");
    };
    const double dm = B.result.loadMass - A.result.loadMass;
    const QString rows[][3] = {
        {QString::number(A.result.loadMass, 'f', 6), QString::number(B.result.loadMass, 'f', 6),
         QString("%1%2 (%3 %)")
             .arg(dm >= 0 ? "+" : "")
             .arg(dm, 0, 'f', 6)
             .arg(A.result.loadMass > 0 ? 100 * dm / A.result.loadMass : 0.0, 0, 'f', 2)},
        {executable(A), executable(B), QString()},
        {deviation(A), deviation(B),
         A.result.tracking.ran && B.result.tracking.ran
             ? QString::number(
                   1000 * (B.result.tracking.maxDeviation - A.result.tracking.maxDeviation), 'f', 3)
             : QString()},
        {limitingJoint(A.scenario, A.result), limitingJoint(B.scenario, B.result), QString()},
        {QString::number(A.result.lpSolves), QString::number(B.result.lpSolves),
         QString("%1%2")
             .arg(B.result.lpSolves >= A.result.lpSolves ? "+" : "")
             .arg(B.result.lpSolves - A.result.lpSolves)},
        {QString::number(A.result.solveSeconds, 'f', 3),
         QString::number(B.result.solveSeconds, 'f', 3), QString()},
        {A.change, B.change, QString()},
    };
    for (int r = 0; r < names.size(); ++r)
        for (int c = 0; c < 3; ++c) table_->setItem(r, c, cell(rows[r][c]));
}

} // namespace maxload
