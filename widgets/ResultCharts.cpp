#include "ResultCharts.h"

#include "ChartAspect.h"

#include "ChartExport.h"
#include "TimeCursor.h"
#include "checks/ActiveSet.h"
#include "checks/Utilization.h"
#include "constraints/StabilityRows.h"
#include "dynamics/ConstrainedDynamics.h"
#include "kinematics/Kinematics.h"

#include <QCategoryAxis>
#include <QChart>
#include <QChartView>
#include <QFont>
#include <QGraphicsSimpleTextItem>
#include <QGridLayout>
#include <QLabel>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMouseEvent>
#include <QRubberBand>
#include <QScatterSeries>
#include <QToolTip>
#include <QVBoxLayout>
#include <QValueAxis>
#include <cmath>

namespace maxload {

namespace {
QChart* makeChart(const QString& title, const QString& xTitle, const QString& yTitle) {
    auto* c = new QChart;
    followPalette(c);
    c->setTitle(title);
    auto* ax = new QValueAxis;
    ax->setTitleText(xTitle);
    auto* ay = new QValueAxis;
    ay->setTitleText(yTitle);
    keepRoundTicks(ax);
    keepRoundTicks(ay);
    c->addAxis(ax, Qt::AlignBottom);
    c->addAxis(ay, Qt::AlignLeft);
    c->legend()->setAlignment(Qt::AlignBottom);
    c->setMargins(QMargins(4, 4, 4, 4));
    return c;
}

QLineSeries* addLine(QChart* c, const QString& name, const QList<QPointF>& pts, QColor color,
                     Qt::PenStyle style = Qt::SolidLine, qreal width = 2.0) {
    auto* s = new QLineSeries;
    s->setName(name);
    s->append(pts);
    QPen pen(color);
    pen.setStyle(style);
    pen.setWidthF(width);
    s->setPen(pen);
    c->addSeries(s);
    for (auto* a : c->axes()) s->attachAxis(a);
    QObject::connect(s, &QLineSeries::hovered, s, [s](const QPointF& p, bool on) {
        if (on)
            QToolTip::showText(QCursor::pos(), QStringLiteral("%1\nt = %2\n%3")
                                                   .arg(s->name())
                                                   .arg(p.x(), 0, 'g', 4)
                                                   .arg(p.y(), 0, 'g', 5));
    });
    return s;
}

void fitAxes(QChart* c) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (auto* s : c->series())
        for (const QPointF& p : static_cast<QXYSeries*>(s)->points()) {
            if (!std::isfinite(p.y())) continue;
            x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
            y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
        }
    if (x0 > x1) return;
    const double pad = std::max(1e-9, 0.05 * (y1 - y0));
    c->axes(Qt::Horizontal).front()->setRange(x0, x1);
    c->axes(Qt::Vertical).front()->setRange(y0 - pad, y1 + pad);
}

/// The smallest rectangle holding every finite point of the chart's series, 5 % wider each way.
QRectF paddedBounds(const QChart* c) {
    // (by hand: QRectF::united ignores a rectangle of no size, which one point is)
    double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
    for (auto* s : c->series())
        for (const QPointF& p : static_cast<QXYSeries*>(s)->points()) {
            if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
            x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
            y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
        }
    if (x0 > x1) return {-0.5, -0.5, 1, 1};
    const double pad = 0.05 * std::max({x1 - x0, y1 - y0, 0.1});
    return QRectF(QPointF(x0, y0), QPointF(x1, y1)).adjusted(-pad, -pad, pad, pad);
}

const QColor kIterate(148, 103, 189);  ///< an inspected LP's result or linearization point
const QColor kRejected(227, 119, 194); ///< an inspected LP's rejected candidate
const QColor kInitial(130, 130, 130), kOptimal(31, 119, 180), kWindow(214, 39, 40),
    kBase(44, 160, 44), kReserve(255, 127, 14);

/// Series added without a name (the second line of a pair) stay out of the legend.
void hideUnnamedLegendEntries(QChart* c) {
    for (auto* s : c->series())
        if (s->name().isEmpty())
            for (auto* m : c->legend()->markers(s)) m->setVisible(false);
}

QString unitOf(const Joint& J, const QString& rev, const QString& pri) {
    return J.type == JointType::Revolute ? rev : pri;
}
/// The same for actuator k (a wheel turns: N·m, rad/s).
QString unitOf(const RobotModel& model, int k, const QString& rev, const QString& pri) {
    return std::string(model.actuatorUnit(k)) == "N" ? pri : rev;
}
QString actuatorTitle(const RobotModel& model, int k) {
    return QString::fromStdString(model.actuatorName(k));
}
/// The actuators' speeds at every node of t (a rail's: the joints' rates), n_a x (m+1).
MatX actuatorSpeedsAlong(const RobotModel& model, const Trajectory& t) {
    MatX v(model.actuators().count(), t.points + 1);
    for (int j = 0; j <= t.points; ++j) v.col(j) = actuatorSpeeds(model, t.q.col(j), t.qd.col(j));
    return v;
}

/// A row of an actuator's active-set strip: its name, and the constraint (null: never active).
struct StripRow {
    QString label;
    const ActiveConstraint* c;
    QColor colour;
};

QColor activeColour(ActiveConstraint::Kind kind) {
    return kind == ActiveConstraint::Kind::Window       ? kWindow
           : kind == ActiveConstraint::Kind::JointLimit ? kReserve
                                                        : kBase;
}

/// Actuator k's rows: its window's upper and lower sides always, its joint's limits and its end
/// state's tolerance where active.
std::vector<StripRow> torqueStripRows(const Scenario& sc, const ActiveSet& set, int k) {
    const std::string subject = sc.model.actuatorName(k);
    const bool force = std::string(sc.model.actuatorUnit(k)) == "N";
    auto find = [&](ActiveConstraint::Kind kind, bool upper) -> const ActiveConstraint* {
        for (const ActiveConstraint& a : set.constraints)
            if (a.kind == kind && a.subject == subject && a.upper == upper) return &a;
        return nullptr;
    };
    using Kind = ActiveConstraint::Kind;
    std::vector<StripRow> rows;
    rows.push_back({force ? ResultCharts::tr("F max") : ResultCharts::tr("tau max"),
                    find(Kind::Window, true), kWindow});
    rows.push_back({force ? ResultCharts::tr("F min") : ResultCharts::tr("tau min"),
                    find(Kind::Window, false), kWindow});
    for (bool upper : {true, false})
        if (const ActiveConstraint* a = find(Kind::JointLimit, upper))
            rows.push_back(
                {upper ? ResultCharts::tr("q max") : ResultCharts::tr("q min"), a, kReserve});
    for (const ActiveConstraint& a : set.constraints) {
        if (a.kind != Kind::EndState || a.subject != subject) continue;
        const bool position = a.name.find("end position") != std::string::npos;
        rows.push_back({position
                            ? (a.upper ? ResultCharts::tr("q(T) +e") : ResultCharts::tr("q(T) -e"))
                            : (a.upper ? ResultCharts::tr("v(T) +e") : ResultCharts::tr("v(T) -e")),
                        &a, kBase});
    }
    return rows;
}

/// Keeps `strip`'s plot area under `chart`'s: the same left and right edges to a pixel (their
/// views share a grid column), so that a node of the strip sits under the same node of the
/// chart. By the strip's side margins: its own layout still sizes its row labels.
void alignTimeAxis(QChart* chart, QChart* strip) {
    auto align = [chart, strip] {
        const QRectF a = chart->plotArea(), b = strip->plotArea();
        if (a.width() <= 0 || b.width() <= 0) return;
        QMargins m = strip->margins();
        const int left = std::max(0, m.left() + int(std::lround(a.left() - b.left())));
        const int right = std::max(0, m.right() + int(std::lround(b.right() - a.right())));
        if (left == m.left() && right == m.right()) return;
        m.setLeft(left), m.setRight(right);
        strip->setMargins(m);
    };
    QObject::connect(chart, &QChart::plotAreaChanged, strip, align);
    QObject::connect(strip, &QChart::plotAreaChanged, strip, align);
}

/// A mark at each of `nodes` (time t(j) + shift), row `row` of a strip chart; hover names it.
QScatterSeries* addMarks(QChart* c, const QString& name, const std::vector<int>& nodes,
                         const Trajectory& t, double row, QColor colour, double shift = 0.0) {
    auto* marks = new QScatterSeries;
    marks->setName(name);
    marks->setMarkerSize(7);
    marks->setColor(colour);
    marks->setBorderColor(Qt::transparent);
    for (int j : nodes) marks->append(t.time(j) + shift, row);
    c->addSeries(marks);
    QObject::connect(marks, &QScatterSeries::hovered, marks, [marks](const QPointF& p, bool on) {
        if (on)
            QToolTip::showText(
                QCursor::pos(),
                QStringLiteral("%1\nt = %2 s").arg(marks->name()).arg(p.x(), 0, 'g', 4));
    });
    return marks;
}
} // namespace

