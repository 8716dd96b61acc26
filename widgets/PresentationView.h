#pragma once
// Presentation mode's chart (View > Present): one of the result charts, chosen by name, drawn
// large for a projector: its series and axes copied into a chart of its own, every font and
// line scaled, the 3D view's instant as a cursor where it runs over time. Rebuilt when the
// results are (refresh); the choice is kept by name.

#include <QString>
#include <QWidget>

class QChart;
class QChartView;
class QComboBox;

namespace maxload {

class ResultCharts;

class PresentationView : public QWidget {
    Q_OBJECT
public:
    /// `scale`: fonts and lines against the charts' own (1.6: read from the back of a room).
    explicit PresentationView(ResultCharts* charts, double scale, QWidget* parent = nullptr);
    /// The result charts changed: list them again, copy the chosen one again.
    void refresh();
    /// Chooses the chart by its list entry ("Torques (Figs. 6-8): theta1"); false if none.
    bool choose(const QString& entry);
    void setTimeCursor(double t);
    QChartView* view() const { return view_; }
    QComboBox* chooser() const { return chooser_; }

private:
    void showChosen();
    ResultCharts* charts_;
    double scale_;
    double time_ = 0.0;
    QComboBox* chooser_;
    QChartView* view_;
};

/// A copy of chart c (its line and scatter series with their points, pens and names; its value
/// and category axes with their ranges and titles), fonts and lines `scale` times as large.
QChart* scaledCopy(const QChart* c, double scale);

} // namespace maxload
