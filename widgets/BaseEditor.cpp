#include "BaseEditor.h"

#include "ChartAspect.h"
#include "ChartExport.h"
#include "SceneDocument.h"
#include "SceneEditor.h"
#include "dynamics/GroundReaction.h"
#include "scene/BaseConversion.h"
#include "scene/SceneLoader.h"
#include "trajectory/InitialTrajectory.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegendMarker>
#include <QLineEdit>
#include <QLineSeries>
#include <QPushButton>
#include <QScatterSeries>
#include <QScrollArea>
#include <QStandardItemModel>
#include <QTableWidget>
#include <QTextDocument>
#include <QVBoxLayout>
#include <QValueAxis>
#include <cmath>
#include <optional>

namespace maxload {

namespace {

struct FieldSpec {
    const char* section;
    const char* key;
    const char* subkey; ///< the wheel motor's K1 / K2, else null
    const char* label;
    const char* unit;
    const char* tip;
};
const FieldSpec kFields[BaseEditor::FieldCount] = {
    {"base", "wheel_radius", nullptr, "Wheel radius r", "m", "each driven wheel's radius, > 0"},
    {"base", "track_width", nullptr, "Track width b", "m",
     "the distance between the two wheels' floor contacts, > 0"},
    {"base", "axle_offset", nullptr, "Axle offset d", "m",
     "how far the axle's midpoint lies behind the reference point (x_b, y_b); the no-slip row "
     "is -x' sin(phi) + y' cos(phi) - d phi' = 0"},
    {"base", "wheel_inertia", nullptr, "Wheel inertia I_w", "kg·m²",
     "each wheel's spin inertia with its motor's rotor, >= 0"},
    {"base", "wheel_motor", "K1", "Wheel motor K1", "N·m",
     "stall torque of each wheel's motor (both wheels share it)"},
    {"base", "wheel_motor", "K2", "Wheel motor K2", "N·m·s/rad",
     "slope of the wheel motor's torque-speed line, on the wheel's speed"},
    {"base", "slip_tolerance", nullptr, "Slip tolerance", "m/s",
     "the no-slip rows between the nodes hold the lateral speed within this; null: no rows "
     "between the nodes (the constraint still holds at them)"},
    {"stability", "margin", nullptr, "Margin", "m",
     "the support polygon shrunk by this on every side: the ZMP keeps this far from each edge"},
    {"stability", "floor_height", nullptr, "Floor height", "m",
     "z of the floor the robot stands on (the ZMP is taken in this plane)"},
};

/// The JSON pointer of the value under `keys` (and an index or two below it).
std::string pointerOf(const QStringList& keys, std::initializer_list<int> below = {}) {
    std::string p; // (appended piecewise: GCC 12's -Wrestrict false positive, bug 105651)
    for (const auto& k : keys) p.append(1, '/').append(k.toStdString());
    for (int i : below) p.append(1, '/').append(std::to_string(i));
    return p;
}

/// The dotted name of a field, for the undo stack.
QString dotted(const QStringList& keys) {
    return keys.join('.');
}

/// A typed value as the scene takes it: JSON where it parses (numbers, null), else a string
/// (an expression such as "0.5/2").
Json typedValue(const QString& text, const std::string& pointer) {
    try {
        return parseSceneValue(text.toStdString(), pointer);
    } catch (const Json::parse_error&) {
        return text.toStdString();
    }
}

/// The value under `keys` in doc, created as objects along the way; a new stability section
/// starts with its rows off (the loader requires "enabled").
Json& valueAt(Json& doc, const QStringList& keys) {
    Json* node = &doc;
    for (int k = 0; k < keys.size(); ++k) {
        const std::string key = keys[k].toStdString();
        if (!node->is_object()) *node = Json::object();
        if (k == 0 && key == "stability" && !node->contains("stability"))
            (*node)["stability"] = {{"enabled", false}};
        node = &(*node)[key];
    }
    return *node;
}

/// The array of [x, y] vertices at `keys` (an empty one if absent).
Json pointsAt(const Json& doc, const QStringList& keys) {
    const Json* v = &doc;
    for (const auto& k : keys) {
        if (!v->is_object() || !v->contains(k.toStdString())) return Json::array();
        v = &(*v)[k.toStdString()];
    }
    return v->is_array() ? *v : Json::array();
}

/// Proposes an edited document to the scene editor as one undoable step named `what`: whether
/// the core took it, and its reason where not (no step where nothing changed).
std::pair<bool, QString> propose(SceneEditor* editor, const Json& candidate, const QString& what) {
    if (candidate == editor->document()) return {true, {}};
    QString error;
    const bool ok = editor->setEditedDocument(candidate, what, &error);
    return {ok, error};
}

/// The document with the vertices under `keys` replaced by `pts`, proposed as `what`.
std::pair<bool, QString> proposePoints(SceneEditor* editor, const QStringList& keys,
                                       const Json& pts, const QString& what) {
    Json candidate = editor->document();
    valueAt(candidate, keys) = pts;
    return propose(editor, candidate, what);
}

QStringList keysOf(BaseEditor::Points which) {
    return which == BaseEditor::Points::Casters ? QStringList{"base", "casters"}
                                                : QStringList{"stability", "polygon"};
}

/// A square of 0.6 m about the base frame's origin: where a rail's polygon starts to be edited.
Json squarePolygon() {
    return Json::parse("[[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]]");
}

/// A number of a vertex cell (expressions evaluate as the loader reads them; 0 if not a number).
double cellNumber(const Json& v) {
    return v.is_number() ? v.get<double>() : 0.0;
}

/// The vertex to add after `row` of a closed polygon: its edge's midpoint, 5 cm outward (a
/// polygon listed either way round), so that the hull keeps it.
Json vertexAfter(const Json& pts, int row) {
    const int n = static_cast<int>(pts.size());
    const int a = (row < 0 || row >= n) ? n - 1 : row, b = (a + 1) % n;
    const double ax = cellNumber(pts[size_t(a)][0]), ay = cellNumber(pts[size_t(a)][1]),
                 bx = cellNumber(pts[size_t(b)][0]), by = cellNumber(pts[size_t(b)][1]);
    double cx = 0, cy = 0; // the centroid of the vertices: outward is away from it
    for (const auto& p : pts) cx += cellNumber(p[0]) / n, cy += cellNumber(p[1]) / n;
    const double mx = (ax + bx) / 2, my = (ay + by) / 2;
    double nx = -(by - ay), ny = bx - ax;
    const double len = std::hypot(nx, ny);
    if (len > 0) nx /= len, ny /= len;
    if (nx * (mx - cx) + ny * (my - cy) < 0) nx = -nx, ny = -ny;
    return {mx + 0.05 * nx, my + 0.05 * ny};
}

/// The polygon less `margin` on every side (convex, counter-clockwise): each edge's line moved
/// inward, consecutive lines intersected; empty where nothing is left.
std::vector<Eigen::Vector2d> shrunk(const std::vector<Eigen::Vector2d>& poly, double margin) {
    const size_t n = poly.size();
    std::vector<Eigen::Vector2d> out;
    if (n < 3) return out;
    for (size_t k = 0; k < n; ++k) {
        const auto [n0, a0] = polygonEdge(poly, (k + n - 1) % n);
        const auto [n1, a1] = polygonEdge(poly, k);
        // n0.p = n0.a0 + margin, n1.p = n1.a1 + margin
        Eigen::Matrix2d A;
        A << n0.transpose(), n1.transpose();
        const Eigen::Vector2d rhs(n0.dot(a0) + margin, n1.dot(a1) + margin);
        if (std::abs(A.determinant()) < 1e-12) return {};
        out.push_back(A.inverse() * rhs);
    }
    // nothing left: a vertex beyond an edge it should lie inside of
    for (size_t e = 0; e < n; ++e) {
        const auto [nn, a] = polygonEdge(poly, e);
        for (const auto& p : out)
            if (nn.dot(p - a) < margin - 1e-9) return {};
    }
    return out;
}

QLineSeries* line(const QString& name, const QList<QPointF>& pts, QColor colour, double width,
                  Qt::PenStyle style = Qt::SolidLine) {
    auto* s = new QLineSeries;
    s->setName(name);
    s->append(pts);
    QPen pen(colour);
    pen.setWidthF(width);
    pen.setStyle(style);
    s->setPen(pen);
    return s;
}

QList<QPointF> closed(const std::vector<Eigen::Vector2d>& poly) {
    QList<QPointF> pts;
    for (const auto& v : poly) pts.append(QPointF(v.x(), v.y()));
    if (!pts.isEmpty()) pts.append(pts.front());
    return pts;
}

QTableWidget* pointTable(const QString& tip) {
    auto* t = new QTableWidget(0, 2);
    t->setHorizontalHeaderLabels({QObject::tr("x [m]"), QObject::tr("y [m]")});
    t->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    t->verticalHeader()->setDefaultSectionSize(22);
    t->setToolTip(tip);
    t->setMinimumHeight(90);
    t->setMaximumHeight(130);
    return t;
}
} // namespace

BaseEditor::BaseEditor(SceneEditor* editor, QWidget* parent)
    : QWidget(parent), editor_(editor), kind_(new QComboBox), joints_(new QLabel),
      message_(new QLabel), notes_(new QLabel), standMark_(new QLabel), polygonHint_(new QLabel),
      legend_(new QLabel), drive_(new QGroupBox(tr("Wheels and casters"))),
      stability_(new QGroupBox(tr("Tip-over (zero-moment point)"))),
      enabled_(new QCheckBox(tr("Keep the ZMP inside the polygon (LP rows)"))),
      casters_(pointTable(tr("the casters' floor contacts in the chassis frame: x ahead of the "
                             "reference point, y to the left, m"))),
      polygon_(pointTable(tr("the support polygon's vertices in the base frame, m (their convex "
                             "hull is used); empty on a differential drive: the wheels' and "
                             "casters' hull"))),
      preview_(new QChart) {
    kind_->addItem(tr("rail"), "rail");
    kind_->addItem(tr("differential drive"), "differential_drive");
    kind_->addItem(tr("fixed"), "fixed");
    // a fixed base is shown, not chosen: nothing converts an arm to stand bolted down
    if (auto* model = qobject_cast<QStandardItemModel*>(kind_->model()))
        model->item(2)->setEnabled(false);
    kind_->setToolTip(tr("what carries the arm; changing it converts the scene (the rail's "
                         "slide and the drive's pose joints x_b, y_b, phi_b exchanged) as one "
                         "undoable step"));
    kind_->setObjectName("baseKind");
    connect(kind_, &QComboBox::activated, this,
            [this](int i) { setKind(kind_->itemData(i).toString()); });
    for (int f = 0; f < FieldCount; ++f) {
        fields_[f] = new QLineEdit;
        fields_[f]->setObjectName(QString("baseField%1").arg(f));
        fields_[f]->setToolTip(tr(kFields[f].tip));
        connect(fields_[f], &QLineEdit::editingFinished, this,
                [this, f] { edit(static_cast<Field>(f), fields_[f]->text()); });
    }
    auto withUnit = [this](Field f) {
        auto* row = new QHBoxLayout;
        row->addWidget(fields_[f]);
        auto* unit = new QLabel(tr(kFields[f].unit));
        unit->setMinimumWidth(64);
        row->addWidget(unit);
        return row;
    };
    auto pointButtons = [this](Points which) {
        auto* row = new QHBoxLayout;
        auto* add = new QPushButton(tr("Add"));
        auto* remove = new QPushButton(tr("Remove"));
        connect(add, &QPushButton::clicked, this,
                [this, which] { addPoint(which, table(which)->currentRow()); });
        connect(remove, &QPushButton::clicked, this, [this, which] {
            removePoint(which, table(which)->currentRow() >= 0 ? table(which)->currentRow()
                                                               : table(which)->rowCount() - 1);
        });
        row->addWidget(add), row->addWidget(remove), row->addStretch();
        return row;
    };
    for (Points which : {Points::Casters, Points::Polygon})
        connect(table(which), &QTableWidget::cellChanged, this, [this, which](int r, int c) {
            if (!updating_) editPoint(which, r, c, table(which)->item(r, c)->text());
        });

    auto* driveForm = new QFormLayout(drive_);
    for (Field f :
         {WheelRadius, TrackWidth, AxleOffset, WheelInertia, MotorK1, MotorK2, SlipTolerance})
        driveForm->addRow(tr(kFields[f].label), withUnit(f));
    driveForm->addRow(new QLabel(tr("Casters")));
    driveForm->addRow(casters_);
    driveForm->addRow(pointButtons(Points::Casters));

    auto* stabForm = new QFormLayout(stability_);
    enabled_->setToolTip(tr("on: one LP row per polygon edge per node keeps the zero-moment "
                            "point inside the polygon less the margin; off: the margin is "
                            "still reported"));
    connect(enabled_, &QCheckBox::clicked, this, [this](bool on) { setStabilityEnabled(on); });
    stabForm->addRow(enabled_);
    for (Field f : {Margin, FloorHeight}) stabForm->addRow(tr(kFields[f].label), withUnit(f));
    polygonHint_->setWordWrap(true);
    polygonHint_->setStyleSheet("color: palette(mid)");
    stabForm->addRow(new QLabel(tr("Support polygon")));
    stabForm->addRow(polygonHint_);
    stabForm->addRow(polygon_);
    stabForm->addRow(pointButtons(Points::Polygon));

    for (QLabel* l : {joints_, message_, notes_, standMark_}) l->setWordWrap(true);
    message_->setStyleSheet("color: #c62828");
    message_->setObjectName("baseMessage");
    notes_->setStyleSheet("color: #6a4c00");
    message_->hide(), notes_->hide(); // shown when they have something to say

    preview_->setTitle(tr("Base frame, top view"));
    // the key below the chart, wrapped: the chart's own legend cuts names short in the dock
    preview_->legend()->hide();
    legend_->setWordWrap(true);
    legend_->setTextFormat(Qt::RichText);
    legend_->setObjectName("basePreviewKey");
    preview_->setMargins(QMargins(2, 2, 2, 2));
    auto* view = new QChartView(preview_);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumHeight(300);

    auto* content = new QWidget;
    auto* top = new QFormLayout;
    top->addRow(tr("Kind"), kind_);
    top->addRow(tr("Joints"), joints_);
    auto* col = new QVBoxLayout(content);
    col->addLayout(top);
    col->addWidget(view);
    col->addWidget(legend_);
    col->addWidget(standMark_);
    col->addWidget(message_);
    col->addWidget(notes_);
    col->addWidget(drive_);
    col->addWidget(stability_);
    col->addStretch();
    auto* scroll = new QScrollArea;
    scroll->setWidget(content);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    outer->addWidget(scroll);
    connect(editor_, &SceneEditor::documentShown, this, &BaseEditor::refresh);
    refresh();
}

QTableWidget* BaseEditor::table(Points which) const {
    return which == Points::Casters ? casters_ : polygon_;
}
QString BaseEditor::message() const {
    return message_->text();
}
QString BaseEditor::notes() const {
    return notes_->text();
}
QString BaseEditor::standMark() const {
    return standMark_->text();
}
QString BaseEditor::legend() const {
    QTextDocument d;
    d.setHtml(legend_->text());
    return d.toPlainText();
}

QString BaseEditor::kind() const {
    const Scenario* sc = editor_->scenario();
    if (!sc) return {};
    switch (sc->model.base().kind) {
    case BaseKind::Rail:
        return "rail";
    case BaseKind::DifferentialDrive:
        return "differential_drive";
    case BaseKind::Fixed:
        return "fixed";
    }
    return {};
}

void BaseEditor::fillPoints(QTableWidget* t, const QStringList& xs, const QStringList& ys) {
    t->setRowCount(static_cast<int>(xs.size()));
    for (int r = 0; r < xs.size(); ++r) {
        t->setItem(r, 0, new QTableWidgetItem(xs[r]));
        t->setItem(r, 1, new QTableWidgetItem(ys[r]));
    }
}

void BaseEditor::refresh() {
    updating_ = true;
    const Json& doc = editor_->document();
    const Scenario* sc = editor_->scenario();
    const QString k = kind();
    setEnabled(sc != nullptr);
    kind_->setCurrentIndex(std::max(0, kind_->findData(k)));
    QStringList names;
    if (sc)
        for (int j : sc->model.base().joints)
            names << QString::fromStdString(sc->model.joint(j).name);
    joints_->setText(names.isEmpty() ? tr("none (the arm stands on the floor)") : names.join(", "));
    const bool wheeled = k == "differential_drive";
    drive_->setVisible(wheeled);
    for (int f = 0; f < FieldCount; ++f) {
        const FieldSpec& s = kFields[f];
        const Json* v =
            s.subkey ? jsonAt(doc, {s.section, s.key, s.subkey}) : jsonAt(doc, {s.section, s.key});
        fields_[f]->setText(v ? fieldText(*v) : QString());
    }
    // the defaults where the scene leaves a value out
    fields_[AxleOffset]->setPlaceholderText("0");
    fields_[WheelInertia]->setPlaceholderText("0");
    fields_[SlipTolerance]->setPlaceholderText("5e-05");
    fields_[Margin]->setPlaceholderText("0");
    fields_[FloorHeight]->setPlaceholderText("0");
    if (const Json* st = jsonAt(doc, {"base", "slip_tolerance"}); st && st->is_null())
        fields_[SlipTolerance]->setText("null");
    for (Points which : {Points::Casters, Points::Polygon}) {
        QStringList xs, ys;
        for (const auto& p : pointsAt(doc, keysOf(which)))
            if (p.is_array() && p.size() == 2) xs << fieldText(p[0]), ys << fieldText(p[1]);
        fillPoints(table(which), xs, ys);
    }
    const Json* en = jsonAt(doc, {"stability", "enabled"});
    enabled_->setChecked(en && en->is_boolean() && en->get<bool>());
    polygonHint_->setText(wheeled ? tr("empty: the hull of the wheels' and casters' contacts")
                                  : tr("in the carriage's frame; a rail needs one for the "
                                       "tip-over rows"));
    updating_ = false;
    // the robot at rest at the start, against its polygon: drawn and said
    std::optional<StabilityMargin> atRest;
    if (sc && editor_->initial().startPose)
        atRest = marginAtRest(*sc, *editor_->initial().startPose);
    drawPreview(atRest ? &*atRest : nullptr);
    updateStandMark(atRest ? &*atRest : nullptr);
}

/// The base frame from above: the support polygon, the polygon less the margin, the wheels,
/// the casters, the reference point with its heading, the arm's mount and the centre of mass
/// at rest at the start, to scale.
void BaseEditor::drawPreview(const StabilityMargin* atRest) {
    preview_->removeAllSeries();
    for (auto* a : preview_->axes()) {
        preview_->removeAxis(a);
        delete a;
    }
    legend_->clear();
    const Scenario* sc = editor_->scenario();
    if (!sc) return;
    const BaseDescription& b = sc->model.base();
    QList<QAbstractSeries*> series;
    QStringList key;
    auto keyed = [&](const QString& glyph, QColor colour, const QString& name) {
        key << QString("<span style=\"color:%1\">%2</span>&nbsp;%3")
                   .arg(colour.name(), glyph, name.toHtmlEscaped());
    };
    // at least the reference point's surroundings (by hand: QRectF::united ignores a point)
    double x0 = -0.25, x1 = 0.25, y0 = -0.25, y1 = 0.25;
    auto extend = [&](double x, double y) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    };
    const auto poly = basePolygon(*sc);
    if (!poly.empty()) {
        series << line(tr("support polygon"), closed(poly), QColor(60, 60, 60), 2.0);
        keyed(QString::fromUtf8("\u2501"), QColor(60, 60, 60), tr("support polygon"));
        for (const auto& v : poly) extend(v.x(), v.y());
        if (sc->stability.margin > 0) {
            const auto inner = shrunk(poly, sc->stability.margin);
            series << line(tr("less the margin"), closed(inner), QColor(230, 140, 30), 1.5,
                           Qt::DashLine);
            keyed(QString::fromUtf8("\u254C"), QColor(230, 140, 30),
                  tr("less the margin (%1 mm)").arg(sc->stability.margin * 1e3, 0, 'f', 0));
        }
    }
    if (b.kind == BaseKind::DifferentialDrive) {
        const DifferentialDrive& d = b.drive;
        for (int side = 0; side < 2; ++side) {
            const Eigen::Vector2d c = d.wheelContact(side);
            auto* w =
                line(side == 0 ? tr("wheels") : QString(),
                     {QPointF(c.x() - d.wheelRadius, c.y()), QPointF(c.x() + d.wheelRadius, c.y())},
                     QColor(40, 40, 40), 7.0);
            series << w;
            extend(c.x() - d.wheelRadius, c.y()), extend(c.x() + d.wheelRadius, c.y());
        }
        series << line(
            QString(),
            {QPointF(-d.axleOffset, d.trackWidth / 2), QPointF(-d.axleOffset, -d.trackWidth / 2)},
            QColor(120, 120, 120), 1.0, Qt::DotLine);
        auto* casters = new QScatterSeries;
        casters->setName(tr("casters"));
        casters->setMarkerSize(11);
        casters->setColor(QColor(255, 255, 255));
        casters->setBorderColor(QColor(40, 40, 40));
        for (const auto& c : d.casters) casters->append(c.x(), c.y()), extend(c.x(), c.y());
        series << casters;
        keyed(QString::fromUtf8("\u25AC"), QColor(40, 40, 40), tr("wheels"));
        keyed(QString::fromUtf8("\u25CB"), QColor(40, 40, 40), tr("casters"));
    }
    if (!b.joints.empty()) { // the reference point and its heading
        auto* ref = new QScatterSeries;
        ref->setName(b.kind == BaseKind::DifferentialDrive ? tr("reference point, heading")
                                                           : tr("carriage origin, x axis"));
        ref->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
        ref->setMarkerSize(7);
        ref->setColor(QColor(31, 119, 180));
        ref->append(0, 0);
        series << ref;
        series << line(QString(), {QPointF(0, 0), QPointF(0.15, 0)}, QColor(31, 119, 180), 2.0);
        keyed(QString::fromUtf8("\u25A0\u2192"), QColor(31, 119, 180), ref->name());
        // the arm's mount: the first joint the base carries
        for (int i = 0; i < sc->model.dof(); ++i) {
            const Joint& J = sc->model.joint(i);
            if (J.parent == b.joints.back() && !b.contains(i)) {
                auto* mount = new QScatterSeries;
                mount->setName(tr("arm's mount (%1)").arg(QString::fromStdString(J.name)));
                mount->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
                mount->setMarkerSize(9);
                mount->setColor(QColor(148, 103, 189));
                mount->append(J.origin.x(), J.origin.y());
                extend(J.origin.x(), J.origin.y());
                series << mount;
                keyed(QString::fromUtf8("\u25A0"), QColor(148, 103, 189), mount->name());
                break;
            }
        }
    }
    if (atRest && !atRest->lifts) { // the COM at rest at the start
        const Eigen::Vector2d p =
            baseFloorPose(*sc, *editor_->initial().startPose).toBase(atRest->zmp);
        auto* com = new QScatterSeries;
        com->setName(tr("centre of mass at rest (start)"));
        com->setMarkerSize(10);
        const bool inside = poly.empty() || keepsMargin(*sc, *atRest);
        com->setColor(inside ? QColor(26, 127, 55) : QColor(198, 40, 40));
        com->append(p.x(), p.y());
        extend(p.x(), p.y());
        series << com;
        keyed(QString::fromUtf8("\u25CF"), com->color(), com->name());
    }
    auto* ax = new QValueAxis;
    ax->setTitleText(tr("x ahead [m]"));
    auto* ay = new QValueAxis;
    ay->setTitleText(tr("y left [m]"));
    preview_->addAxis(ax, Qt::AlignBottom);
    preview_->addAxis(ay, Qt::AlignLeft);
    keepRoundTicks(ax);
    keepRoundTicks(ay);
    for (auto* s : series) {
        preview_->addSeries(s);
        s->attachAxis(ax), s->attachAxis(ay);
    }
    legend_->setText(key.join(" &nbsp; "));
    const double pad = 0.08 * std::max(x1 - x0, y1 - y0);
    keepEqualAspect(preview_, QRectF(QPointF(x0 - pad, y0 - pad), QPointF(x1 + pad, y1 + pad)));
}

