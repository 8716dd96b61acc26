#pragma once
// The scene's obstacles as a table (the Obstacles editor of the Scenario dock): name, shape,
// position, yaw and size, one row each, with units; add, remove, move (edit the position) and
// resize (edit the size), and the required clearance d_min above it. Every edit goes through
// the scene editor, so the core validates it and it is undoable like any other. Adding the
// first obstacle to a scene without a "geometry" section creates one (link capsules, load
// sphere, d_min) and says so.

#include "scene/SceneLoader.h"

#include <QWidget>

class QTableWidget;
class QLabel;
class QLineEdit;
class QPushButton;
class QToolButton;

namespace maxload {

class SceneEditor;

class ObstacleTable : public QWidget {
    Q_OBJECT
public:
    explicit ObstacleTable(SceneEditor* editor, QWidget* parent = nullptr);

    /// Yaw: the rotation about the world z axis, in degrees (a rotation that is not one about z
    /// shows "custom" and is edited in the All values tree).
    enum Column { Name, Shape, Position, Yaw, HalfExtents, Radius, HalfLength, ColumnCount };

    void refresh();
    /// Type a value into a cell; returns whether the core accepted it.
    bool edit(int row, int column, const QString& text);
    /// Add an obstacle of this shape ("box", "sphere", "cylinder", "capsule") half way along the
    /// straight path; returns whether it was added.
    bool addObstacle(const QString& shape);
    bool removeObstacle(int row);
    /// Change a row's shape, keeping its name, pose and about its size.
    bool setShape(int row, const QString& shape);
    bool setClearance(const QString& text);

    QTableWidget* table() const { return table_; }
    /// The last message (what was created, or why an edit was refused).
    QString message() const;

private:
    QString pathFor(int row, int column) const;
    void showSizeColumnsInUse(const Json* obstacles);
    void showMessage(const QString& text, bool error);
    /// Push an edited document as one undoable command; on success show `done`, else put
    /// the table back and show the core's reason.
    bool commit(const Json& doc, const QString& what, const QString& done = QString());
    SceneEditor* editor_;
    QTableWidget* table_;
    QLineEdit* clearance_;
    QToolButton* add_;
    QPushButton* remove_;
    QLabel* message_;
    bool updating_ = false;
};

} // namespace maxload
