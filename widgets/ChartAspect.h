#pragma once
// Top views drawn to scale: a metre as long across the chart as up it, whatever the chart's
// size, so that a polygon, a path or a wheel looks as it is on the floor.

#include <QRectF>

class QChart;

namespace maxload {

/// Keeps `chart`'s value axes at one scale showing at least `bounds` (m, x across, y up): the
/// shorter way widens about the centre whenever the plot area changes. Call once the axes are
/// attached.
void keepEqualAspect(QChart* chart, const QRectF& bounds);

} // namespace maxload
