#include "JointTable.h"

#include "SceneDocument.h"
#include "SceneEditor.h"

#include <QHeaderView>
#include <cmath>

namespace maxload {

JointTable::JointTable(SceneEditor* editor, QWidget* parent)
    : QTableWidget(parent), editor_(editor) {
    setColumnCount(ColumnCount);
    setHorizontalHeaderLabels({tr("Joint"), tr("Length [m]"), tr("Mass [kg]"), tr("COM [m]"),
                               tr("Inertia [kg·m²]"), tr("K1 [N·m | N]"),
                               tr("K2 [N·m·s/rad | N·s/m]"), tr("Lower"), tr("Upper")});
    horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    verticalHeader()->hide();
    connect(editor_, &SceneEditor::documentShown, this, &JointTable::refresh);
    connect(this, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (!updating_) edit(item->row(), item->column(), item->text());
    });
}

QString JointTable::pathFor(int row, int column) const {
    // by name, as the scene editor's tree addresses joints (falls back to the index)
    const Json& doc = editor_->document();
    QString j = QStringLiteral("joints.%1").arg(row);
    if (doc.contains("joints") && doc["joints"].is_array() && row < int(doc["joints"].size())) {
        const Json& jj = doc["joints"][size_t(row)];
        if (jj.is_object() && jj.contains("name") && jj["name"].is_string())
            j = "joints." + QString::fromStdString(jj["name"].get<std::string>());
    }
    switch (column) {
    case Mass:
        return j + ".body.mass";
    case Com:
        return j + ".body.com";
    case Inertia:
        return j + ".body.inertia";
    case K1:
        return j + ".motor.K1";
    case K2:
        return j + ".motor.K2";
    case Lower:
        return j + ".limits.lower";
    case Upper:
        return j + ".limits.upper";
    default:
        return {};
    }
}

void JointTable::refresh() {
    updating_ = true;
    const Json& doc = editor_->document();
    const Json* joints =
        doc.contains("joints") && doc["joints"].is_array() ? &doc["joints"] : nullptr;
    setRowCount(joints ? int(joints->size()) : 0);
    for (int r = 0; joints && r < int(joints->size()); ++r) {
        const Json& jj = (*joints)[size_t(r)];
        auto text = [&](std::initializer_list<const char*> keys) {
            return jsonText(jsonAt(jj, keys));
        };
        auto* name = new QTableWidgetItem(text({"name"}) + " (" + text({"type"}) + ")");
        name->setFlags(name->flags() & ~Qt::ItemIsEditable);
        setItem(r, Name, name);
        // the link's length: the offset to the next joint (or to the tool point), read-only here
        // because it is the child's origin (edit it there)
        auto* length = new QTableWidgetItem(QString::number(linkLength(doc, jj), 'g', 6));
        length->setFlags(length->flags() & ~Qt::ItemIsEditable);
        setItem(r, Length, length);
        setItem(r, Mass, new QTableWidgetItem(text({"body", "mass"})));
        setItem(r, Com, new QTableWidgetItem(text({"body", "com"})));
        setItem(r, Inertia, new QTableWidgetItem(text({"body", "inertia"})));
        setItem(r, K1, new QTableWidgetItem(text({"motor", "K1"})));
        setItem(r, K2, new QTableWidgetItem(text({"motor", "K2"})));
        setItem(r, Lower, new QTableWidgetItem(text({"limits", "lower"})));
        setItem(r, Upper, new QTableWidgetItem(text({"limits", "upper"})));
    }
    updating_ = false;
}

bool JointTable::edit(int row, int column, const QString& text) {
    const QString path = pathFor(row, column);
    if (path.isEmpty()) return false;
    const bool ok = editor_->setValue(path, text);
    if (!ok) { // refused: restore the shown value and say why
        const QString why = editor_->messageFor(path);
        refresh();
        if (auto* it = item(row, column)) {
            updating_ = true; // decorating an item emits itemChanged too
            it->setToolTip(why);
            it->setBackground(QColor(255, 225, 225));
            updating_ = false;
        }
    }
    return ok;
}

} // namespace maxload