/// The mark: where the centre of mass of the robot at rest at the start stands against the
/// polygon (the condition the tip-over rows need to start from).
void BaseEditor::updateStandMark(const StabilityMargin* atRest) {
    auto mark = [this](const QString& colour, const QString& text) {
        standMark_->setText(text);
        standMark_->setStyleSheet("color: " + colour);
    };
    const Scenario* sc = editor_->scenario();
    if (!sc) return mark("palette(mid)", QString());
    if (basePolygon(*sc).empty())
        return mark("palette(mid)", tr("No support polygon: the tip-over check needs one "
                                       "(add its vertices below)."));
    if (!atRest)
        return mark("palette(mid)", tr("Not judged: the start pose is not found (the Task "
                                       "editor says why)."));
    const StabilityMargin& s = *atRest;
    const double margin = sc->stability.margin;
    if (s.lifts) return mark("#c62828", tr("At rest the floor would have to pull."));
    const QString where = tr("At rest at the start the centre of mass stands %1 mm %2 edge %3")
                              .arg(std::abs(s.margin) * 1e3, 0, 'f', 1)
                              .arg(s.margin >= 0 ? tr("inside") : tr("outside"))
                              .arg(s.edge);
    if (s.margin < 0) return mark("#c62828", where + tr(": the robot tips over at rest."));
    if (!keepsMargin(*sc, s))
        return mark("#c62828", where + tr(", within the margin of %1 mm: the tip-over rows "
                                          "cannot start from there.")
                                           .arg(margin * 1e3, 0, 'f', 1));
    mark("#1a7f37", where + tr(" (without the load)."));
}