ResultCharts::ResultCharts(QWidget* parent) : QTabWidget(parent) {
    // each page: one legend for its charts over them (sharedLegends), the charts in a grid
    auto page = [this](const QString& name, QGridLayout*& grid) {
        auto* w = new QWidget;
        auto* column = new QVBoxLayout(w);
        column->setContentsMargins(0, 0, 0, 0);
        column->setSpacing(0);
        auto* legend = new QLabel;
        legend->setObjectName("legend");
        legend->setWordWrap(true);
        legend->setTextFormat(Qt::RichText);
        legend->setContentsMargins(6, 3, 6, 1);
        legend->hide();
        column->addWidget(legend);
        auto* charts = new QWidget;
        grid = new QGridLayout(charts);
        grid->setContentsMargins(2, 2, 2, 2);
        column->addWidget(charts, 1);
        legends_.insert(w, legend);
        addTab(w, name);
        return w;
    };
    joints_ = page(tr("Joints (Fig. 4)"), jointsGrid_);
    path_ = page(tr("Path (Fig. 5)"), pathGrid_);
    torques_ = page(tr("Torques (Figs. 6-8)"), torquesGrid_);
    motors_ = page(tr("Motor lines (tau-qd)"), motorsGrid_);
    det_ = page(tr("det(J_a)"), detGrid_);
    clearance_ = page(tr("Clearance"), clearanceGrid_);
    tracking_ = page(tr("Closed loop"), trackingGrid_);
    stability_ = page(tr("Stability"), stabilityGrid_);
    utilization_ = page(tr("Utilization"), utilizationGrid_);
}

int ResultCharts::chartCount() const {
    return static_cast<int>(views_.size());
}

void ResultCharts::clearResult() {
    for (auto* v : views_) v->deleteLater();
    views_.clear();
    for (QLabel* legend : legends_) legend->clear(), legend->hide();
    strips_.clear();
    timeCharts_.clear();    // (their cursors go with them)
    iterateCharts_.clear(); // (their series go with their charts)
    iterate_.clear();
    delete noGeometry_;
    noGeometry_ = nullptr;
    delete noPolygon_;
    noPolygon_ = nullptr;
    delete trackingLabel_;
    trackingLabel_ = nullptr;
}

QChartView* ResultCharts::addChart(QGridLayout* grid, int row, int col, QChart* chart) {
    fitAxes(chart);
    auto* v = new QChartView(chart);
    v->setRenderHint(QPainter::Antialiasing);
    v->setRubberBand(QChartView::RectangleRubberBand);
    installChartContextMenu(v);
    grid->addWidget(v, row, col);
    views_.append(v);
    const auto x = chart->axes(Qt::Horizontal);
    if (!x.isEmpty() && x.front()->titleText() == tr("t [s]")) followTime(chart, v);
    return v;
}

