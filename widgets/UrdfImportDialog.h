#pragma once
// File > Import URDF...: what to import of a URDF before it becomes a scene (docs/urdf.md): the
// base link, the tool link and its point, which joints to lock at a value (a mimic joint must
// be, and is offered locked), and whether its <collision> shapes become link bodies. The import
// itself is the core's (scene/UrdfScene.h).

#include "urdf/UrdfImporter.h"

#include <QDialog>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableWidget;

namespace maxload {

class UrdfImportDialog : public QDialog {
    Q_OBJECT
public:
    /// `summary` from summarizeUrdfFile(path).
    UrdfImportDialog(const QString& path, const UrdfSummary& summary, QWidget* parent = nullptr);
    /// The choices as the importer takes them.
    UrdfImportOptions options() const;
    QTableWidget* jointTable() const { return joints_; }
    QComboBox* toolLinkBox() const { return toolLink_; }
    /// The URDF's <collision> shapes as the scene's link bodies (robot.collision).
    bool collisionBodies() const;
    QCheckBox* collisionBox() const { return collision_; }

    enum Column { Name, Type, Lock, Value, Columns };

private:
    void updateCount();

    const UrdfSummary summary_;
    QComboBox *baseLink_ = nullptr, *toolLink_ = nullptr;
    QDoubleSpinBox* toolPoint_[3] = {};
    QTableWidget* joints_ = nullptr;
    QLabel* count_ = nullptr;
    QCheckBox* collision_ = nullptr;
};

} // namespace maxload