bool BaseEditor::accept(const std::pair<bool, QString>& outcome) {
    return accept(outcome.first, outcome.second);
}

bool BaseEditor::accept(bool ok, const QString& error) {
    message_->setText(ok ? QString() : error);
    message_->setVisible(!ok);
    if (!ok) refresh(); // the values as they were
    return ok;
}

bool BaseEditor::commit(const QStringList& keys, const QString& text) {
    if (updating_) return true;
    Json candidate = editor_->document();
    const QString trimmed = text.trimmed();
    const std::string pointer = pointerOf(keys);
    Json& v = valueAt(candidate, keys);
    Json typed;
    try {
        typed = trimmed.isEmpty() ? Json() : typedValue(trimmed, pointer);
    } catch (const ScenarioError& e) {
        return accept(false, QString::fromStdString(e.what()));
    }
    if (trimmed.isEmpty()) { // an optional value left empty: the default
        Json& parent = valueAt(candidate, keys.mid(0, keys.size() - 1));
        parent.erase(keys.back().toStdString());
    } else {
        v = typed;
    }
    return accept(propose(editor_, candidate, tr("set %1").arg(dotted(keys))));
}

bool BaseEditor::edit(Field field, const QString& text) {
    fields_[field]->setText(text);
    const FieldSpec& s = kFields[field];
    QStringList keys{s.section, s.key};
    if (s.subkey) keys << s.subkey;
    return commit(keys, text);
}

