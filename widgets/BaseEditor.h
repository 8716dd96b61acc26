#pragma once
// The base: its kind (a rail, or a differential drive, converted by the core with what the
// other kind needs), a drive's wheels (radius, track width, axle offset, spin inertia, the
// wheel motor, the no-slip tolerance) and casters, and the tip-over section (the rows on or
// off, the margin, the floor's height, the support polygon). A live top view in the base
// frame draws the support polygon, the polygon less its margin, the wheels, the casters, the
// arm's mount and where the robot's centre of mass stands at rest at the start; the mark under
// it says whether the robot stands. Edits go through the scene editor (the core validates, the
// undo stack holds them); a refused value shows the core's message under the form.

#include <QWidget>
#include <utility>

class QChart;
class QCheckBox;
class QComboBox;
class QGroupBox;
class QLabel;
class QLineEdit;
class QTableWidget;

namespace maxload {

class SceneEditor;
struct StabilityMargin;

class BaseEditor : public QWidget {
    Q_OBJECT
public:
    explicit BaseEditor(SceneEditor* editor, QWidget* parent = nullptr);
    enum Field {
        WheelRadius,
        TrackWidth,
        AxleOffset,
        WheelInertia,
        MotorK1,
        MotorK2,
        SlipTolerance,
        Margin,
        FloorHeight,
        FieldCount
    };
    /// Type a value into a field and accept it; returns whether the core took it.
    bool edit(Field field, const QString& text);
    QLineEdit* field(Field f) const { return fields_[f]; }
    /// Put the robot on another kind of base ("rail" or "differential_drive") as one undoable
    /// step (scene/BaseConversion.h); notes() then says what else changed.
    bool setKind(const QString& kind);
    QString kind() const; ///< as the scene has it: "rail", "differential_drive" or "fixed"
    /// The tip-over rows on or off (a rail without a polygon gets a square to edit).
    bool setStabilityEnabled(bool on);

    /// The casters' and the polygon's vertices, x and y in the base frame, m.
    enum class Points { Casters, Polygon };
    bool editPoint(Points which, int row, int column, const QString& text);
    /// Adds a vertex (an empty polygon: the drive's contacts' hull, or a square) after `row`
    /// (-1: the last).
    bool addPoint(Points which, int row = -1);
    bool removePoint(Points which, int row);
    QTableWidget* table(Points which) const;

    QChart* preview() const { return preview_; }
    QString message() const;   ///< the core's message for the last refused edit, or empty
    QString notes() const;     ///< what the last change of kind did beyond the base's joints
    QString standMark() const; ///< where the centre of mass stands at rest at the start
    QString legend() const;    ///< the preview's key, as plain text
    QSize sizeHint() const override { return {340, 760}; }

private:
    void refresh();
    void fillPoints(QTableWidget* t, const QStringList& xs, const QStringList& ys);
    void drawPreview(const StabilityMargin* atRest);
    void updateStandMark(const StabilityMargin* atRest);
    bool commit(const QStringList& keys, const QString& text);
    /// Shows the outcome of an edit (the core's message, or none) and returns whether it took.
    bool accept(bool ok, const QString& error);
    bool accept(const std::pair<bool, QString>& outcome);

    SceneEditor* editor_;
    QComboBox* kind_;
    QLabel *joints_, *message_, *notes_, *standMark_, *polygonHint_, *legend_;
    QGroupBox *drive_, *stability_;
    QCheckBox* enabled_;
    QLineEdit* fields_[FieldCount];
    QTableWidget *casters_, *polygon_;
    QChart* preview_;
    bool updating_ = false;
};

} // namespace maxload
