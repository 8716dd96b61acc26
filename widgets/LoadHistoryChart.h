#pragma once
// m_L per iteration, live (the paper's Fig. 3). Updates from the solver are coalesced on a short
// timer, as PlotJuggler's main window does, so a fast solver cannot flood the GUI thread.

#include "ilp/IlpSolver.h"

#include <QChartView>
#include <QTimer>
#include <vector>

class QLineSeries;
class QScatterSeries;
class QValueAxis;

namespace maxload {

class LoadHistoryChart : public QChartView {
    Q_OBJECT
public:
    explicit LoadHistoryChart(QWidget* parent = nullptr);
    /// Points currently drawn (accepted iterations).
    int pointCount() const;
    double lastLoad() const;

public slots:
    void clear();
    void addIteration(const maxload::IterationReport& report);
    /// Show the initial capacity as iteration 0.
    void setInitialCapacity(double mL);
    void flush();
    /// The run's answer, after the last iteration: the polish may return the best of its
    /// back-offs, which is not the last accepted iterate, so the final m_L is added if needed.
    void setFinalLoad(int index, double mL); ///< draw what has arrived
    /// Marks LP `index`'s point as the one inspected (-1: none) and emits iterationSelected.
    void selectIteration(int index);

signals:
    /// A point of the chart was clicked (or selectIteration called): the LP solve it stands
    /// for, whose candidate the result charts then draw beside the result.
    void iterationSelected(int index);

private:
    QScatterSeries* selected_;
    void setLpRange();
    QLineSeries* accepted_;
    QScatterSeries* rejected_;
    QValueAxis* ax_;
    QValueAxis* ay_;
    QTimer coalesce_;
    std::vector<QPointF> pendingAccepted_, pendingRejected_;
    double yMin_ = 0, yMax_ = 1;
    int xMax_ = 1;
};

} // namespace maxload