bool BaseEditor::setKind(const QString& kind) {
    if (kind == this->kind()) return true;
    notes_->clear();
    notes_->hide();
    try {
        const BaseConversion c =
            kind == "differential_drive" ? toDifferentialDrive(editor_->document())
            : kind == "rail"             ? toRail(editor_->document())
                             : throw ScenarioError("/base/kind", "a base is put on a rail or a "
                                                                 "differential drive, not '" +
                                                                     kind.toStdString() + "'");
        const auto [ok, error] =
            propose(editor_, c.doc,
                    kind == "rail" ? tr("put the robot on a rail") : tr("put the robot on wheels"));
        if (ok) {
            QStringList lines;
            for (const auto& n : c.notes)
                lines << QString::fromUtf8("\u2022 ") + QString::fromStdString(n);
            notes_->setText(tr("Converted; check these:\n") + lines.join('\n'));
            notes_->show();
        }
        return accept(ok, error);
    } catch (const ScenarioError& e) {
        return accept(false, QString::fromStdString(e.what()));
    }
}

bool BaseEditor::setStabilityEnabled(bool on) {
    Json candidate = editor_->document();
    Json& st = valueAt(candidate, {"stability"});
    st["enabled"] = on;
    // a rail's carriage has no contacts to default to: a square to start from
    if (on && kind() != "differential_drive" && !st.contains("polygon"))
        st["polygon"] = squarePolygon();
    return accept(
        propose(editor_, candidate, on ? tr("tip-over rows on") : tr("tip-over rows off")));
}

