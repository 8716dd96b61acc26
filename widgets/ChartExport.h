#pragma once
// Export of any chart view as PNG (at twice the screen resolution) or SVG, and the context menu
// that offers it; the charts' colours following the desktop's palette; round ticks.

#include <QString>

class QChart;
class QChartView;
class QValueAxis;

namespace maxload {

bool exportChartPng(QChartView* view, const QString& path);
bool exportChartSvg(QChartView* view, const QString& path);
/// Right-click menu: export as PNG or SVG, reset zoom; wheel zoom, arrow-key pan, Home resets.
void installChartContextMenu(QChartView* view);
/// Whether the application's palette is a dark one (a dark desktop theme).
bool darkPalette();
/// A new chart in the theme that reads on the palette: Qt Charts' dark theme on a dark desktop,
/// its light one otherwise. Call before adding series (the theme recolours them).
void followPalette(QChart* chart);
/// Ticks at the multiples of a round step (1, 2 or 5 times a power of ten, about five over the
/// range) wherever the range goes: fitted, set by hand, zoomed; the range itself kept.
void keepRoundTicks(QValueAxis* axis);

} // namespace maxload
