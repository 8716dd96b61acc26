#pragma once
// The task: start and goal of the tool as x, y, z in metres, each with a reachability mark (the
// initial trajectory is built as the values are accepted: the point inside the workspace and
// the joint limits, an IK branch found, det(J_a) away from zero), and the motion time, the
// number of intervals and the time law. Edits go through the scene editor (the core validates,
// the undo stack holds them); a refused value shows the core's message under the form.

#include <QWidget>

class QComboBox;
class QLabel;
class QLineEdit;

namespace maxload {

class SceneEditor;

class TaskEditor : public QWidget {
    Q_OBJECT
public:
    explicit TaskEditor(SceneEditor* editor, QWidget* parent = nullptr);
    enum Field { StartX, StartY, StartZ, GoalX, GoalY, GoalZ, Duration, Points, FieldCount };
    /// Type a value into a field and accept it; returns whether the core took it.
    bool edit(Field field, const QString& text);
    bool setTimeLaw(const QString& law);
    QLineEdit* field(Field f) const { return fields_[f]; }
    /// The marks: "reachable ..." or why not, for the start and the goal.
    QString startMark() const;
    QString goalMark() const;
    QString message() const; ///< the core's message for the last refused edit, or empty

private:
    void refresh();
    void updateMarks();
    bool commit(Field field);

    SceneEditor* editor_;
    QLineEdit* fields_[FieldCount];
    QComboBox* timeLaw_;
    QLabel *startMark_, *goalMark_, *message_;
    bool updating_ = false;
};

} // namespace maxload
