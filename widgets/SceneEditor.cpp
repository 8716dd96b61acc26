#include "SceneEditor.h"

#include <QHeaderView>
#include <QUndoCommand>

namespace maxload {

namespace {
constexpr int kPathRole = Qt::UserRole + 1;

// The unit of a value, from its key and, for motors and limits, the joint type.
QString unitOfPath(const QString& path, const Json& doc) {
    const QString key = path.section('.', -1);
    bool prismatic = false;
    if (path.startsWith("joints.")) {
        const QString name = path.section('.', 1, 1);
        for (const auto& j : doc["joints"])
            if (j.is_object() && j.value("name", std::string()) == name.toStdString())
                prismatic = j.value("type", std::string()) == "prismatic";
    }
    if (key == "mass" || key == "max_load") return "kg";
    if (key == "com" || key == "origin" || key == "point" || key == "start" || key == "goal")
        return "m";
    if (key == "inertia") return "kg·m²";
    if (key == "K1") return prismatic ? "N" : "N·m";
    if (key == "K2") return prismatic ? "N·s/m" : "N·m·s/rad";
    if (key == "lower" || key == "upper") return prismatic ? "m" : "rad";
    if (key == "duration" || key == "lp_time_limit") return "s";
    if (key == "gravity") return "m/s²";
    if (path.startsWith("task.redundancy.") || path.startsWith("task.branch.seed.")) return "rad";
    if (path.startsWith("redundancy.") && key == "offset") return "rad";
    if (path == "task.end_tolerance.position") return "m or rad";
    if (path == "task.end_tolerance.velocity") return "m/s or rad/s";
    return {};
}

QString valueText(const Json& v) {
    if (v.is_string()) return QString::fromStdString(v.get<std::string>());
    return QString::fromStdString(v.dump());
}

bool isLeaf(const Json& v) {
    if (!v.is_structured()) return true;
    if (v.is_array()) // vectors and matrices of numbers are edited as one value
        for (const auto& e : v)
            if (e.is_object()) return false;
    return v.is_array();
}

class SetValueCommand : public QUndoCommand {
public:
    SetValueCommand(SceneEditor* ed, Json before, Json after, const QString& text)
        : ed_(ed), before_(std::move(before)), after_(std::move(after)) {
        setText(text);
    }
    void redo() override { ed_->applyDocument(after_); }
    void undo() override { ed_->applyDocument(before_); }

private:
    SceneEditor* ed_;
    Json before_, after_;
};
} // namespace

SceneEditor::SceneEditor(QUndoStack* undo, QWidget* parent) : QTreeWidget(parent), undo_(undo) {
    setColumnCount(4);
    setHeaderLabels({tr("Parameter"), tr("Value"), tr("Unit"), tr("Message")});
    header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    setAlternatingRowColors(true);
    setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed |
                    QAbstractItemView::SelectedClicked);
    connect(this, &QTreeWidget::itemChanged, this, &SceneEditor::onItemChanged);
}

void SceneEditor::setDocument(const Json& doc) {
    show(doc);
}

void SceneEditor::applyDocument(const Json& doc) {
    show(doc);
    emit documentChanged(doc_);
}

/// The document, its scenario, its initial trajectory and its tree; then the views of it
/// refresh.
void SceneEditor::show(const Json& doc) {
    doc_ = doc;
    scenarioError_.clear();
    initial_ = {};
    try {
        scenario_ = scenarioFromJson(doc_).scenario;
        initial_ = tryInitialTrajectory(*scenario_);
    } catch (const ScenarioError& e) {
        scenario_.reset();
        scenarioError_ = QString::fromStdString(e.what());
    }
    rebuild();
    emit documentShown();
}