void ResultCharts::followTime(QChart* c, QChartView* v) {
    timeCharts_.append(c);
    addTimeCursor(c);
    maxload::setTimeCursor(c, cursor_);
    v->viewport()->installEventFilter(this);
}

void ResultCharts::setTimeCursor(double t) {
    cursor_ = t;
    for (QChart* c : timeCharts_) maxload::setTimeCursor(c, t);
}

double ResultCharts::cursorX(const QChart* c) const {
    return timeCursorX(c);
}

/// A click on a chart over time (press and release within 4 px: a drag is the rubber band's
/// zoom) inside its plot area: that instant.
bool ResultCharts::eventFilter(QObject* watched, QEvent* e) {
    if (e->type() != QEvent::MouseButtonPress && e->type() != QEvent::MouseButtonRelease)
        return QTabWidget::eventFilter(watched, e);
    const auto* me = static_cast<QMouseEvent*>(e);
    if (me->button() != Qt::LeftButton) return false;
    const QPoint at = me->position().toPoint();
    if (e->type() == QEvent::MouseButtonPress) {
        pressAt_ = at;
        return false;
    }
    auto* view = qobject_cast<QChartView*>(watched->parent());
    if (!view || (at - pressAt_).manhattanLength() > 4) return false;
    QChart* c = view->chart();
    const QPointF local = c->mapFromScene(view->mapToScene(at));
    const auto* x = qobject_cast<QValueAxis*>(c->axes(Qt::Horizontal).front());
    const QRectF area = c->plotArea();
    if (!x || !area.contains(local) || area.width() <= 0) return false;
    emit timeClicked(x->min() + (x->max() - x->min()) * (local.x() - area.left()) / area.width());
    // a click, not a zoom: the rubber band the press began goes, its release is ours
    if (auto* band = view->findChild<QRubberBand*>()) band->hide();
    return true;
}

void ResultCharts::showResult(const Scenario& sc, const IlpResult& r) {
    clearResult();
    showJoints(sc, r);
    showPath(sc, r);
    showTorques(sc, r);
    showMotorLines(sc, r);
    showTracking(sc, r);
    showSingularity(sc, r);
    showClearance(sc, r);
    showStability(sc, r);
    showUtilization(sc, r);
    shareLegends();
}

namespace {
/// A series' line as a legend draws it: its colour, and its pen's dashes in box-drawing
/// characters (a scatter series: a dot).
QString legendSample(const QAbstractSeries* s) {
    QColor colour;
    QString glyphs;
    if (const auto* sc = qobject_cast<const QScatterSeries*>(s)) {
        colour = sc->color(), glyphs = QStringLiteral("\u25cf");
    } else if (const auto* line = qobject_cast<const QLineSeries*>(s)) {
        colour = line->pen().color();
        switch (line->pen().style()) {
        case Qt::DashLine:
            glyphs = QStringLiteral("\u2501 \u2501");
            break;
        case Qt::DotLine:
            glyphs = QStringLiteral("\u2509\u2509\u2509");
            break;
        case Qt::DashDotLine:
            glyphs = QStringLiteral("\u2501\u00b7\u2501");
            break;
        default:
            glyphs = QStringLiteral("\u2501\u2501\u2501");
            break;
        }
    } else {
        return {};
    }
    return QStringLiteral("<span style=\"color:%1; font-weight:bold\">%2</span>")
        .arg(colour.name(), glyphs);
}
} // namespace

/// One legend per tab over its charts, every named series once, in full: the charts' own
/// legends hidden (a quarter-wide chart elided four entries to "tau_..."); wraps to the page's
/// width. Called when the series change.
void ResultCharts::shareLegends() {
    for (auto it = legends_.begin(); it != legends_.end(); ++it) {
        QStringList entries, seen;
        for (QChartView* v : it.key()->findChildren<QChartView*>()) {
            if (!views_.contains(v)) continue; // (the last result's, deleted later)
            QChart* c = v->chart();
            if (!c->property("sharedLegend").toBool()) {
                if (!c->legend()->isVisible()) continue; // (a strip: its rows are named)
                c->setProperty("sharedLegend", true);
                c->legend()->hide();
            }
            for (QAbstractSeries* s : c->series()) {
                const QString name = s->name(), sample = legendSample(s);
                if (name.isEmpty() || sample.isEmpty() || seen.contains(name)) continue;
                seen.append(name);
                entries.append(
                    QStringLiteral("<span style=\"white-space:nowrap\">%1&nbsp;%2</span>")
                        .arg(sample, name.toHtmlEscaped()));
            }
        }
        it.value()->setText(entries.join(QStringLiteral(" &nbsp;&nbsp; ")));
        it.value()->setVisible(!entries.isEmpty());
        it.value()->setProperty("entries", seen);
    }
}