bool BaseEditor::editPoint(Points which, int row, int column, const QString& text) {
    const QStringList keys = keysOf(which);
    Json pts = pointsAt(editor_->document(), keys);
    if (row < 0 || row >= static_cast<int>(pts.size()) || column < 0 || column > 1) return false;
    try {
        pts[size_t(row)][size_t(column)] =
            typedValue(text.trimmed(), pointerOf(keys, {row, column}));
    } catch (const ScenarioError& e) {
        return accept(false, QString::fromStdString(e.what()));
    }
    return accept(proposePoints(editor_, keys, pts, tr("set %1").arg(dotted(keys))));
}

bool BaseEditor::addPoint(Points which, int row) {
    const QStringList keys = keysOf(which);
    Json pts = pointsAt(editor_->document(), keys);
    const Scenario* sc = editor_->scenario();
    if (which == Points::Polygon && pts.empty()) {
        // the first vertices: the drive's own polygon (then edited), or a square
        if (sc && kind() == "differential_drive")
            for (const auto& v : basePolygon(*sc)) pts.push_back({v.x(), v.y()});
        else
            pts = squarePolygon();
    } else if (which == Points::Polygon) {
        pts.insert(pts.begin() + (row < 0 ? static_cast<int>(pts.size()) : row + 1),
                   vertexAfter(pts, row));
    } else if (pts.empty()) {
        pts.push_back({0.45, 0});
    } else { // a caster mirrored across the heading, or beside the last one
        const Json& last = pts[pts.size() - 1];
        const double x = cellNumber(last[0]), y = cellNumber(last[1]);
        pts.push_back({x, y != 0 ? -y : 0.15});
    }
    return accept(proposePoints(editor_, keys, pts, tr("add to %1").arg(dotted(keys))));
}

bool BaseEditor::removePoint(Points which, int row) {
    const QStringList keys = keysOf(which);
    Json pts = pointsAt(editor_->document(), keys);
    if (row < 0 || row >= static_cast<int>(pts.size())) return false;
    pts.erase(size_t(row));
    Json candidate = editor_->document();
    if (which == Points::Polygon && pts.empty()) // none: a drive's contacts' hull again
        valueAt(candidate, {"stability"}).erase("polygon");
    else
        valueAt(candidate, keys) = pts;
    return accept(propose(editor_, candidate, tr("remove from %1").arg(dotted(keys))));
}

} // namespace maxload
