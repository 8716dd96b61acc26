#pragma once
// Export of any chart view as PNG (at twice the screen resolution) or SVG, and the context menu
// that offers it; the charts' colours following the desktop's palette.

#include <QString>

class QChart;
class QChartView;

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

} // namespace maxload