/// The constraints the result holds with equality over time (checks/ActiveSet.h), a row each,
/// a mark at every node where it is active, on the utilization chart's time axis.
void ResultCharts::showActiveSet(const Scenario& sc, const IlpResult& r) {
    const Trajectory& t = r.optimal;
    const ActiveSet set = activeSet(sc, t, r.clearance, r.initial);
    auto* c = makeChart(tr("Active constraints: held with equality (within 1e-6)"), tr("t [s]"),
                        QString());
    c->legend()->hide();
    // row k + 1 from the top for the k-th constraint met first: the categories (k - 0.5, k + 0.5]
    // from the bottom up
    auto* rows = new QCategoryAxis;
    const int n = int(set.constraints.size());
    rows->setStartValue(0.5);
    // (the names in the interface's words: the core's are its report's)
    auto label = [this](const ActiveConstraint& a) {
        const QString subject = QString::fromStdString(a.subject);
        switch (a.kind) {
        case ActiveConstraint::Kind::Window:
            return a.upper ? tr("%1 torque window (upper)").arg(subject)
                           : tr("%1 torque window (lower)").arg(subject);
        case ActiveConstraint::Kind::JointLimit:
            return a.upper ? tr("%1 joint limit (upper)").arg(subject)
                           : tr("%1 joint limit (lower)").arg(subject);
        case ActiveConstraint::Kind::EndState: {
            const bool position = a.name.find("end position") != std::string::npos;
            if (subject.isEmpty())
                return position ? tr("end positions (e = 0)") : tr("end velocities (e = 0)");
            if (position)
                return a.upper ? tr("%1 end position (upper)").arg(subject)
                               : tr("%1 end position (lower)").arg(subject);
            return a.upper ? tr("%1 end velocity (upper)").arg(subject)
                           : tr("%1 end velocity (lower)").arg(subject);
        }
        case ActiveConstraint::Kind::Clearance:
            break;
        }
        return subject.isEmpty() ? tr("clearance between the nodes")
                                 : tr("clearance %1").arg(subject);
    };
    for (int row = 1; row <= n; ++row)
        rows->append(label(set.constraints[size_t(n - row)]), row + 0.5);
    for (int k = 0; k < n; ++k) {
        const ActiveConstraint& a = set.constraints[size_t(k)];
        // (between the nodes: the clearance's interval, marked at its middle)
        const double shift = a.name.rfind("clearance between", 0) == 0 ? 0.5 * t.h() : 0.0;
        addMarks(c, label(a), a.nodes, t, n - k, activeColour(a.kind), shift);
    }
    c->removeAxis(c->axes(Qt::Vertical).front());
    c->addAxis(rows, Qt::AlignLeft);
    for (auto* s : c->series())
        for (auto* a : c->axes()) s->attachAxis(a);
    addChart(utilizationGrid_, 1, 0, c);
    c->axes(Qt::Horizontal).front()->setRange(0, t.duration);
    rows->setRange(0.5, n + 0.5);
    // (the utilization chart first; the strip a line per constraint)
    utilizationGrid_->setRowStretch(0, 6);
    utilizationGrid_->setRowStretch(1, 2 + std::min(n, 8) / 2);
}

/// Each motor's share of its torque-speed window over time, |tau + K2 qd| / K1 in % at the
/// control nodes (checks/Utilization.h), with the plan's limit (1 - reserve) and 99 %; a
/// prescribed joint dashed, its line held to 110 % on an axis to 120 % (a prescribed joint that
/// needs more says its peak in its name).
void ResultCharts::showUtilization(const Scenario& sc, const IlpResult& r) {
    const Trajectory& t = r.optimal;
    if (t.tau.cols() == 0) return;
    auto* c = makeChart(tr("Motor utilization: |tau + K2 qd| / K1"), tr("t [s]"), tr("share [%]"));
    const QColor colours[] = {QColor(31, 119, 180), QColor(44, 160, 44),   QColor(148, 103, 189),
                              QColor(140, 86, 75),  QColor(227, 119, 194), QColor(23, 190, 207),
                              QColor(188, 189, 34), QColor(127, 127, 127)};
    int n = 0;
    for (const ActuatorUtilization& a : utilization(sc, t).actuators) {
        QList<QPointF> pts;
        for (size_t j = 0; j < a.share.size(); ++j)
            pts.append(QPointF(t.time(int(j)), 100 * std::min(a.share[j], 1.1)));
        QString name = QString::fromStdString(a.name);
        if (!a.limited)
            name += a.beyondMotor() ? tr(" (prescribed, peak %1 %)").arg(100 * a.peak, 0, 'f', 0)
                                    : tr(" (prescribed)");
        addLine(c, name, pts, colours[n++ % 8], a.limited ? Qt::SolidLine : Qt::DashLine);
    }
    const double limit = 100 * (1 - sc.task.torqueReserve);
    addLine(c, tr("plan's limit"), {QPointF(0, limit), QPointF(t.duration, limit)}, kReserve,
            Qt::DashLine, 1);
    addLine(c, tr("99 %"), {QPointF(0, 99), QPointF(t.duration, 99)}, kWindow, Qt::DotLine, 1);
    addChart(utilizationGrid_, 0, 0, c);
    showActiveSet(sc, r);
    // (fitAxes would follow an overload): 0 to 120 % in steps of 20
    auto* y = static_cast<QValueAxis*>(c->axes(Qt::Vertical).front());
    y->setRange(0, 120); // (ticks every 20 %)
}

