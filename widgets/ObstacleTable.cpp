#include "ObstacleTable.h"

#include "SceneDocument.h"
#include "SceneEditor.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <optional>

namespace maxload {

namespace {
const QStringList kShapes = {"box", "sphere", "cylinder", "capsule"};

/// The scene key a column edits (docs/scene-format.md, geometry.obstacles); null for the shape
/// column, which has its own editor.
const char* keyOf(int column) {
    static const char* const keys[ObstacleTable::ColumnCount] = {
        "name", nullptr, "position", "rotation", "half_extents", "radius", "half_length"};
    return column >= 0 && column < ObstacleTable::ColumnCount ? keys[column] : nullptr;
}

bool applies(const QString& shape, int column) {
    if (column == ObstacleTable::HalfExtents) return shape == "box";
    if (column == ObstacleTable::Radius) return shape != "box";
    if (column == ObstacleTable::HalfLength) return shape == "cylinder" || shape == "capsule";
    return true;
}

double number(const Json& o, const char* key, double fallback) {
    return o.contains(key) && o[key].is_number() ? o[key].get<double>() : fallback;
}

/// A shape's size keys for `shape`, carried over from the old ones where they exist: a box
/// becomes the sphere, cylinder or capsule around about the same volume of space.
void convertSize(Json& o, const QString& shape) {
    double r = number(o, "radius", 0.0), hl = number(o, "half_length", 0.0);
    double hx = 0.0, hy = 0.0, hz = 0.0;
    if (o.contains("half_extents") && o["half_extents"].is_array() &&
        o["half_extents"].size() == 3) {
        const Json& h = o["half_extents"];
        hx = h[0].is_number() ? h[0].get<double>() : 0.0;
        hy = h[1].is_number() ? h[1].get<double>() : 0.0;
        hz = h[2].is_number() ? h[2].get<double>() : 0.0;
    }
    if (!(r > 0)) r = std::max({hx, hy, 0.05});
    if (!(hl > 0)) hl = hz > 0 ? hz : r;
    if (!(hx > 0)) hx = hy = r, hz = hl;
    o.erase("radius"), o.erase("half_length"), o.erase("half_extents");
    o["shape"] = shape.toStdString();
    if (shape == "box")
        o["half_extents"] = Json::array({hx, hy, hz});
    else if (shape == "sphere")
        o["radius"] = r;
    else
        o["radius"] = r, o["half_length"] = hl;
}

/// The yaw in degrees of a rotation about z, or nothing for any other rotation (or one given by
/// expressions).
std::optional<double> yawOf(const Json& o) {
    if (!o.is_object() || !o.contains("rotation")) return 0.0;
    const Json& R = o["rotation"];
    if (!R.is_array() || R.size() != 3) return std::nullopt;
    double m[3][3];
    for (size_t i = 0; i < 3; ++i) {
        if (!R[i].is_array() || R[i].size() != 3) return std::nullopt;
        for (size_t j = 0; j < 3; ++j) {
            if (!R[i][j].is_number()) return std::nullopt;
            m[i][j] = R[i][j].get<double>();
        }
    }
    const double tol = 1e-9;
    if (std::fabs(m[2][2] - 1) > tol || std::fabs(m[0][2]) > tol || std::fabs(m[1][2]) > tol ||
        std::fabs(m[2][0]) > tol || std::fabs(m[2][1]) > tol)
        return std::nullopt;
    return std::atan2(m[1][0], m[0][0]) * 180.0 / M_PI;
}

/// The obstacles array of a document (Json or const Json), or null when it has none.
template <class J> J* obstaclesOf(J& doc) {
    if (!doc.is_object() || !doc.contains("geometry") || !doc["geometry"].is_object())
        return nullptr;
    J& g = doc["geometry"];
    return g.contains("obstacles") && g["obstacles"].is_array() ? &g["obstacles"] : nullptr;
}

/// Obstacle `row` of a document, or null when there is none.
Json* obstacleAt(Json& doc, int row) {
    Json* obs = obstaclesOf(doc);
    return obs && row >= 0 && row < int(obs->size()) ? &(*obs)[size_t(row)] : nullptr;
}

} // namespace

ObstacleTable::ObstacleTable(SceneEditor* editor, QWidget* parent)
    : QWidget(parent), editor_(editor), table_(new QTableWidget), clearance_(new QLineEdit),
      add_(new QToolButton), remove_(new QPushButton(tr("Remove"))), message_(new QLabel) {
    table_->setColumnCount(ColumnCount);
    table_->setHorizontalHeaderLabels({tr("Name"), tr("Shape"), tr("Position [m]"), tr("Yaw [°]"),
                                       tr("Half extents [m]"), tr("Radius [m]"),
                                       tr("Half length [m]")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->verticalHeader()->hide();
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setSelectionMode(QAbstractItemView::SingleSelection);

    add_->setText(tr("Add"));
    add_->setPopupMode(QToolButton::InstantPopup);
    auto* menu = new QMenu(add_);
    for (const QString& s : kShapes)
        menu->addAction(tr("Add a %1").arg(s), this, [this, s] { addObstacle(s); });
    add_->setMenu(menu);
    remove_->setEnabled(false);
    clearance_->setToolTip(tr("d_min: the distance every checked pair keeps (geometry.clearance)"));
    message_->setWordWrap(true);

    auto* top = new QHBoxLayout;
    top->addWidget(new QLabel(tr("Clearance d_min [m]")));
    top->addWidget(clearance_);
    top->addStretch(1);
    top->addWidget(add_);
    top->addWidget(remove_);
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(2, 2, 2, 2);
    lay->addLayout(top);
    lay->addWidget(table_, 1);
    lay->addWidget(message_);

    connect(editor_, &SceneEditor::documentShown, this, &ObstacleTable::refresh);
    // Edits run after the signal returns: an edit rebuilds the table, deleting the item (or
    // the shape combo box) whose signal is being delivered.
    connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (updating_) return;
        const int row = item->row(), column = item->column();
        const QString text = item->text();
        QTimer::singleShot(0, this, [this, row, column, text] { edit(row, column, text); });
    });
    connect(table_, &QTableWidget::itemSelectionChanged, this,
            [this] { remove_->setEnabled(!table_->selectedItems().isEmpty()); });
    connect(remove_, &QPushButton::clicked, this, [this] {
        const auto rows = table_->selectionModel()->selectedRows();
        if (!rows.isEmpty()) removeObstacle(rows.front().row());
    });
    connect(clearance_, &QLineEdit::editingFinished, this, [this] {
        if (!updating_ && clearance_->isModified()) setClearance(clearance_->text());
    });
}

QString ObstacleTable::message() const {
    return message_->text();
}

void ObstacleTable::showMessage(const QString& text, bool error) {
    message_->setText(text);
    message_->setStyleSheet(error ? "color: #b00000" : "");
}

QString ObstacleTable::pathFor(int row, int column) const {
    const char* key = keyOf(column);
    return key ? QStringLiteral("geometry.obstacles.%1.%2").arg(row).arg(key) : QString();
}

void ObstacleTable::refresh() {
    updating_ = true;
    const Json& doc = editor_->document();
    const Json* g =
        doc.contains("geometry") && doc["geometry"].is_object() ? &doc["geometry"] : nullptr;
    const Json* obs = obstaclesOf(doc);
    clearance_->setText(g && g->contains("clearance") ? jsonText(&(*g)["clearance"]) : "0");
    clearance_->setModified(false);
    table_->setRowCount(obs ? int(obs->size()) : 0);
    for (int r = 0; obs && r < int(obs->size()); ++r) {
        const Json& o = (*obs)[size_t(r)];
        const QString shape = o.is_object() && o.contains("shape") ? jsonText(&o["shape"]) : "box";
        for (int c = 0; c < ColumnCount; ++c) {
            if (c == Shape) continue;
            const char* key = keyOf(c);
            auto* item = new QTableWidgetItem(o.is_object() && o.contains(key) ? jsonText(&o[key])
                                                                               : QString());
            if (c == Yaw) {
                const auto yaw = yawOf(o);
                item->setText(yaw ? QString::number(*yaw, 'g', 10) : tr("custom"));
                if (!yaw) {
                    item->setFlags(item->flags() & ~Qt::ItemIsEditable);
                    item->setToolTip(tr("not a rotation about z: edit it under geometry in All "
                                        "values"));
                }
            } else if (!applies(shape, c)) {
                item->setText(QStringLiteral("—"));
                item->setFlags(item->flags() & ~Qt::ItemIsEditable);
                item->setForeground(QColor(150, 150, 150));
            }
            table_->setItem(r, c, item);
        }
        auto* box = new QComboBox;
        box->addItems(kShapes);
        box->setCurrentText(shape);
        connect(box, &QComboBox::currentTextChanged, this, [this, r](const QString& s) {
            if (!updating_) QTimer::singleShot(0, this, [this, r, s] { setShape(r, s); });
        });
        table_->setCellWidget(r, Shape, box);
    }
    showSizeColumnsInUse(obs);
    remove_->setEnabled(!table_->selectedItems().isEmpty());
    updating_ = false;
}

/// Only the size columns some obstacle's shape has (a box's half extents, a sphere's radius, a
/// cylinder's and a capsule's radius and half length): the table fits its dock.
void ObstacleTable::showSizeColumnsInUse(const Json* obstacles) {
    for (int c : {int(HalfExtents), int(Radius), int(HalfLength)}) {
        bool used = false;
        for (size_t r = 0; obstacles && r < obstacles->size(); ++r) {
            const Json& o = (*obstacles)[r];
            used = used ||
                   applies(o.is_object() && o.contains("shape") ? jsonText(&o["shape"]) : "box", c);
        }
        table_->setColumnHidden(c, !used);
    }
}

bool ObstacleTable::commit(const Json& doc, const QString& what, const QString& done) {
    QString why;
    if (editor_->setEditedDocument(doc, what, &why)) {
        showMessage(done, false);
        return true;
    }
    refresh(); // refused: the shown values go back, and the reason is shown
    showMessage(why, true);
    return false;
}

bool ObstacleTable::edit(int row, int column, const QString& value) {
    const char* key = keyOf(column);
    Json doc = editor_->document();
    // The element by its index, not by a path: a path would find an obstacle named "1" first.
    Json* at = obstacleAt(doc, row);
    if (!key || !at) return false;
    Json& obstacle = *at;
    if (column == Yaw) {
        bool ok = false;
        const double deg = value.trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(deg)) {
            refresh();
            showMessage(tr("/geometry/obstacles/%1/rotation: the yaw must be a number of degrees, "
                           "not \"%2\"")
                            .arg(QString::number(row), value),
                        true);
            return false;
        }
        if (deg == 0) {
            obstacle.erase("rotation");
        } else {
            const double c = std::cos(deg * M_PI / 180.0), s = std::sin(deg * M_PI / 180.0);
            obstacle["rotation"] = Json::array({Json::array({c, -s, 0.0}), Json::array({s, c, 0.0}),
                                                Json::array({0.0, 0.0, 1.0})});
        }
        return commit(doc, tr("turn obstacle %1").arg(row + 1));
    }
    Json& target = obstacle[key];
    if (column == Name) {
        target = value.toStdString();
    } else {
        try {
            target = parseSceneValue(value.toStdString(), "");
        } catch (const std::exception&) { // not JSON, or absurdly nested: the loader judges it
            target = value.toStdString(); // an expression, as the scene file allows
        }
    }
    if (commit(doc, tr("set %1").arg(pathFor(row, column)))) return true;
    if (auto* it = table_->item(row, column)) { // mark the refused cell
        updating_ = true;
        it->setToolTip(message());
        it->setBackground(QColor(255, 225, 225));
        updating_ = false;
    }
    return false;
}

