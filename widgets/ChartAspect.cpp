#include "ChartAspect.h"

#include <QChart>
#include <QValueAxis>
#include <cmath>

namespace maxload {

namespace {
constexpr const char* kBoundsProperty = "maxloadEqualAspectBounds";

/// The ranges that show `b` at one scale in a plot area of `area` (pixels).
QRectF equalScaleRanges(const QRectF& b, const QRectF& area) {
    if (area.width() <= 1 || area.height() <= 1) return b;
    const double scale = std::max(b.width() / area.width(), b.height() / area.height());
    const double w = scale * area.width(), h = scale * area.height();
    return {b.center().x() - w / 2, b.center().y() - h / 2, w, h};
}

void applyRanges(QChart* chart, const QRectF& bounds) {
    const auto xs = chart->axes(Qt::Horizontal), ys = chart->axes(Qt::Vertical);
    auto* ax = xs.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(xs.front());
    auto* ay = ys.isEmpty() ? nullptr : qobject_cast<QValueAxis*>(ys.front());
    if (!ax || !ay) return;
    const QRectF r = equalScaleRanges(bounds, chart->plotArea());
    // a change of ranges can change the tick labels' width and so the plot area: set them only
    // when they differ by more than a thousandth, so the two settle instead of chasing
    const double tol = 1e-3 * std::max(r.width(), r.height());
    if (std::abs(ax->min() - r.left()) > tol || std::abs(ax->max() - r.right()) > tol)
        ax->setRange(r.left(), r.right());
    if (std::abs(ay->min() - r.top()) > tol || std::abs(ay->max() - r.bottom()) > tol)
        ay->setRange(r.top(), r.bottom());
    // ticks at round metres, the same step both ways, anchored at 0
    const double raw = std::min(r.width(), r.height()) / 4; // 4 to 10 ticks the shorter way
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / decade < 2 ? decade : raw / decade < 5 ? 2 * decade : 5 * decade;
    for (QValueAxis* a : {ax, ay}) {
        a->setTickType(QValueAxis::TicksDynamic);
        a->setTickAnchor(0.0);
        a->setTickInterval(step);
        a->setLabelFormat(step >= 1 ? "%.0f" : step >= 0.1 ? "%.1f" : "%.2f");
    }
}
} // namespace

void keepEqualAspect(QChart* chart, const QRectF& bounds) {
    // the bounds live on the chart, so that a chart redrawn with new bounds keeps one connection
    const bool connected = chart->property(kBoundsProperty).isValid();
    chart->setProperty(kBoundsProperty, bounds);
    applyRanges(chart, bounds);
    if (!connected)
        QObject::connect(chart, &QChart::plotAreaChanged, chart, [chart](const QRectF&) {
            applyRanges(chart, chart->property(kBoundsProperty).toRectF());
        });
}

} // namespace maxload