/// The ZMP's margin inside the support polygon over time (initial and optimal, with the
/// margin the rows keep and the polygon's edge), and its trace in the base frame over the
/// polygon; or what gives a scene a polygon.
void ResultCharts::showStability(const Scenario& sc, const IlpResult& r) {
    const Trajectory &a = r.initial, &b = r.optimal;
    // the optimal trajectory's, as the solve's checks found it
    const StabilityReport sa = stabilityAlong(sc, a, 20, false);
    const StabilityReport& sb = r.stability;
    if (!sb.known) {
        auto* label = new QLabel(tr("No support polygon: a differential-drive base has one from "
                                    "its wheel and caster contacts; for a rail or a fixed base "
                                    "give \"stability.polygon\" (docs/scene-format.md)."));
        label->setAlignment(Qt::AlignCenter);
        label->setWordWrap(true);
        noPolygon_ = label;
        stabilityGrid_->addWidget(noPolygon_, 0, 0);
        return;
    }
    auto* c =
        makeChart(tr("ZMP's margin inside the support polygon"), tr("t [s]"), tr("margin [m]"));
    auto margins = [](const StabilityReport& s, const Trajectory& t) {
        QList<QPointF> pts;
        for (size_t j = 0; j < s.margin.size(); ++j)
            if (std::isfinite(s.margin[j])) pts.append(QPointF(t.time(int(j)), s.margin[j]));
        return pts;
    };
    addLine(c, tr("initial"), margins(sa, a), kInitial, Qt::DashLine);
    addLine(c, tr("optimal"), margins(sb, b), kOptimal);
    if (sc.stability.enabled)
        addLine(c, tr("margin kept = %1 m").arg(sc.stability.margin),
                {QPointF(0, sc.stability.margin), QPointF(b.duration, sc.stability.margin)},
                kReserve, Qt::DashLine, 1.5);
    addLine(c, tr("edge (tips over below)"), {QPointF(0, 0), QPointF(b.duration, 0)}, kWindow,
            Qt::DotLine, 1.5);
    addChart(stabilityGrid_, 0, 0, c);
    // the ZMP in the base frame: the polygon does not move there
    auto* cp = makeChart(tr("ZMP over the support polygon (base frame, top view)"), tr("x [m]"),
                         tr("y [m]"));
    QList<QPointF> poly;
    for (const auto& v : basePolygon(sc)) poly.append(QPointF(v.x(), v.y()));
    if (!poly.isEmpty()) poly.append(poly.front());
    addLine(cp, tr("support polygon"), poly, QColor(60, 60, 60), Qt::SolidLine, 2.0);
    auto inBase = [&](const StabilityReport& s, const Trajectory& t) {
        QList<QPointF> pts;
        for (size_t j = 0; j < s.zmp.size(); ++j) {
            if (!s.zmp[j].allFinite()) continue; // the floor would pull: no ZMP
            const Eigen::Vector2d p = baseFloorPose(sc, t.q.col(int(j))).toBase(s.zmp[j]);
            pts.append(QPointF(p.x(), p.y()));
        }
        return pts;
    };
    addLine(cp, tr("ZMP, initial"), inBase(sa, a), kInitial, Qt::DashLine);
    addLine(cp, tr("ZMP, optimal"), inBase(sb, b), kOptimal);
    addChart(stabilityGrid_, 0, 1, cp);
    keepEqualAspect(cp, paddedBounds(cp)); // the polygon as it is on the floor
}

namespace {
QList<QPointF> timeSeries(const Trajectory& t, const MatX& M, int row) {
    QList<QPointF> pts;
    for (int j = 0; j <= t.points; ++j) pts.append(QPointF(t.time(j), M(row, j)));
    return pts;
}
} // namespace

/// Fig. 4: positions and velocities, initial beside optimal.
void ResultCharts::showJoints(const Scenario& sc, const IlpResult& r) {
    const RobotModel& model = sc.model;
    const Trajectory &a = r.initial, &b = r.optimal;
    for (int i = 0; i < model.dof(); ++i) {
        const Joint& J = model.joint(i);
        const QString name = QString::fromStdString(J.name);
        auto* cq = makeChart(name, tr("t [s]"), unitOf(J, tr("q [rad]"), tr("q [m]")));
        addLine(cq, tr("initial"), timeSeries(a, a.q, i), kInitial, Qt::DashLine);
        addLine(cq, tr("optimal"), timeSeries(b, b.q, i), kOptimal);
        addChart(jointsGrid_, 0, i, cq);
        iterateCharts_.append({cq, i, IterateChart::Position});
        auto* cv = makeChart(name, tr("t [s]"), unitOf(J, tr("qd [rad/s]"), tr("qd [m/s]")));
        addLine(cv, tr("initial"), timeSeries(a, a.qd, i), kInitial, Qt::DashLine);
        addLine(cv, tr("optimal"), timeSeries(b, b.qd, i), kOptimal);
        addChart(jointsGrid_, 1, i, cv);
        iterateCharts_.append({cv, i, IterateChart::Velocity});
    }
}

void ResultCharts::showIterates(const Scenario& sc, const QList<IterateOverlay>& shown) {
    for (QLineSeries* s : iterate_) {
        if (auto* c = s->chart()) c->removeSeries(s);
        delete s;
    }
    iterate_.clear();
    for (const IterateOverlay& o : shown) {
        const Trajectory* t = o.trajectory.get();
        if (!t) continue;
        const QColor colour = o.rejected ? kRejected : kIterate;
        const Qt::PenStyle style = o.rejected ? Qt::DotLine : Qt::DashDotLine;
        for (const IterateChart& ic : iterateCharts_) {
            QList<QPointF> pts;
            if (ic.kind == IterateChart::ToolPath) {
                if (t->q.rows() != sc.model.dof()) continue;
                for (int j = 0; j <= t->points; ++j) {
                    const Vec3 p = toolPosition(sc.model, t->q.col(j));
                    pts.append(QPointF(p.x(), p.y()));
                }
            } else if (ic.kind == IterateChart::Torque) {
                if (ic.row >= t->tau.rows()) continue;
                for (int j = 0; j < t->tau.cols(); ++j) {
                    pts.append(QPointF(t->time(j), t->tau(ic.row, j)));
                    if (t->transcription == Transcription::Euler) // held over the interval
                        pts.append(QPointF(t->time(j + 1), t->tau(ic.row, j)));
                }
            } else {
                const MatX& M = ic.kind == IterateChart::Position ? t->q : t->qd;
                if (ic.row >= M.rows()) continue;
                pts = timeSeries(*t, M, ic.row);
            }
            QLineSeries* line =
                addLine(ic.chart, o.label.isEmpty() ? o.name : o.label, pts, colour, style, 1.5);
            iterate_.append(line);
        }
    }
    shareLegends();
}