void SceneEditor::addNode(QTreeWidgetItem* parent, const QString& label, const QString& path,
                          const Json& v) {
    auto* item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(this);
    item->setText(0, label);
    if (isLeaf(v)) {
        item->setText(1, valueText(v));
        item->setText(2, unitOfPath(path, doc_));
        item->setData(0, kPathRole, path);
        item->setFlags(item->flags() | Qt::ItemIsEditable);
        return;
    }
    if (v.is_object()) {
        for (auto it = v.begin(); it != v.end(); ++it) {
            const QString key = QString::fromStdString(it.key());
            addNode(item, key, path.isEmpty() ? key : path + "." + key, it.value());
        }
    } else { // arrays of objects: elements by name where they have one
        for (size_t i = 0; i < v.size(); ++i) {
            const Json& e = v[i];
            const QString key = e.is_object() && e.contains("name") && e["name"].is_string()
                                    ? QString::fromStdString(e["name"].get<std::string>())
                                    : QString::number(i);
            addNode(item, key, path + "." + key, e);
        }
    }
}

void SceneEditor::rebuild() {
    updating_ = true;
    // keep the expansion state across rebuilds
    QStringList expanded;
    for (QTreeWidgetItemIterator it(this); *it; ++it)
        if ((*it)->isExpanded()) expanded << (*it)->text(0);
    clear();
    if (doc_.is_object())
        for (auto it = doc_.begin(); it != doc_.end(); ++it) {
            const QString key = QString::fromStdString(it.key());
            addNode(nullptr, key, key, it.value());
        }
    const bool first = expanded.isEmpty();
    for (QTreeWidgetItemIterator it(this); *it; ++it) {
        const QString label = (*it)->text(0);
        // first view: the task open, as the users edit it most
        if (expanded.contains(label) || (first && (label == "task" || label == "joints")))
            (*it)->setExpanded(true);
    }
    updating_ = false;
}

QTreeWidgetItem* SceneEditor::itemFor(const QString& dottedPath) const {
    for (QTreeWidgetItemIterator it(const_cast<SceneEditor*>(this)); *it; ++it)
        if ((*it)->data(0, kPathRole).toString() == dottedPath) return *it;
    return nullptr;
}

QString SceneEditor::messageFor(const QString& dottedPath) const {
    auto* item = itemFor(dottedPath);
    return item ? item->text(3) : QString();
}

QString SceneEditor::unitFor(const QString& dottedPath) const {
    auto* item = itemFor(dottedPath);
    return item ? item->text(2) : QString();
}

QString SceneEditor::valueFor(const QString& dottedPath) const {
    auto* item = itemFor(dottedPath);
    return item ? item->text(1) : QString();
}

bool SceneEditor::setValue(const QString& dottedPath, const QString& text) {
    Json candidate = doc_;
    QString error;
    try {
        applyOverride(candidate, dottedPath.toStdString(), text.toStdString());
        scenarioFromJson(candidate); // validate with the core, field by field
    } catch (const ScenarioError& e) {
        error = QString::fromStdString(e.what());
    }
    lastError_ = error;
    auto* item = itemFor(dottedPath);
    if (!error.isEmpty()) {
        // refuse: the document and the scenario stay as they were; say why beside the field
        if (item) {
            updating_ = true;
            item->setText(1, text);
            item->setText(3, error);
            item->setForeground(3, QColor(176, 0, 0));
            item->setToolTip(3, error);
            updating_ = false;
        }
        return false;
    }
    undo_->push(new SetValueCommand(this, doc_, candidate, tr("set %1").arg(dottedPath)));
    return true;
}

bool SceneEditor::setEditedDocument(const Json& candidate, const QString& what, QString* error) {
    try {
        scenarioFromJson(candidate);
    } catch (const ScenarioError& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
    undo_->push(new SetValueCommand(this, doc_, candidate, what));
    return true;
}

void SceneEditor::onItemChanged(QTreeWidgetItem* item, int column) {
    if (updating_ || column != 1) return;
    const QString path = item->data(0, kPathRole).toString();
    if (!path.isEmpty()) setValue(path, item->text(1));
}

} // namespace maxload
