#include "TimeCursor.h"

#include <QChart>
#include <QGraphicsLineItem>
#include <QPen>
#include <QValueAxis>
#include <cmath>

namespace maxload {

namespace {
constexpr int kCursorKey = 0x4d4c; ///< QGraphicsItem::data key marking the cursor line

QGraphicsLineItem* cursorOf(const QChart* c) {
    for (QGraphicsItem* item : c->childItems())
        if (item->data(kCursorKey).toBool()) return static_cast<QGraphicsLineItem*>(item);
    return nullptr;
}

/// The cursor at the chart's "cursorTime" across the plot area.
void place(QChart* c) {
    QGraphicsLineItem* line = cursorOf(c);
    if (!line) return;
    const double t = c->property("cursorTime").toDouble();
    const auto axes = c->axes(Qt::Horizontal);
    const auto* x = axes.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(axes.front());
    const QRectF area = c->plotArea();
    if (!x || c->series().isEmpty() || area.width() <= 0 || !(x->max() > x->min()) ||
        t < x->min() || t > x->max()) {
        line->setVisible(false);
        return;
    }
    const double at = area.left() + area.width() * (t - x->min()) / (x->max() - x->min());
    line->setLine(at, area.top(), at, area.bottom());
    line->setVisible(true);
}
} // namespace

void addTimeCursor(QChart* c) {
    auto* line = new QGraphicsLineItem(c);
    line->setData(kCursorKey, true);
    QPen pen(QColor(90, 90, 90));
    pen.setWidthF(1.2);
    pen.setStyle(Qt::DashLine);
    line->setPen(pen);
    line->setZValue(100); // over the series
    line->setVisible(false);
    c->setProperty("cursorTime", 0.0);
    QObject::connect(c, &QChart::plotAreaChanged, c, [c] { place(c); });
    if (const auto axes = c->axes(Qt::Horizontal); !axes.isEmpty())
        if (auto* x = qobject_cast<QValueAxis*>(axes.front()))
            QObject::connect(x, &QValueAxis::rangeChanged, c, [c] { place(c); });
    place(c);
}

void setTimeCursor(QChart* c, double t) {
    c->setProperty("cursorTime", t);
    place(c);
}

double timeCursorX(const QChart* c) {
    const QGraphicsLineItem* line = cursorOf(c);
    return line && line->isVisible() ? line->line().x1() : std::nan("");
}

} // namespace maxload