/// Fig. 5: the load's path (top view) with the base path, and the tool's height.
void ResultCharts::showPath(const Scenario& sc, const IlpResult& r) {
    const RobotModel& model = sc.model;
    const Trajectory &a = r.initial, &b = r.optimal;
    auto* c = makeChart(tr("Tool path, top view"), tr("x [m]"), tr("y [m]"));
    auto path = [&](const Trajectory& t) {
        QList<QPointF> pts;
        for (int j = 0; j <= t.points; ++j) {
            const Vec3 p = toolPosition(model, t.q.col(j));
            pts.append(QPointF(p.x(), p.y()));
        }
        return pts;
    };
    addLine(c, tr("load, initial"), path(a), kInitial, Qt::DashLine);
    addLine(c, tr("load, optimal"), path(b), kOptimal);
    iterateCharts_.append({c, 0, IterateChart::ToolPath});
    // the base: where its last joint's frame (the carriage) goes
    if (!model.base().joints.empty()) {
        const int carriage = model.base().joints.back();
        QList<QPointF> pts;
        for (int j = 0; j <= b.points; ++j) {
            const Vec3 p =
                jointFrames(model, b.q.col(j))[static_cast<size_t>(carriage)].translation();
            pts.append(QPointF(p.x(), p.y()));
        }
        addLine(c, tr("base, optimal"), pts, kBase);
    }
    addChart(pathGrid_, 0, 0, c);
    auto* cz = makeChart(tr("Tool height"), tr("t [s]"), tr("z [m]"));
    auto zs = [&](const Trajectory& t) {
        QList<QPointF> pts;
        for (int j = 0; j <= t.points; ++j)
            pts.append(QPointF(t.time(j), toolPosition(model, t.q.col(j)).z()));
        return pts;
    };
    addLine(cz, tr("initial"), zs(a), kInitial, Qt::DashLine);
    addLine(cz, tr("optimal"), zs(b), kOptimal);
    addChart(pathGrid_, 0, 1, cz);
}

/// det(J_a) over time with the near-singularity band.
void ResultCharts::showSingularity(const Scenario& sc, const IlpResult& r) {
    const Trajectory &a = r.initial, &b = r.optimal;
    auto* c = makeChart(tr("det(J_a) over time"), tr("t [s]"), tr("det(J_a)"));
    auto dets = [&](const SingularityReport& s, const Trajectory& t) {
        QList<QPointF> pts;
        for (int j = 0; j <= t.points; ++j) pts.append(QPointF(t.time(j), s.detJa(j)));
        return pts;
    };
    addLine(c, tr("initial"), dets(r.initialSingularities, a), kInitial, Qt::DashLine);
    addLine(c, tr("optimal"), dets(r.singularities, b), kOptimal);
    const double th = sc.solver.singularityThreshold;
    addLine(c, tr("+threshold"), {QPointF(0, th), QPointF(b.duration, th)}, kWindow, Qt::DotLine,
            1);
    addLine(c, tr("-threshold"), {QPointF(0, -th), QPointF(b.duration, -th)}, kWindow, Qt::DotLine,
            1);
    addChart(detGrid_, 0, 0, c);
}

/// The clearance over time (the report's fine grid: 20 points per interval) against d_min, or
/// what to do to have one.
void ResultCharts::showClearance(const Scenario& sc, const IlpResult& r) {
    const Trajectory &a = r.initial, &b = r.optimal;
    if (r.clearance.fine.empty()) {
        auto* label = new QLabel(tr("The scene has no \"geometry\" section: no collision bodies "
                                    "to check. Add obstacles in the Obstacles editor."));
        label->setAlignment(Qt::AlignCenter);
        noGeometry_ = label;
        clearanceGrid_->addWidget(noGeometry_, 0, 0);
    } else {
        auto* c = makeChart(tr("Clearance: smallest distance of the checked pairs"), tr("t [s]"),
                            tr("distance [m]"));
        auto fine = [](const ClearanceReport& rep, const Trajectory& t) {
            QList<QPointF> pts;
            for (size_t i = 0; i < rep.fine.size(); ++i)
                if (std::isfinite(rep.fine[i]))
                    pts.append(QPointF(t.h() * double(i) / kFineGrid, rep.fine[i]));
            return pts;
        };
        addLine(c, tr("initial"), fine(r.initialClearance, a), kInitial, Qt::DashLine);
        addLine(c, tr("optimal"), fine(r.clearance, b), kOptimal);
        const double dMin = sc.geometry.clearance;
        addLine(c, tr("d_min = %1 m").arg(dMin), {QPointF(0, dMin), QPointF(b.duration, dMin)},
                kWindow, Qt::DashLine, 1.5);
        addLine(c, tr("contact"), {QPointF(0, 0), QPointF(b.duration, 0)}, QColor(60, 60, 60),
                Qt::DotLine, 1);
        addChart(clearanceGrid_, 0, 0, c);
        c->axes(Qt::Vertical).front()->setProperty("tickCount", 7);
        static_cast<QValueAxis*>(c->axes(Qt::Vertical).front())->applyNiceNumbers();
    }
}

void ResultCharts::showTorques(const Scenario& sc, const IlpResult& r) {
    // Figs. 6-8: torque against the torque-speed window (the motor's, and the plan's less the
    // reserve), the controls drawn as the transcription interpolates them
    const Trajectory& b = r.optimal;
    const double reserve = sc.task.torqueReserve;
    const MatX speed = actuatorSpeedsAlong(sc.model, b);
    const ActiveSet set = activeSet(sc, b, r.clearance, r.initial);
    int col = 0;
    for (int i : limitedActuators(sc)) {
        auto* c = makeChart(actuatorTitle(sc.model, i), tr("t [s]"),
                            unitOf(sc.model, i, tr("tau [N·m]"), tr("force [N]")));
        QList<QPointF> tau, lo, hi, loPlan, hiPlan;
        for (int j = 0; j < b.tau.cols(); ++j) {
            tau.append(QPointF(b.time(j), b.tau(i, j)));
            if (b.transcription == Transcription::Euler) // held over the interval
                tau.append(QPointF(b.time(j + 1), b.tau(i, j)));
        }
        for (int j = 0; j <= b.points; ++j) {
            const TorqueWindow motor = motorWindow(sc, i, speed(i, j)),
                               plan = planWindow(sc, i, speed(i, j));
            lo.append(QPointF(b.time(j), motor.lower));
            hi.append(QPointF(b.time(j), motor.upper));
            loPlan.append(QPointF(b.time(j), plan.lower));
            hiPlan.append(QPointF(b.time(j), plan.upper));
        }
        addLine(c, tr("tau_max"), hi, kWindow, Qt::DashLine, 1.5);
        addLine(c, tr("tau_min"), lo, kWindow, Qt::DotLine, 1.5);
        if (reserve > 0) {
            const QString pct = QString::number(100 * reserve, 'g', 3);
            addLine(c, tr("plan's window (%1 % reserve)").arg(pct), hiPlan, kReserve, Qt::DashLine,
                    1.0);
            addLine(c, QString(), loPlan, kReserve, Qt::DashLine, 1.0);
        }
        addLine(c, tr("optimal"), tau, kOptimal);
        hideUnnamedLegendEntries(c);
        addChart(torquesGrid_, 2 * (col / 2), col % 2, c);
        iterateCharts_.append({c, i, IterateChart::Torque});
        addTorqueStrip(sc, r, set, i, c, 2 * (col / 2) + 1, col % 2);
        torquesGrid_->setRowStretch(2 * (col / 2), 1);
        ++col;
    }
}

