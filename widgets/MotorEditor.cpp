#include "MotorEditor.h"

#include "ChartExport.h"
#include "SceneEditor.h"
#include "dynamics/ConstrainedDynamics.h"
#include "scene/SceneLoader.h"

#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QLabel>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>

namespace maxload {

MotorEditor::MotorEditor(SceneEditor* editor, QWidget* parent)
    : TableChartEditor(editor, {tr("Joint"), tr("K1"), tr("K2")}, parent) {
    table_->horizontalHeader()->setSectionResizeMode(Joint, QHeaderView::ResizeToContents);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);
    table_->setToolTip(tr("K1: stall torque (N·m) or force (N); K2: slope of the torque-speed "
                          "line (N·m·s/rad or N·s/m). The window at speed qd is "
                          "-K1 - K2 qd <= tau <= K1 - K2 qd (eqs. 36-37)."));
    message_->setObjectName("motorMessage");
    connect(editor_, &SceneEditor::documentShown, this, &MotorEditor::refresh);
    connect(table_, &QTableWidget::currentCellChanged, this,
            [this](int row, int, int, int) { selectJoint(row); });
}

namespace {
/// Whether actuator k's torque is a force (a prismatic joint's).
bool isForce(const RobotModel& model, int k) {
    return std::string(model.actuatorUnit(k)) == "N";
}
} // namespace

// one row per actuator (a rail's: per joint): a differential drive's two wheels share
// base.wheel_motor, its pose joints have none
QString MotorEditor::pathFor(int row, int column) const {
    const Scenario* sc = editor_->scenario();
    if (!sc || row < 0 || row >= sc->model.actuators().count()) return {};
    const Actuators& a = sc->model.actuators();
    const QString motor =
        row < a.wheels
            ? QString("base.wheel_motor")
            : "joints." +
                  QString::fromStdString(
                      sc->model.joint(a.joints[static_cast<size_t>(row - a.wheels)]).name) +
                  ".motor";
    if (column == K1) return motor + ".K1";
    if (column == K2) return motor + ".K2";
    return {};
}

void MotorEditor::refresh() {
    const Scenario* sc = editor_->scenario(); // null: the editor shows why; nothing to draw
    updating_ = true;
    const int n = sc ? sc->model.actuators().count() : 0;
    table_->setRowCount(n);
    for (int i = 0; i < n; ++i) {
        const TorqueSpeedLimits& motor = sc->model.actuatorMotor(i);
        const bool prismatic = isForce(sc->model, i);
        const bool wheel = i < sc->model.actuators().wheels;
        auto* name = new QTableWidgetItem(QString::fromStdString(sc->model.actuatorName(i)) +
                                          (prismatic ? " (N, N·s/m)" : " (N·m, N·m·s/rad)"));
        name->setFlags(name->flags() & ~Qt::ItemIsEditable);
        name->setToolTip(wheel       ? tr("a wheel: K1 in N·m, K2 in N·m·s/rad on the wheel's "
                                                "speed; both wheels share base.wheel_motor")
                         : prismatic ? tr("prismatic: K1 in N, K2 in N·s/m")
                                     : tr("revolute: K1 in N·m, K2 in N·m·s/rad"));
        table_->setItem(i, Joint, name);
        auto value = [&](double v, const QString& unit) {
            auto* it = new QTableWidgetItem(QString::number(v, 'g', 8));
            it->setData(Qt::ToolTipRole, unit);
            return it;
        };
        table_->setItem(i, K1, value(motor.K1, prismatic ? "N" : "N·m"));
        table_->setItem(i, K2, value(motor.K2, prismatic ? "N·s/m" : "N·m·s/rad"));
    }
    updating_ = false;
    joint_ = std::clamp(joint_, 0, std::max(0, n - 1));
    drawWindow();
}

bool MotorEditor::edit(int row, int column, const QString& text) {
    const QString path = pathFor(row, column);
    if (path.isEmpty()) return false;
    const bool ok = editor_->setValue(path, text);
    showOutcome(ok);
    if (!ok) {
        refresh(); // the value as it was
        if (auto* it = table_->item(row, column)) {
            updating_ = true;
            it->setBackground(QColor(255, 225, 225));
            it->setToolTip(editor_->lastError());
            updating_ = false;
        }
    }
    selectJoint(row);
    return ok;
}

void MotorEditor::selectJoint(int row) {
    if (row < 0) return;
    joint_ = row;
    drawWindow();
}

