#include "LoadHistoryChart.h"

#include "ChartExport.h"

#include <QLineSeries>
#include <QScatterSeries>
#include <QValueAxis>

namespace maxload {

LoadHistoryChart::LoadHistoryChart(QWidget* parent) : QChartView(parent) {
    auto* chart = new QChart;
    followPalette(chart);
    chart->setTitle(tr("Load m_L per LP solve"));
    accepted_ = new QLineSeries;
    accepted_->setName(tr("accepted"));
    accepted_->setPointsVisible(true);
    rejected_ = new QScatterSeries;
    rejected_->setName(tr("rejected"));
    rejected_->setMarkerSize(7);
    selected_ = new QScatterSeries;
    selected_->setName(tr("inspected"));
    selected_->setMarkerSize(13);
    selected_->setColor(Qt::transparent);
    selected_->setBorderColor(QColor(214, 39, 40));
    chart->addSeries(accepted_);
    chart->addSeries(rejected_);
    chart->addSeries(selected_);
    ax_ = new QValueAxis;
    ax_->setTitleText(tr("LP solve"));
    ax_->setLabelFormat("%d");
    ax_->setTickType(QValueAxis::TicksDynamic); // whole LP numbers: ticks every 1, 2, 5, 10, ...
    ax_->setTickAnchor(0);
    ay_ = new QValueAxis;
    ay_->setTitleText(tr("m_L [kg]"));
    keepRoundTicks(ay_); // (the LP axis steps by 1, 2, 5, 10, ... LPs of its own)
    chart->addAxis(ax_, Qt::AlignBottom);
    chart->addAxis(ay_, Qt::AlignLeft);
    for (auto* s : {static_cast<QXYSeries*>(accepted_), static_cast<QXYSeries*>(rejected_),
                    static_cast<QXYSeries*>(selected_)}) {
        s->attachAxis(ax_);
        s->attachAxis(ay_);
        // a click on a point inspects that LP's candidate (the initial trajectory: LP 0)
        connect(s, &QXYSeries::clicked, this,
                [this](const QPointF& p) { selectIteration(qRound(p.x())); });
    }
    setChart(chart);
    setRenderHint(QPainter::Antialiasing);
    setRubberBand(QChartView::RectangleRubberBand);
    installChartContextMenu(this);
    coalesce_.setSingleShot(true);
    coalesce_.setInterval(50);
    connect(&coalesce_, &QTimer::timeout, this, &LoadHistoryChart::flush);
    clear();
}

int LoadHistoryChart::pointCount() const {
    return static_cast<int>(accepted_->count());
}

double LoadHistoryChart::lastLoad() const {
    return accepted_->count() ? accepted_->at(accepted_->count() - 1).y() : 0.0;
}

void LoadHistoryChart::selectIteration(int index) {
    selected_->clear();
    for (QXYSeries* s : {static_cast<QXYSeries*>(accepted_), static_cast<QXYSeries*>(rejected_)})
        for (int k = 0; k < s->count(); ++k)
            if (qRound(s->at(k).x()) == index) selected_->replace(QList<QPointF>{s->at(k)});
    emit iterationSelected(index);
}

void LoadHistoryChart::clear() {
    accepted_->clear();
    rejected_->clear();
    selected_->clear();
    pendingAccepted_.clear();
    pendingRejected_.clear();
    yMin_ = 0, yMax_ = 1, xMax_ = 5;
    setLpRange();
    ay_->setRange(0, 1);
}

void LoadHistoryChart::setLpRange() {
    // the smallest of 1, 2, 5, 10, 20, 50, ... that leaves at most 8 intervals
    int step = 1;
    for (int decade = 1; step == 1 && decade < 1000000; decade *= 10)
        for (int f : {1, 2, 5})
            if (xMax_ <= 8 * f * decade) {
                step = f * decade;
                break;
            }
    ax_->setTickInterval(step);
    ax_->setRange(0, xMax_);
}

void LoadHistoryChart::setInitialCapacity(double mL) {
    pendingAccepted_.emplace_back(0, mL);
    if (!coalesce_.isActive()) coalesce_.start();
}

void LoadHistoryChart::addIteration(const IterationReport& it) {
    (it.accepted ? pendingAccepted_ : pendingRejected_).emplace_back(it.index, it.loadMass);
    if (!coalesce_.isActive()) coalesce_.start();
}

void LoadHistoryChart::setFinalLoad(int index, double mL) {
    flush();
    if (accepted_->count() > 0 && accepted_->at(accepted_->count() - 1).y() == mL) return;
    pendingAccepted_.emplace_back(index, mL);
    flush();
}

void LoadHistoryChart::flush() {
    coalesce_.stop();
    for (const auto& p : pendingAccepted_) accepted_->append(p);
    for (const auto& p : pendingRejected_) rejected_->append(p);
    for (const auto* v : {&pendingAccepted_, &pendingRejected_})
        for (const auto& p : *v) {
            yMax_ = std::max(yMax_, p.y() * 1.05);
            xMax_ = std::max(xMax_, static_cast<int>(p.x()));
        }
    pendingAccepted_.clear();
    pendingRejected_.clear();
    setLpRange();
    ay_->setRange(yMin_, yMax_);
}

} // namespace maxload
