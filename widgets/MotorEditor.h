#pragma once
// The motors: K1 and K2 of every actuator (a rail's: every joint; a differential drive's: its
// wheels' shared motor, then the arm's) with their units, and beside them the selected one's
// torque-speed window (eqs. 36-37), drawn live as the constants are typed: the motor's two
// lines, the plan's window less task.torque_reserve, and the last result's operating points
// (qd, tau) at the nodes. Edits go through the scene editor, so the core validates them and the
// undo stack holds them; a refused value shows the core's message under the table.

#include "TableChartEditor.h"
#include "ilp/IlpSolver.h"

#include <optional>

namespace maxload {

class MotorEditor : public TableChartEditor {
    Q_OBJECT
public:
    explicit MotorEditor(SceneEditor* editor, QWidget* parent = nullptr);
    enum Column { Joint, K1, K2, ColumnCount };
    /// Type a value into the row of joint `row`; returns whether the core accepted it.
    bool edit(int row, int column, const QString& text) override;
    /// The joint whose window is drawn.
    void selectJoint(int row);
    /// The last result's operating points (none: cleared).
    void setResult(const IlpResult* r);

private:
    void refresh();
    void drawWindow();
    QString pathFor(int row, int column) const;

    std::optional<Trajectory> result_; ///< the last result's trajectory
    int joint_ = 0;
};

} // namespace maxload
