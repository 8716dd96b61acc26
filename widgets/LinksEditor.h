#pragma once
// The links: for the joint chosen, its link's length (the offset to the next joint or to the
// tool point, read-only: it is the child's origin), mass, centre of mass as x, y, z and inertia
// as a 3x3 grid. The grid's symmetry and positive semi-definiteness, the scene loader's rule
// for an inertia tensor, are shown as it is typed. The scene editor takes each accepted value
// (validated by the core, undoable); the core's reason for a refusal appears under the form.

#include <QWidget>

class QComboBox;
class QLineEdit;
class QLabel;

namespace maxload {

class SceneEditor;

class LinksEditor : public QWidget {
    Q_OBJECT
public:
    explicit LinksEditor(SceneEditor* editor, QWidget* parent = nullptr);
    void selectJoint(int index);
    int joint() const;
    /// Type and accept: the mass, a COM coordinate (0..2) or an inertia entry (row, column).
    bool editMass(const QString& text);
    bool editCom(int axis, const QString& text);
    bool editInertia(int row, int column, const QString& text);
    /// The inertia grid's mark as typed: "symmetric, positive semi-definite ..." or why not.
    QString inertiaMark() const;
    QString length() const;
    QString message() const; ///< the core's message for the last refused edit, or empty

private:
    void refresh();
    void checkInertia();
    bool commit(const QString& key, const QString& value);
    QString commitInertia();
    QString jointPath() const;

    SceneEditor* editor_;
    QComboBox* joints_;
    QLabel *length_, *inertiaMark_, *message_;
    QLineEdit* mass_;
    QLineEdit* com_[3];
    QLineEdit* inertia_[3][3];
    bool updating_ = false;
};

} // namespace maxload
