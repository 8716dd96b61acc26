#pragma once
// The layout the Motors and Redundancy editors share: a table of values over the core's
// message for a refused edit, over a live chart of what the values mean. Edits typed into the
// table come to edit(); the subclass writes them through the scene editor.

#include <QWidget>

class QChart;
class QChartView;
class QLabel;
class QTableWidget;

namespace maxload {

class SceneEditor;

class TableChartEditor : public QWidget {
    Q_OBJECT
public:
    /// Type a value into a cell; returns whether the core accepted it.
    virtual bool edit(int row, int column, const QString& text) = 0;
    QTableWidget* table() const { return table_; }
    QChart* chart() const { return chart_; }
    QString message() const; ///< the core's message for the last refused edit, or empty
    /// As narrow as the other editors of the dock: the chart and the table take what it has.
    QSize sizeHint() const override { return {340, 560}; }

protected:
    TableChartEditor(SceneEditor* editor, const QStringList& columns, QWidget* parent);
    /// Shows the outcome of an edit: clears the message, or shows the editor's reason.
    void showOutcome(bool accepted);
    /// Removes the chart's series and axes.
    void clearChart();

    SceneEditor* editor_;
    QTableWidget* table_;
    QLabel* message_;
    QChart* chart_;
    QChartView* view_;
    bool updating_ = false; ///< the table is being filled: its changes are not edits
};

} // namespace maxload
