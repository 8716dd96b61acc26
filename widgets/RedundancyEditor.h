#pragma once
// The redundancy (the paper's beta, the elbow angle): per function its value at the start and
// at the goal, shown in degrees and stored in radians, and beside them a live chart of each
// function over the motion (on the task's time law) with the joint it prescribes, as the
// initial trajectory has them. Edits go through the scene editor (the core validates, the undo
// stack holds them); a refused value shows the core's message under the table.

#include "TableChartEditor.h"

namespace maxload {

class RedundancyEditor : public TableChartEditor {
    Q_OBJECT
public:
    explicit RedundancyEditor(SceneEditor* editor, QWidget* parent = nullptr);
    enum Column { Function, Start, End, ColumnCount };
    /// Type a value in degrees into the row of function `row`; returns whether the core took it.
    bool edit(int row, int column, const QString& degrees) override;

private:
    void refresh();
    void drawProfiles();
};

} // namespace maxload
