#include "TableChartEditor.h"

#include "ChartExport.h"

#include "SceneEditor.h"

#include <QChart>
#include <QChartView>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace maxload {

TableChartEditor::TableChartEditor(SceneEditor* editor, const QStringList& columns, QWidget* parent)
    : QWidget(parent), editor_(editor), table_(new QTableWidget), message_(new QLabel),
      chart_(new QChart), view_(new QChartView(chart_)) {
    table_->setColumnCount(int(columns.size()));
    table_->setHorizontalHeaderLabels(columns);
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->verticalHeader()->hide();
    table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
    followPalette(chart_);
    message_->setWordWrap(true);
    message_->setStyleSheet("color: #c62828");
    chart_->legend()->setAlignment(Qt::AlignBottom);
    chart_->setMargins(QMargins(2, 2, 2, 2));
    view_->setRenderHint(QPainter::Antialiasing);
    view_->setMinimumHeight(220);
    view_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Expanding);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(table_);
    layout->addWidget(message_);
    layout->addWidget(view_, 1);
    connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
        if (!updating_) edit(item->row(), item->column(), item->text());
    });
}

QString TableChartEditor::message() const {
    return message_->text();
}

void TableChartEditor::showOutcome(bool accepted) {
    message_->setText(accepted ? QString() : editor_->lastError());
}

void TableChartEditor::clearChart() {
    chart_->removeAllSeries();
    for (auto* a : chart_->axes()) chart_->removeAxis(a), delete a;
}

} // namespace maxload
