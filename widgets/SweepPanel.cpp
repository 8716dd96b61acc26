#include "SweepPanel.h"

#include "ChartExport.h"

#include "io/OutputFile.h"
#include "report/Export.h"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <thread>

namespace maxload {

namespace {
/// The current value at a dotted path when it is a plain number (an expression such as
/// "2*pi/5" leaves the range as it was).
std::optional<double> currentValue(const Json& doc, const std::string& path) {
    try {
        const Json& v = doc.at(Json::json_pointer(pointerOfPath(doc, path)));
        if (v.is_number()) return v.get<double>();
    } catch (const std::exception&) {
    }
    return std::nullopt;
}
} // namespace

SweepPanel::SweepPanel(QWidget* parent) : QWidget(parent) {
    qRegisterMetaType<maxload::SweepPoint>();
    qRegisterMetaType<maxload::SweepResult>();
    createControls();
    QFormLayout* form = createForm();
    QChartView* view = createChart();
    auto* lay = new QVBoxLayout(this);
    lay->addLayout(form);
    lay->addWidget(status_);
    lay->addWidget(view, 1);
    connectSignals();
}

/// The parameter (any dotted path; the suggested ones listed), the range, the steps and threads,
/// the buttons and the progress.
void SweepPanel::createControls() {
    param_ = new QComboBox;
    param_->setEditable(true);
    // the parameter's name sets no minimum width: the window must fit a 1280 px screen
    param_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    param_->setMinimumContentsLength(16);
    param_->setToolTip(tr("Any numeric scene value by its dotted path, e.g. "
                          "joints.theta2.motor.K2; array elements by name or index."));
    from_ = new QDoubleSpinBox;
    to_ = new QDoubleSpinBox;
    for (auto* b : {from_, to_}) {
        b->setRange(-1e6, 1e6);
        b->setDecimals(4);
        b->setKeyboardTracking(false);
    }
    steps_ = new QSpinBox;
    steps_->setRange(2, 1000);
    steps_->setValue(25);
    jobs_ = new QSpinBox;
    jobs_->setRange(1, 256);
    jobs_->setValue(std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
    jobs_->setToolTip(tr("Worker threads: one ILP per point, points in parallel"));
    run_ = new QPushButton(tr("Run sweep"));
    stop_ = new QPushButton(tr("Cancel"));
    csv_ = new QPushButton(tr("Export CSV..."));
    stop_->setEnabled(false);
    csv_->setEnabled(false);
    progress_ = new QProgressBar;
    progress_->setRange(0, 1);
    progress_->setValue(0);
    status_ = new QLabel(tr("Choose a parameter and a range, then run."));
    status_->setWordWrap(true);
}

QFormLayout* SweepPanel::createForm() {
    auto* form = new QFormLayout;
    form->addRow(tr("Parameter"), param_);
    // two rows, not one: the tab must fit beside the editors on a 1280 px screen
    auto* range = new QHBoxLayout;
    range->addWidget(from_, 1);
    range->addWidget(new QLabel(tr("to")));
    range->addWidget(to_, 1);
    form->addRow(tr("From"), range);
    auto* points = new QHBoxLayout;
    points->addWidget(steps_, 1);
    points->addWidget(new QLabel(tr("on")));
    points->addWidget(jobs_, 1);
    points->addWidget(new QLabel(tr("worker threads")));
    form->addRow(tr("Steps"), points);
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(run_);
    buttons->addWidget(stop_);
    buttons->addWidget(csv_);
    buttons->addWidget(progress_, 1);
    form->addRow(buttons);

    return form;
}

/// m_L against the parameter, the points that did not converge, and each point's closed-loop
/// deviation with its tolerance.
QChartView* SweepPanel::createChart() {
    chart_ = new QChart;
    followPalette(chart_);
    chart_->legend()->setVisible(true);
    chart_->legend()->setAlignment(Qt::AlignBottom);
    line_ = new QLineSeries;
    line_->setName(tr("m_L [kg]"));
    line_->setPointsVisible(true);
    failed_ = new QScatterSeries;
    failed_->setName(tr("not converged"));
    failed_->setColor(QColor(200, 40, 40));
    failed_->setMarkerSize(9);
    // the closed-loop check of each point (checks/Tracking.h), on a log axis of its own: the
    // deviations span from micrometres (executable) to metres (not)
    deviation_ = new QLineSeries;
    deviation_->setName(tr("closed-loop deviation [mm]"));
    deviation_->setPointsVisible(true);
    deviation_->setColor(QColor(255, 127, 14));
    tolerance_ = new QLineSeries;
    tolerance_->setName(tr("tolerance [mm]"));
    QPen tolPen(QColor(255, 127, 14));
    tolPen.setStyle(Qt::DashLine);
    tolerance_->setPen(tolPen);
    chart_->addSeries(line_);
    chart_->addSeries(failed_);
    chart_->addSeries(deviation_);
    chart_->addSeries(tolerance_);
    ax_ = new QValueAxis;
    ay_ = new QValueAxis;
    ay_->setTitleText(tr("m_L [kg]"));
    keepRoundTicks(ax_);
    keepRoundTicks(ay_);
    ayDev_ = new QLogValueAxis;
    ayDev_->setTitleText(tr("closed-loop deviation [mm]"));
    ayDev_->setLabelFormat("%g");
    ayDev_->setBase(10);
    chart_->addAxis(ax_, Qt::AlignBottom);
    chart_->addAxis(ay_, Qt::AlignLeft);
    chart_->addAxis(ayDev_, Qt::AlignRight);
    for (auto* s : {static_cast<QXYSeries*>(line_), static_cast<QXYSeries*>(failed_)}) {
        s->attachAxis(ax_);
        s->attachAxis(ay_);
    }
    for (auto* s : {deviation_, tolerance_}) {
        s->attachAxis(ax_);
        s->attachAxis(ayDev_);
    }
    auto* view = new QChartView(chart_);
    view->setRenderHint(QPainter::Antialiasing);
    return view;
}

void SweepPanel::connectSignals() {
    // Points arrive from worker threads at any rate: coalesce chart updates (PlotJuggler).
    coalesce_ = new QTimer(this);
    coalesce_->setSingleShot(true);
    coalesce_->setInterval(50);
    connect(coalesce_, &QTimer::timeout, this, &SweepPanel::flushChart);
    connect(this, &SweepPanel::pointFinished, this, &SweepPanel::onPoint, Qt::QueuedConnection);
    connect(this, &SweepPanel::sweepFinished, this, &SweepPanel::onFinished, Qt::QueuedConnection);
    connect(run_, &QPushButton::clicked, this, &SweepPanel::start);
    connect(stop_, &QPushButton::clicked, this, &SweepPanel::cancel);
    connect(csv_, &QPushButton::clicked, this, &SweepPanel::exportCsv);
    connect(param_, &QComboBox::currentIndexChanged, this, &SweepPanel::fillRange);
}

SweepPanel::~SweepPanel() {
    if (cancel_) cancel_->store(true);
    if (thread_) thread_->wait();
}

std::vector<std::pair<QString, QString>> SweepPanel::suggestedParameters(const Scenario& sc) {
    const RobotModel& model = sc.model;
    auto name = [&](int i) { return QString::fromStdString(model.joint(i).name); };
    auto prismatic = [&](int i) { return model.joint(i).type == JointType::Prismatic; };
    std::vector<std::pair<QString, QString>> out;
    out.emplace_back("task.duration", tr("motion time T [s]"));
    for (const RedundancyFunction& r : model.redundancy()) {
        // its unit: rad for a function of revolute joints, m of prismatic ones
        bool rad = false, m = false;
        for (int i = 0; i < model.dof(); ++i)
            if (i < r.coefficients.size() && r.coefficients(i) != 0)
                (prismatic(i) ? m : rad) = true;
        const QString unit = rad == m ? QString() : rad ? tr(" [rad]") : tr(" [m]");
        const QString rn = QString::fromStdString(r.name);
        out.emplace_back(QString("task.redundancy.%1.end").arg(rn),
                         tr("%1 at the goal%2").arg(rn, unit));
    }
    for (int i : model.base().joints)
        out.emplace_back(QString("joints.%1.body.mass").arg(name(i)),
                         tr("base mass on %1 [kg]").arg(name(i)));
    for (int i : limitedActuators(sc))
        out.emplace_back(QString("joints.%1.motor.K1").arg(name(i)),
                         prismatic(i) ? tr("%1 motor K1 [N]").arg(name(i))
                                      : tr("%1 motor K1 [N·m]").arg(name(i)));
    out.emplace_back("task.points", tr("intervals m"));
    out.emplace_back("task.torque_reserve", tr("share of K1 held back for feedback"));
    return out;
}

void SweepPanel::setDocument(const Json& doc, const Scenario& sc) {
    doc_ = doc;
    haveDoc_ = true;
    const auto suggested = suggestedParameters(sc);
    bool same = static_cast<int>(suggested.size()) == param_->count();
    for (int k = 0; same && k < param_->count(); ++k)
        same = param_->itemData(k).toString() == suggested[static_cast<size_t>(k)].first;
    if (!same) { // a scene of other joints: its own list, keeping the choice where it still is
        const QString chosen = param_->currentData().toString();
        const bool typed = param_->count() > 0 &&
                           param_->currentText() != param_->itemText(param_->currentIndex());
        const QString text = param_->currentText();
        param_->blockSignals(true);
        param_->clear();
        for (const auto& [path, label] : suggested)
            param_->addItem(QString("%1  (%2)").arg(path, label), path);
        const int at = param_->findData(chosen);
        param_->setCurrentIndex(at >= 0 ? at : 0);
        if (typed) param_->setEditText(text);
        param_->blockSignals(false);
    }
    if (!isRunning() && result_.points.empty()) fillRange();
}

void SweepPanel::fillRange() {
    if (!haveDoc_) return;
    const QString path = param_->currentData().toString();
    if (path.isEmpty()) return;
    if (auto v = currentValue(doc_, path.toStdString())) {
        // a range around the current value: -/+ a third for positive quantities
        const double a = *v > 0 ? *v * 2.0 / 3.0 : *v - 1.0, b = *v > 0 ? *v * 5.0 / 3.0 : *v + 1.0;
        from_->setValue(path == "task.duration" ? 1.6 : a);
        to_->setValue(path == "task.duration" ? 4.0 : b);
    }
}

int SweepPanel::pointsShown() const {
    return line_->count() + failed_->count();
}

void SweepPanel::start() {
    if (isRunning()) return;
    if (!haveDoc_) {
        status_->setText(tr("Open a scene first (File > Open scene)."));
        return;
    }
    QString path = param_->currentData().toString();
    if (param_->currentText() != param_->itemText(param_->currentIndex()))
        path = param_->currentText().trimmed(); // typed by the user
    spec_ = SweepSpec{};
    spec_.parameter = path.toStdString();
    spec_.from = from_->value();
    spec_.to = to_->value();
    spec_.steps = steps_->value();
    spec_.jobs = jobs_->value();
    try {
        validateSweep(doc_, spec_);
    } catch (const ScenarioError& e) {
        QString msg;
        for (const auto& is : e.issues()) msg += QString::fromStdString(is.text()) + "\n";
        status_->setText(tr("Cannot sweep: %1").arg(msg.trimmed()));
        return;
    } catch (const std::exception& e) {
        status_->setText(tr("Cannot sweep: %1").arg(QString::fromStdString(e.what())));
        return;
    }
    line_->clear();
    failed_->clear();
    deviation_->clear();
    tolerance_->clear();
    pending_.clear();
    shown_.clear();
    result_ = SweepResult{};
    ax_->setTitleText(QString::fromStdString(spec_.parameter));
    ax_->setRange(std::min(spec_.from, spec_.to), std::max(spec_.from, spec_.to));
    ay_->setRange(0, 1);
    progress_->setRange(0, spec_.steps);
    progress_->setValue(0);
    status_->setText(tr("Running %1 ILPs on %2 thread(s)...").arg(spec_.steps).arg(spec_.jobs));
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    auto flag = cancel_;
    const Json doc = doc_;
    const SweepSpec spec = spec_;
    thread_ = QThread::create([this, doc, spec, flag]() {
        SweepResult r = runSweep(
            doc, spec,
            [this](const SweepPoint& p, int done, int total) {
                emit pointFinished(p, done, total);
            },
            flag.get());
        emit sweepFinished(r);
    });
    connect(thread_, &QThread::finished, thread_, &QObject::deleteLater);
    run_->setEnabled(false);
    stop_->setEnabled(true);
    csv_->setEnabled(false);
    thread_->start();
}

void SweepPanel::cancel() {
    if (cancel_) cancel_->store(true);
    status_->setText(tr("Cancelling: running points stop within one LP solve..."));
}

void SweepPanel::onPoint(const SweepPoint& p, int done, int total) {
    pending_.push_back(p);
    progress_->setValue(done);
    status_->setText(tr("%1 of %2 done; last: %3 = %4, %5, m_L = %6 kg")
                         .arg(done)
                         .arg(total)
                         .arg(QString::fromStdString(spec_.parameter))
                         .arg(p.value, 0, 'g', 6)
                         .arg(p.ran ? QString(ilpStatusName(p.status)) : tr("not run"))
                         .arg(p.loadMass, 0, 'f', 4));
    if (!coalesce_->isActive()) coalesce_->start();
}

void SweepPanel::flushChart() {
    for (auto& p : pending_) shown_.push_back(p);
    pending_.clear();
    std::sort(shown_.begin(), shown_.end(),
              [](const SweepPoint& a, const SweepPoint& b) { return a.value < b.value; });
    QList<QPointF> ok, bad;
    double top = 0.0;
    for (const auto& p : shown_) {
        if (!p.ran) continue;
        (p.status == IlpStatus::Converged ? ok : bad).append(QPointF(p.value, p.loadMass));
        top = std::max(top, p.loadMass);
    }
    line_->replace(ok);
    failed_->replace(bad);
    ay_->setRange(0, top > 0 ? top * 1.1 : 1.0);
    QList<QPointF> dev;
    double lo = kInf, hi = 0.0, tol = 0.0;
    for (const auto& p : shown_) {
        if (!p.ran || !(p.trackingDeviation > 0) || !std::isfinite(p.trackingDeviation)) continue;
        const double mm = 1e3 * p.trackingDeviation;
        dev.append(QPointF(p.value, mm));
        lo = std::min(lo, mm), hi = std::max(hi, mm);
        tol = 1e3 * p.trackingTolerance;
    }
    deviation_->replace(dev);
    if (dev.isEmpty()) return;
    tolerance_->replace({QPointF(ax_->min(), tol), QPointF(ax_->max(), tol)});
    lo = std::min(lo, tol), hi = std::max(hi, tol);
    ayDev_->setRange(std::pow(10.0, std::floor(std::log10(lo))),
                     std::pow(10.0, std::ceil(std::log10(hi))));
}

void SweepPanel::onFinished(const SweepResult& r) {
    if (thread_) thread_->wait();
    thread_ = nullptr;
    result_ = r;
    flushChart();
    int converged = 0;
    for (const auto& p : r.points) converged += p.ran && p.status == IlpStatus::Converged;
    status_->setText(tr("%1%2 of %3 points converged in %4 s with %5 thread(s).")
                         .arg(r.cancelled ? tr("Cancelled. ") : QString())
                         .arg(converged)
                         .arg(r.points.size())
                         .arg(r.seconds, 0, 'f', 2)
                         .arg(r.jobs));
    run_->setEnabled(true);
    stop_->setEnabled(false);
    csv_->setEnabled(!r.points.empty());
}

void SweepPanel::exportCsv() {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export sweep"), "sweep.csv",
                                                      tr("CSV files (*.csv)"));
    if (path.isEmpty()) return;
    try {
        writeOutputFile(path.toStdString(), sweepCsv(spec_, result_));
    } catch (const std::exception& e) {
        QMessageBox::warning(this, tr("Export sweep"), QString::fromStdString(e.what()));
    }
}

} // namespace maxload
