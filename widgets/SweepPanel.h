#pragma once
// The "Sweep" tab: m_L against one scene parameter (duration, beta end, base mass, any K1...),
// one ILP per value on worker threads (core/sweep), a live chart of m_L and of each point's
// closed-loop deviation, and cancel. The scene is the editor's current document, so a sweep
// explores exactly what the user sees.

#include "scene/SceneLoader.h"
#include "sweep/ParameterSweep.h"

#include <QChart>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QScatterSeries>
#include <QValueAxis>
#include <QWidget>
#include <atomic>
#include <memory>

class QComboBox;
class QDoubleSpinBox;
class QSpinBox;
class QPushButton;
class QProgressBar;
class QLabel;
class QThread;
class QTimer;
class QFormLayout;
class QChartView;

namespace maxload {

class SweepPanel : public QWidget {
    Q_OBJECT
public:
    explicit SweepPanel(QWidget* parent = nullptr);
    ~SweepPanel() override; ///< cancels and joins

    /// The scene a sweep runs on (the editor's document and what it builds): lists the scene's
    /// own parameters (suggestedParameters) and fills the parameter's from/to.
    void setDocument(const Json& doc, const Scenario& sc);
    /// The parameters a sweep of this scene is likely to want, (dotted path, label): the motion
    /// time, each redundancy function's end value, the base's masses, the K1 of each motor the
    /// plan holds to a window, the interval count and the torque reserve. Any other numeric
    /// path can be typed in.
    static std::vector<std::pair<QString, QString>> suggestedParameters(const Scenario& sc);
    bool isRunning() const { return thread_ != nullptr; }
    const SweepResult& lastResult() const { return result_; }
    int pointsShown() const;

    QComboBox* parameterBox() const { return param_; }
    QDoubleSpinBox* fromBox() const { return from_; }
    QDoubleSpinBox* toBox() const { return to_; }
    QSpinBox* stepsBox() const { return steps_; }
    QSpinBox* jobsBox() const { return jobs_; }

public slots:
    void start();
    void cancel();

signals:
    void pointFinished(const maxload::SweepPoint& point, int done, int total);
    void sweepFinished(const maxload::SweepResult& result);

private:
    // the panel's parts, as the constructor builds them
    void createControls();
    QFormLayout* createForm();
    QChartView* createChart();
    void connectSignals();
    void onPoint(const SweepPoint& p, int done, int total);
    void onFinished(const SweepResult& r);
    void flushChart();
    void exportCsv();
    void fillRange();

    Json doc_;
    bool haveDoc_ = false;
    SweepSpec spec_;
    SweepResult result_;
    QComboBox* param_;
    QDoubleSpinBox *from_, *to_;
    QSpinBox *steps_, *jobs_;
    QPushButton *run_, *stop_, *csv_;
    QProgressBar* progress_;
    QLabel* status_;
    QChart* chart_;
    QLineSeries* line_;
    QScatterSeries* failed_;
    QLineSeries *deviation_, *tolerance_;
    QValueAxis *ax_, *ay_;
    QLogValueAxis* ayDev_;
    QTimer* coalesce_;
    std::vector<SweepPoint> pending_, shown_;
    QThread* thread_ = nullptr;
    std::shared_ptr<std::atomic<bool>> cancel_;
};

} // namespace maxload

Q_DECLARE_METATYPE(maxload::SweepPoint)
Q_DECLARE_METATYPE(maxload::SweepResult)
