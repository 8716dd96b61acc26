#pragma once
// Export of any chart view as PNG (at twice the screen resolution) or SVG, and the context menu
// that offers it.

#include <QString>

class QChartView;

namespace maxload {

bool exportChartPng(QChartView* view, const QString& path);
bool exportChartSvg(QChartView* view, const QString& path);
/// Right-click menu: export as PNG or SVG, reset zoom; wheel zoom, arrow-key pan, Home resets.
void installChartContextMenu(QChartView* view);

} // namespace maxload