/// Under actuator k's torque chart, on its time axis: the nodes where its window's upper or
/// lower side is active (always both rows), and, where they are active, its joint's limits and
/// its end state's tolerance (checks/ActiveSet.h).
void ResultCharts::addTorqueStrip(const Scenario& sc, const IlpResult& r, const ActiveSet& set,
                                  int k, QChart* chart, int row, int col) {
    const Trajectory& t = r.optimal;
    const std::string subject = sc.model.actuatorName(k);
    const std::vector<StripRow> rows = torqueStripRows(sc, set, k);
    auto* strip = new QChart;
    followPalette(strip);
    strip->legend()->hide();
    strip->setMargins(QMargins(0, 4, 0, 4));
    auto* time = new QValueAxis;
    time->setRange(0, t.duration);
    time->setLabelsVisible(false);
    // the rows on a hidden axis, named by text items left of the plot area: a category axis
    // elides its names in a strip this low (it gives each a third of the height or less)
    auto* rowAxis = new QValueAxis;
    const int n = int(rows.size());
    rowAxis->setRange(0.5, n + 0.5);
    rowAxis->setVisible(false);
    strip->addAxis(time, Qt::AlignBottom);
    strip->addAxis(rowAxis, Qt::AlignLeft);
    QFont small = time->labelsFont();
    small.setPointSizeF(0.85 * small.pointSizeF());
    std::vector<std::pair<QGraphicsSimpleTextItem*, QScatterSeries*>> names;
    for (int k2 = 0; k2 < n; ++k2) {
        const StripRow& w = rows[size_t(k2)];
        const QString name = QString::fromStdString(subject) + ": " + w.label;
        QScatterSeries* marks =
            addMarks(strip, name, w.c ? w.c->nodes : std::vector<int>{}, t, n - k2, w.colour);
        marks->attachAxis(time);
        marks->attachAxis(rowAxis);
        auto* text = new QGraphicsSimpleTextItem(w.label, strip);
        text->setFont(small);
        text->setBrush(time->labelsBrush());
        names.emplace_back(text, marks);
    }
    connect(strip, &QChart::plotAreaChanged, strip, [strip, names, n](const QRectF& area) {
        for (int k2 = 0; k2 < n; ++k2) {
            auto [text, marks] = names[size_t(k2)];
            const QPointF at = strip->mapToPosition(QPointF(0, n - k2), marks);
            const QRectF box = text->boundingRect();
            text->setPos(area.left() - box.width() - 6, at.y() - box.height() / 2);
        }
    });
    auto* v = new QChartView(strip);
    v->setRenderHint(QPainter::Antialiasing);
    v->setFixedHeight(20 * n + 16);
    torquesGrid_->addWidget(v, row, col);
    views_.append(v);
    strips_.append(v);
    followTime(strip, v);
    // the torque chart's time axis, once fitted: the same range and grid
    keepRoundTicks(time);
    if (auto* x = qobject_cast<QValueAxis*>(chart->axes(Qt::Horizontal).front())) {
        time->setRange(x->min(), x->max());
        connect(x, &QValueAxis::rangeChanged, time,
                [time](qreal a, qreal b) { time->setRange(a, b); });
    }
    alignTimeAxis(chart, strip);
}

void ResultCharts::showMotorLines(const Scenario& sc, const IlpResult& r) {
    // each joint's operating points on the tau-qd plane against its two motor lines (eqs. 36-37)
    const Trajectory& a = r.initial;
    const Trajectory& b = r.optimal;
    const double reserve = sc.task.torqueReserve;
    const MatX speedA = actuatorSpeedsAlong(sc.model, a), speedB = actuatorSpeedsAlong(sc.model, b);
    int col = 0;
    for (int i : limitedActuators(sc)) {
        auto* c = makeChart(actuatorTitle(sc.model, i),
                            unitOf(sc.model, i, tr("qd [rad/s]"), tr("qd [m/s]")),
                            unitOf(sc.model, i, tr("tau [N·m]"), tr("force [N]")));
        double q0 = 0, q1 = 0;
        for (int j = 0; j <= b.points; ++j)
            q0 = std::min(q0, speedB(i, j)), q1 = std::max(q1, speedB(i, j));
        const double pad = std::max(0.1, 0.1 * (q1 - q0));
        q0 -= pad, q1 += pad;
        const TorqueWindow motor0 = motorWindow(sc, i, q0), motor1 = motorWindow(sc, i, q1),
                           plan0 = planWindow(sc, i, q0), plan1 = planWindow(sc, i, q1);
        addLine(c, tr("tau_max = K1 - K2 qd"),
                {QPointF(q0, motor0.upper), QPointF(q1, motor1.upper)}, kWindow, Qt::DashLine, 1.5);
        addLine(c, tr("tau_min = -K1 - K2 qd"),
                {QPointF(q0, motor0.lower), QPointF(q1, motor1.lower)}, kWindow, Qt::DotLine, 1.5);
        if (reserve > 0) {
            addLine(c, tr("less the reserve"), {QPointF(q0, plan0.upper), QPointF(q1, plan1.upper)},
                    kReserve, Qt::DashLine, 1.0);
            addLine(c, QString(), {QPointF(q0, plan0.lower), QPointF(q1, plan1.lower)}, kReserve,
                    Qt::DashLine, 1.0);
        }
        auto addPoints = [&](const Trajectory& t, const MatX& speed, const QString& name,
                             QColor color) {
            auto* s = new QScatterSeries;
            s->setName(name);
            s->setMarkerSize(6);
            s->setColor(color);
            s->setBorderColor(color);
            for (int j = 0; j < t.tau.cols(); ++j) s->append(speed(i, j), t.tau(i, j));
            c->addSeries(s);
            for (auto* ax : c->axes()) s->attachAxis(ax);
        };
        addPoints(a, speedA, tr("initial"), kInitial);
        addPoints(b, speedB, tr("optimal"), kOptimal);
        hideUnnamedLegendEntries(c);
        addChart(motorsGrid_, col / 2, col % 2, c);
        ++col;
    }
}