void MotorEditor::setResult(const IlpResult* r) {
    if (r)
        result_ = r->optimal;
    else
        result_.reset();
    drawWindow();
}

namespace {
QLineSeries* line(const QString& name, const QList<QPointF>& pts, QColor colour,
                  Qt::PenStyle style) {
    auto* s = new QLineSeries;
    s->setName(name);
    s->append(pts);
    QPen pen(colour);
    pen.setStyle(style);
    pen.setWidthF(2.0);
    s->setPen(pen);
    return s;
}
} // namespace

/// The window of the selected joint over the speeds from -qd0 to qd0, qd0 its no-load speed
/// K1 / K2 (or the result's largest speed, where K2 is 0), with the result's operating points.
void MotorEditor::drawWindow() {
    clearChart();
    const Scenario* sc = editor_->scenario();
    if (!sc || joint_ >= sc->model.actuators().count()) return;
    const int actuator = joint_; // the row: an actuator (a rail's: a joint)
    const auto& mo = sc->model.actuatorMotor(actuator);
    const double reserve = sc->task.torqueReserve;
    double qdMax = mo.K2 > 0 ? mo.K1 / mo.K2 : 1.0;
    const bool withResult = result_ && result_->qd.rows() == sc->model.dof() &&
                            result_->tau.rows() == sc->model.actuators().count();
    VecX speed; // the result's speeds of this actuator at its nodes
    if (withResult) {
        speed.resize(result_->points + 1);
        for (int j = 0; j <= result_->points; ++j)
            speed(j) = actuatorSpeeds(sc->model, result_->q.col(j), result_->qd.col(j))(actuator);
        qdMax = std::max(qdMax, 1.1 * speed.cwiseAbs().maxCoeff());
    }
    const bool prismatic = isForce(sc->model, actuator);
    chart_->setTitle(tr("%1: torque-speed window")
                         .arg(QString::fromStdString(sc->model.actuatorName(actuator))));
    const TorqueWindow motorLo = motorWindow(*sc, actuator, -qdMax),
                       motorHi = motorWindow(*sc, actuator, qdMax),
                       planLo = planWindow(*sc, actuator, -qdMax),
                       planHi = planWindow(*sc, actuator, qdMax);
    QList<QLineSeries*> series{line(tr("motor"), {{-qdMax, motorLo.upper}, {qdMax, motorHi.upper}},
                                    QColor(200, 40, 40), Qt::SolidLine),
                               line(QString(), {{-qdMax, motorLo.lower}, {qdMax, motorHi.lower}},
                                    QColor(200, 40, 40), Qt::SolidLine),
                               line(tr("plan (less %1 %)").arg(100 * reserve),
                                    {{-qdMax, planLo.upper}, {qdMax, planHi.upper}},
                                    QColor(230, 140, 30), Qt::DashLine),
                               line(QString(), {{-qdMax, planLo.lower}, {qdMax, planHi.lower}},
                                    QColor(230, 140, 30), Qt::DashLine)};
    auto* ax = new QValueAxis;
    ax->setTitleText(prismatic ? tr("qd [m/s]") : tr("qd [rad/s]"));
    auto* ay = new QValueAxis;
    ay->setTitleText(prismatic ? tr("force [N]") : tr("torque [N·m]"));
    chart_->addAxis(ax, Qt::AlignBottom);
    chart_->addAxis(ay, Qt::AlignLeft);
    keepRoundTicks(ax);
    keepRoundTicks(ay);
    for (auto* s : series) {
        chart_->addSeries(s);
        s->attachAxis(ax), s->attachAxis(ay);
    }
    for (auto* marker : chart_->legend()->markers())
        if (marker->label().isEmpty()) marker->setVisible(false);
    if (withResult) {
        auto* points = new QScatterSeries;
        points->setName(tr("last result"));
        points->setMarkerSize(6);
        points->setColor(QColor(31, 119, 180));
        for (int j = 0; j < result_->tau.cols(); ++j)
            points->append(speed(j), result_->tau(actuator, j));
        chart_->addSeries(points);
        points->attachAxis(ax), points->attachAxis(ay);
    }
    ax->setRange(-qdMax, qdMax);
    const double top = std::abs(mo.K1) + std::abs(mo.K2) * qdMax;
    ay->setRange(-1.05 * top, 1.05 * top);
}

} // namespace maxload
