#include "PresentationView.h"

#include "ChartExport.h"
#include "ResultCharts.h"
#include "TimeCursor.h"

#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>

namespace maxload {

namespace {
QFont scaled(QFont f, double scale) {
    f.setPointSizeF(f.pointSizeF() * scale);
    return f;
}

/// A copy of axis a, its fonts scaled; null for a kind not drawn here.
QAbstractAxis* copyAxis(const QAbstractAxis* a, double scale) {
    QValueAxis* out = nullptr;
    if (const auto* cat = qobject_cast<const QCategoryAxis*>(a)) {
        auto* c = new QCategoryAxis;
        // (Qt 6.4: its getters are not const)
        auto* from = const_cast<QCategoryAxis*>(cat);
        c->setStartValue(from->startValue());
        for (const QString& label : from->categoriesLabels())
            c->append(label, from->endValue(label));
        c->setLabelsPosition(from->labelsPosition());
        out = c;
    } else if (const auto* v = qobject_cast<const QValueAxis*>(a)) {
        out = new QValueAxis;
        keepRoundTicks(out);
        out->setLabelsVisible(v->labelsVisible());
    } else {
        return nullptr;
    }
    const auto* v = static_cast<const QValueAxis*>(a);
    out->setRange(v->min(), v->max());
    out->setTitleText(a->titleText());
    out->setVisible(a->isVisible());
    out->setLabelsFont(scaled(a->labelsFont(), scale));
    out->setTitleFont(scaled(a->titleFont(), scale));
    return out;
}

/// A copy of series s, its lines and marks scaled; null for a kind not drawn here.
QXYSeries* copySeries(const QAbstractSeries* s, double scale) {
    if (const auto* sc = qobject_cast<const QScatterSeries*>(s)) {
        auto* out = new QScatterSeries;
        out->setMarkerSize(sc->markerSize() * scale);
        out->setColor(sc->color());
        out->setBorderColor(sc->borderColor());
        out->append(sc->points());
        return out;
    }
    if (const auto* line = qobject_cast<const QLineSeries*>(s)) {
        auto* out = new QLineSeries;
        QPen pen = line->pen();
        pen.setWidthF(pen.widthF() * scale);
        out->setPen(pen);
        out->append(line->points());
        return out;
    }
    return nullptr;
}
} // namespace

QChart* scaledCopy(const QChart* c, double scale) {
    auto* out = new QChart;
    followPalette(out);
    out->setTitle(c->title());
    out->setTitleFont(scaled(c->titleFont(), scale));
    out->setMargins(c->margins());
    QList<QAbstractAxis*> axes;
    for (QAbstractAxis* a : c->axes()) {
        QAbstractAxis* copy = copyAxis(a, scale);
        if (copy) out->addAxis(copy, a->alignment());
        axes.append(copy);
    }
    for (QAbstractSeries* s : c->series()) {
        QXYSeries* copy = copySeries(s, scale);
        if (!copy) continue;
        copy->setName(s->name());
        out->addSeries(copy);
        for (QAbstractAxis* a : s->attachedAxes())
            if (QAbstractAxis* mine = axes.value(c->axes().indexOf(a))) copy->attachAxis(mine);
        if (s->name().isEmpty())
            for (QLegendMarker* m : out->legend()->markers(copy)) m->setVisible(false);
    }
    out->legend()->setAlignment(Qt::AlignBottom);
    out->legend()->setFont(scaled(c->legend()->font(), scale));
    return out;
}

PresentationView::PresentationView(ResultCharts* charts, double scale, QWidget* parent)
    : QWidget(parent), charts_(charts), scale_(scale), chooser_(new QComboBox),
      view_(new QChartView) {
    chooser_->setObjectName("presentedChart");
    chooser_->setFont(scaled(chooser_->font(), scale));
    view_->setRenderHint(QPainter::Antialiasing);
    view_->setRubberBand(QChartView::RectangleRubberBand);
    installChartContextMenu(view_);
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    lay->addWidget(chooser_);
    lay->addWidget(view_, 1);
    connect(chooser_, &QComboBox::currentIndexChanged, this, &PresentationView::showChosen);
}

void PresentationView::refresh() {
    const QString chosen = chooser_->currentText();
    chooser_->blockSignals(true);
    chooser_->clear();
    const QList<QChartView*> views = charts_->chartViews();
    for (int k = 0; k < charts_->count(); ++k) {
        QList<QChartView*> page;
        for (QChartView* v : charts_->widget(k)->findChildren<QChartView*>())
            if (views.contains(v) && !charts_->torqueStrips().contains(v) &&
                !v->chart()->title().isEmpty())
                page.append(v);
        for (QChartView* v : page) {
            QString entry = charts_->tabText(k) + ": " + v->chart()->title();
            // (the Joints tab's q and qd charts share their joint's name: told by their axis)
            const int same = int(std::count_if(page.begin(), page.end(), [v](QChartView* o) {
                return o->chart()->title() == v->chart()->title();
            }));
            const auto y = v->chart()->axes(Qt::Vertical);
            if (same > 1 && !y.isEmpty()) entry += ", " + y.front()->titleText();
            chooser_->addItem(entry, int(views.indexOf(v)));
        }
    }
    const int keep = chooser_->findText(chosen);
    chooser_->setCurrentIndex(keep >= 0 ? keep : chooser_->count() > 0 ? 0 : -1);
    chooser_->blockSignals(false);
    showChosen();
}

bool PresentationView::choose(const QString& entry) {
    const int k = chooser_->findText(entry);
    if (k < 0) return false;
    chooser_->setCurrentIndex(k);
    showChosen(); // (the same index: no signal)
    return true;
}

void PresentationView::setTimeCursor(double t) {
    time_ = t;
    if (QChart* c = view_->chart()) maxload::setTimeCursor(c, t);
}

void PresentationView::showChosen() {
    QChart* old = view_->chart();
    // (by its place among the result's views: refresh() lists them anew for each result)
    const QList<QChartView*> views = charts_->chartViews();
    const int at = chooser_->currentData().isValid() ? chooser_->currentData().toInt() : -1;
    QChartView* source = at >= 0 && at < views.size() ? views[at] : nullptr;
    QChart* copy = source ? scaledCopy(source->chart(), scale_) : new QChart;
    view_->setChart(copy); // (the view takes it)
    delete old;
    const auto x = copy->axes(Qt::Horizontal);
    if (!x.isEmpty() && x.front()->titleText() == ResultCharts::tr("t [s]")) {
        addTimeCursor(copy);
        maxload::setTimeCursor(copy, time_);
    }
}

} // namespace maxload
