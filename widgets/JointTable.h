#pragma once
// Links and motors at a glance: one row per joint with its body's mass, centre of mass and
// principal inertia, its motor constants K1 and K2 and its limits, with units. Edits go through
// the scene editor, so they are validated by the core and undoable like any other.

#include <QTableWidget>

namespace maxload {

class SceneEditor;

class JointTable : public QTableWidget {
    Q_OBJECT
public:
    explicit JointTable(SceneEditor* editor, QWidget* parent = nullptr);
    /// Refill from the editor's document.
    void refresh();
    /// Type a value into row (joint index) and column; returns whether the core accepted it.
    bool edit(int row, int column, const QString& text);

    enum Column { Name, Length, Mass, Com, Inertia, K1, K2, Lower, Upper, ColumnCount };

private:
    QString pathFor(int row, int column) const;
    SceneEditor* editor_;
    bool updating_ = false;
};

} // namespace maxload
