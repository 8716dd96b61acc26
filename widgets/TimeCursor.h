#pragma once
// The 3D view's instant on a chart over time: a dashed vertical line across its plot area that
// follows the plot area and the time axis (a resize, a zoom), hidden outside the axis' range.

class QChart;

namespace maxload {

/// Gives chart c (its horizontal axis a QValueAxis in seconds) a cursor at t = 0.
void addTimeCursor(QChart* c);
/// Moves c's cursor to t seconds (nothing without one).
void setTimeCursor(QChart* c, double t);
/// The cursor's x in c's coordinates; NaN where it is not drawn.
double timeCursorX(const QChart* c);

} // namespace maxload