void ResultCharts::showTracking(const Scenario& sc, const IlpResult& r) {
    // the closed-loop execution check: deviation from the plan, the two tool paths, and where
    // each motor's torque was clipped
    const TrackingReport& t = r.tracking;
    if (!t.ran || t.time.empty()) return;
    const QString verdict =
        t.executable
            ? tr("Executable: a computed-torque PD controller (%1 rad/s, zeta %2) keeps the tool "
                 "within %3 mm of the plan (tolerance %4 mm) with the motors' full windows.")
            : tr("NOT executable: under a computed-torque PD controller (%1 rad/s, zeta %2) the "
                 "tool strays up to %3 mm from the plan (tolerance %4 mm).");
    auto* label = new QLabel(verdict.arg(t.naturalFrequency)
                                 .arg(t.damping)
                                 .arg(1e3 * t.maxDeviation, 0, 'g', 3)
                                 .arg(1e3 * t.tolerance, 0, 'g', 3));
    label->setWordWrap(true);
    label->setStyleSheet(t.executable ? "color: #1a7f37; font-weight: bold;"
                                      : "color: #c62828; font-weight: bold;");
    trackingGrid_->addWidget(label, 0, 0, 1, 2);
    trackingLabel_ = label; // deleted by clearResult, like the charts

    QList<QPointF> dev, planned, executed;
    const size_t n = t.time.size();
    for (size_t k = 0; k < n; ++k) {
        const double d = (t.executedTool[k] - t.plannedTool[k]).norm();
        if (std::isfinite(d)) dev.append(QPointF(t.time[k], 1e3 * d));
        planned.append(QPointF(t.plannedTool[k].x(), t.plannedTool[k].y()));
        if (t.executedTool[k].allFinite())
            executed.append(QPointF(t.executedTool[k].x(), t.executedTool[k].y()));
    }
    auto* cd = makeChart(tr("Tool deviation from the plan"), tr("t [s]"), tr("deviation [mm]"));
    addLine(cd, tr("executed - planned"), dev, kOptimal);
    addLine(cd, tr("tolerance %1 mm").arg(1e3 * t.tolerance, 0, 'g', 3),
            {QPointF(0, 1e3 * t.tolerance), QPointF(r.optimal.duration, 1e3 * t.tolerance)},
            kWindow, Qt::DashLine, 1.5);
    addChart(trackingGrid_, 1, 0, cd);
    cd->axes(Qt::Vertical).front()->setMin(0.0); // a distance

    auto* cp = makeChart(tr("Tool path, top view: planned and executed"), tr("x [m]"), tr("y [m]"));
    addLine(cp, tr("executed"), executed, kOptimal, Qt::SolidLine, 3.0);
    addLine(cp, tr("planned"), planned, QColor(20, 20, 20), Qt::DashLine, 1.2); // on top
    addChart(trackingGrid_, 1, 1, cp);

    // clipped stretches: one row per limited joint, a mark at every clipped RK4 step
    auto* cc = makeChart(tr("Clipped torque (motor at its full window)"), tr("t [s]"), tr("joint"));
    const auto joints = limitedActuators(sc);
    for (size_t row = 0; row < joints.size(); ++row) {
        const int i = joints[row];
        auto* s = new QScatterSeries;
        const double share = t.saturatedFractionPerActuator[static_cast<size_t>(i)];
        s->setName(
            QString("%1 (%2 %)").arg(actuatorTitle(sc.model, i)).arg(100 * share, 0, 'f', 1));
        s->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
        s->setMarkerSize(5);
        s->setColor(share > 0 ? kWindow : kInitial);
        s->setBorderColor(Qt::transparent);
        const auto& clipped = t.clipped[static_cast<size_t>(i)];
        for (size_t k = 0; k < clipped.size() && k < n; ++k)
            if (clipped[k]) s->append(t.time[k], double(row));
        cc->addSeries(s);
        for (auto* ax : cc->axes()) s->attachAxis(ax);
    }
    // the joints by name on the vertical axis
    auto* names = new QCategoryAxis;
    names->setLabelsPosition(QCategoryAxis::AxisLabelsPositionOnValue);
    QFont small = names->labelsFont();
    small.setPointSizeF(0.85 * small.pointSizeF());
    names->setLabelsFont(small);
    for (size_t row = 0; row < joints.size(); ++row)
        names->append(actuatorTitle(sc.model, joints[row]), double(row));
    names->setRange(-0.5, double(joints.size()) - 0.5);
    QAbstractAxis* old = cc->axes(Qt::Vertical).front();
    cc->removeAxis(old);
    delete old;
    cc->addAxis(names, Qt::AlignLeft);
    for (auto* s : cc->series()) s->attachAxis(names);
    addChart(trackingGrid_, 2, 0, cc);
    cc->axes(Qt::Horizontal).front()->setRange(0, r.optimal.duration);
    names->setRange(-0.5, double(joints.size()) - 0.5);
}

} // namespace maxload
