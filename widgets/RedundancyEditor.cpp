#include "RedundancyEditor.h"

#include "ChartExport.h"
#include "SceneEditor.h"
#include "scene/SceneLoader.h"
#include "trajectory/InitialTrajectory.h"

#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QLabel>
#include <QLineSeries>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <cmath>
#include <numbers>

namespace maxload {

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;
}

RedundancyEditor::RedundancyEditor(SceneEditor* editor, QWidget* parent)
    : TableChartEditor(editor, {tr("Function"), tr("Start [°]"), tr("Goal [°]")}, parent) {
    table_->setToolTip(tr("The redundancy function's value at t = 0 and at t = T, in degrees "
                          "(the scene stores radians); in between it follows the task's time "
                          "law."));
    connect(editor_, &SceneEditor::documentShown, this, &RedundancyEditor::refresh);
}

void RedundancyEditor::refresh() {
    updating_ = true;
    table_->setRowCount(0);
    if (const Scenario* scene = editor_->scenario()) { // none: the editor says why
        const Scenario& sc = *scene;
        const auto& functions = sc.model.redundancy();
        table_->setRowCount(int(functions.size()));
        for (size_t k = 0; k < functions.size(); ++k) {
            auto* name = new QTableWidgetItem(QString::fromStdString(functions[k].name));
            name->setFlags(name->flags() & ~Qt::ItemIsEditable);
            table_->setItem(int(k), Function, name);
            table_->setItem(int(k), Start,
                            new QTableWidgetItem(
                                QString::number(sc.task.redundancyStart[k] / kDegree, 'g', 8)));
            table_->setItem(
                int(k), End,
                new QTableWidgetItem(QString::number(sc.task.redundancyEnd[k] / kDegree, 'g', 8)));
        }
    }
    updating_ = false;
    drawProfiles();
}

bool RedundancyEditor::edit(int row, int column, const QString& degrees) {
    const QTableWidgetItem* name = table_->item(row, Function);
    if (!name || (column != Start && column != End)) return false;
    // an expression the scene keeps readable: the degrees as typed, times pi/180
    const QString path =
        QString("task.redundancy.%1.%2").arg(name->text(), column == Start ? "start" : "end");
    const bool ok = editor_->setValue(path, "\"(" + degrees.trimmed() + ")*pi/180\"");
    showOutcome(ok);
    if (!ok) refresh();
    return ok;
}

/// Each function over the motion and the joint it prescribes, in degrees, on the initial
/// trajectory (how the task's time law carries it from start to goal).
void RedundancyEditor::drawProfiles() {
    clearChart();
    const Scenario* scene = editor_->scenario();
    if (!scene) {
        chart_->setTitle(tr("no initial trajectory: %1").arg(editor_->scenarioError()));
        return;
    }
    const Scenario& sc = *scene;
    const InitialOutcome& initial = editor_->initial();
    if (!initial.trajectory) {
        chart_->setTitle(tr("no initial trajectory: %1")
                             .arg(QString::fromStdString(initial.issues.front().text())));
        return;
    }
    const Trajectory& t = *initial.trajectory;
    chart_->setTitle(tr("Redundancy over the motion"));
    auto* ax = new QValueAxis;
    ax->setTitleText(tr("t [s]"));
    auto* ay = new QValueAxis;
    ay->setTitleText(tr("angle [°]"));
    chart_->addAxis(ax, Qt::AlignBottom);
    chart_->addAxis(ay, Qt::AlignLeft);
    keepRoundTicks(ax);
    keepRoundTicks(ay);
    double lo = 1e300, hi = -1e300;
    auto add = [&](const QString& name, auto value, QColor colour, Qt::PenStyle style) {
        auto* s = new QLineSeries;
        s->setName(name);
        for (int j = 0; j <= t.points; ++j) {
            const double v = value(j) / kDegree;
            s->append(t.time(j), v);
            lo = std::min(lo, v), hi = std::max(hi, v);
        }
        QPen pen(colour);
        pen.setStyle(style);
        pen.setWidthF(2.0);
        s->setPen(pen);
        chart_->addSeries(s);
        s->attachAxis(ax), s->attachAxis(ay);
    };
    const auto& functions = sc.model.redundancy();
    for (const auto& f : functions) {
        add(
            QString::fromStdString(f.name),
            [&](int j) { return f.offset + f.coefficients.dot(t.q.col(j)); }, QColor(31, 119, 180),
            Qt::SolidLine);
        if (f.prescribed >= 0)
            add(
                QString::fromStdString(sc.model.joint(f.prescribed).name),
                [&](int j) { return t.q(f.prescribed, j); }, QColor(230, 140, 30), Qt::DashLine);
    }
    ax->setRange(0.0, t.duration);
    const double pad = std::max(1.0, 0.05 * (hi - lo));
    ay->setRange(lo - pad, hi + pad);
}

} // namespace maxload
