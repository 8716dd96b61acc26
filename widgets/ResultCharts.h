#pragma once
// The result of a run as charts: joint positions and velocities, initial beside optimal (the
// paper's Fig. 4); the tool's Cartesian path with the base path (Fig. 5); each limited joint's
// torque against its torque-speed window (Figs. 6-8); det(J_a) over time with the
// near-singularity band; with a scene geometry, the clearance over time against d_min; the
// closed-loop execution check (the tool's deviation from the plan, planned and executed paths,
// where each motor was clipped) with its verdict; the tip-over stability (the ZMP's margin inside
// the support polygon over time, initial and optimal, and the ZMP's trace in the base frame);
// each motor's utilization over time against the plan's limit and 99 %, and the constraints
// held with equality over time.
// Rubber-band zoom, hover shows values.

#include "IterateOverlay.h"
#include "checks/ActiveSet.h"
#include "ilp/IlpSolver.h"
#include "model/Scenario.h"

#include <QHash>
#include <QTabWidget>

class QChart;
class QChartView;
class QLineSeries;
class QGridLayout;
class QLabel;

namespace maxload {

class ResultCharts : public QTabWidget {
    Q_OBJECT
public:
    explicit ResultCharts(QWidget* parent = nullptr);
    void showResult(const Scenario& sc, const IlpResult& r);
    void clearResult();
    /// The iteration inspector: each trajectory (an LP's candidate, the one it linearized
    /// about) drawn beside the result on the joint, torque and tool path charts, under its
    /// name; another call replaces them, an empty list removes them.
    void showIterates(const Scenario& sc, const QList<IterateOverlay>& shown);
    /// The series showIterates drew (for tests), the first overlay's first.
    QList<QLineSeries*> iterateSeries() const { return iterate_; }
    /// The 3D view's instant as a vertical line on every chart over time (t [s]).
    void setTimeCursor(double t);
    double timeCursor() const { return cursor_; }
    /// The charts over time, the torque strips among them (for tests).
    QList<QChart*> timeCharts() const { return timeCharts_; }
    /// The cursor's x on chart c, in its scene's coordinates (NaN: not drawn) (for tests).
    double cursorX(const QChart* c) const;
    /// Number of charts currently shown (for tests).
    int chartCount() const;
    QList<QChartView*> chartViews() const { return views_; }
    /// The active-set strips under the torque charts, in the charts' order (for tests).
    QList<QChartView*> torqueStrips() const { return strips_; }

signals:
    /// A click (not a drag) on a chart over time, at t seconds.
    void timeClicked(double t);

protected:
    bool eventFilter(QObject* watched, QEvent* e) override;

private:
    QChartView* addChart(QGridLayout* grid, int row, int col, QChart* chart);
    /// Chart c runs over time: it gets the cursor, and its view's clicks set the time.
    void followTime(QChart* c, QChartView* v);
    void shareLegends();
    void showJoints(const Scenario& sc, const IlpResult& r);
    void showPath(const Scenario& sc, const IlpResult& r);
    void showTorques(const Scenario& sc, const IlpResult& r);
    void addTorqueStrip(const Scenario& sc, const IlpResult& r, const ActiveSet& set, int k,
                        QChart* chart, int row, int col);
    void showMotorLines(const Scenario& sc, const IlpResult& r);
    void showTracking(const Scenario& sc, const IlpResult& r);
    void showSingularity(const Scenario& sc, const IlpResult& r);
    void showClearance(const Scenario& sc, const IlpResult& r);
    void showStability(const Scenario& sc, const IlpResult& r);
    void showUtilization(const Scenario& sc, const IlpResult& r);
    void showActiveSet(const Scenario& sc, const IlpResult& r);
    QWidget* joints_;
    QWidget* torques_;
    QWidget* path_;
    QWidget* det_;
    QWidget* motors_;
    QWidget* clearance_;
    QWidget* tracking_;
    QWidget* stability_;
    QWidget* utilization_;
    QGridLayout *jointsGrid_, *torquesGrid_, *pathGrid_, *detGrid_, *motorsGrid_, *clearanceGrid_,
        *trackingGrid_, *stabilityGrid_, *utilizationGrid_;
    QWidget* noGeometry_ = nullptr;
    QWidget* noPolygon_ = nullptr;
    QWidget* trackingLabel_ = nullptr;
    QList<QChartView*> views_;
    QList<QChartView*> strips_;
    QList<QChart*> timeCharts_;
    QHash<QWidget*, QLabel*> legends_; ///< each page's shared legend
    double cursor_ = 0.0;
    QPoint pressAt_; ///< where a press on a time chart's view began (a click or a drag?)
    /// the charts an iterate is drawn on: the chart, the row of q, qd (joint) or tau (actuator)
    /// (the tool path's: unused)
    struct IterateChart {
        QChart* chart;
        int row;
        enum Kind { Position, Velocity, Torque, ToolPath } kind;
    };
    QList<IterateChart> iterateCharts_;
    QList<QLineSeries*> iterate_;
};

} // namespace maxload