bool ObstacleTable::addObstacle(const QString& shape) {
    Json doc = editor_->document();
    const Scenario* sc = editor_->scenario(); // null only without a scene
    QString note;
    if (!doc.contains("geometry") || !doc["geometry"].is_object()) {
        // A first obstacle needs bodies to check it against: a capsule per link along the
        // chain, the load as a sphere, and a clearance, all editable afterwards.
        // (links of zero length, such as a waist or a track frame at the shoulder, get none:
        // a sphere there would touch the next links for good)
        Json links = Json::array();
        for (int i = 0; sc && i < sc->model.dof(); ++i)
            if (sc->model.linkEnd(i).norm() > 1e-9)
                links.push_back({{"joint", sc->model.joint(i).name}, {"radius", 0.05}});
        doc["geometry"] = {{"clearance", 0.02}, {"load", 0.05}, {"links", links}};
        note = tr("Added a geometry section: a capsule of 5 cm radius on every link with a "
                  "length, a load sphere of 5 cm and d_min = 2 cm (edit them under geometry in "
                  "All values). ");
    }
    Json& g = doc["geometry"];
    if (!g.contains("obstacles") || !g["obstacles"].is_array()) g["obstacles"] = Json::array();
    Json& obs = g["obstacles"];
    // a name not yet used
    int k = int(obs.size()) + 1;
    auto taken = [&](const std::string& n) {
        return std::any_of(obs.begin(), obs.end(), [&](const Json& o) {
            return o.is_object() && o.value("name", std::string()) == n;
        });
    };
    while (taken("obstacle " + std::to_string(k))) ++k;
    // half way along the straight path, where the initial trajectory will meet it
    Json position = Json::array({0.0, 0.0, 0.0});
    if (sc) {
        const Vec3 mid = 0.5 * (sc->task.start + sc->task.goal);
        auto um = [](double v) { return std::round(v * 1e6) / 1e6; }; // no 0.30000000000000004
        position = Json::array({um(mid.x()), um(mid.y()), um(mid.z())});
    }
    Json o = {{"name", "obstacle " + std::to_string(k)}, {"position", position}};
    o["half_extents"] = Json::array({0.05, 0.05, 0.05});
    convertSize(o, shape);
    obs.push_back(o);
    if (!commit(doc, tr("add obstacle %1").arg(k),
                note + tr("Added %1 \"obstacle %2\" at the middle of the straight path; edit "
                          "its position and size in the table.")
                           .arg(shape)
                           .arg(k)))
        return false;
    table_->selectRow(table_->rowCount() - 1);
    return true;
}

bool ObstacleTable::removeObstacle(int row) {
    Json doc = editor_->document();
    const Json* at = obstacleAt(doc, row);
    if (!at) return false;
    const QString name = jsonText(jsonAt(*at, {"name"}));
    obstaclesOf(doc)->erase(size_t(row));
    return commit(doc, tr("remove obstacle %1").arg(name),
                  tr("Removed \"%1\" (Undo brings it back).").arg(name));
}

bool ObstacleTable::setShape(int row, const QString& shape) {
    Json doc = editor_->document();
    Json* at = obstacleAt(doc, row);
    if (!at || !kShapes.contains(shape)) return false;
    convertSize(*at, shape);
    return commit(doc, tr("make obstacle %1 a %2").arg(row + 1).arg(shape));
}

bool ObstacleTable::setClearance(const QString& value) {
    if (!editor_->document().contains("geometry")) {
        showMessage(tr("The scene has no geometry section yet: add an obstacle first."), true);
        refresh();
        return false;
    }
    if (editor_->setValue("geometry.clearance", value)) {
        showMessage(QString(), false);
        return true;
    }
    showMessage(editor_->lastError(), true);
    refresh();
    return false;
}

} // namespace maxload
