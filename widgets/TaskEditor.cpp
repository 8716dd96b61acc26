#include "TaskEditor.h"

#include "SceneDocument.h"
#include "SceneEditor.h"
#include "kinematics/Kinematics.h"
#include "scene/SceneLoader.h"
#include "trajectory/InitialTrajectory.h"

#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <cmath>

namespace maxload {

namespace {
const char* kPaths[] = {"task.start", "task.start", "task.start",    "task.goal",
                        "task.goal",  "task.goal",  "task.duration", "task.points"};

/// Whether `text` is the value the document holds at the dotted task path already.
bool unchanged(const Json& doc, const QString& path, const QString& text) {
    const std::string key = path.section('.', 1).toStdString();
    if (!doc.contains("task") || !doc["task"].is_object() || !doc["task"].contains(key))
        return false;
    try {
        return parseSceneValue(text.toStdString(), "/task/" + key) == doc["task"][key];
    } catch (const std::exception&) {
        return false; // not a value: setValue says why
    }
}

} // namespace

TaskEditor::TaskEditor(SceneEditor* editor, QWidget* parent)
    : QWidget(parent), editor_(editor), timeLaw_(new QComboBox), startMark_(new QLabel),
      goalMark_(new QLabel), message_(new QLabel) {
    for (int f = 0; f < FieldCount; ++f) {
        fields_[f] = new QLineEdit;
        fields_[f]->setObjectName(QString("taskField%1").arg(f));
        connect(fields_[f], &QLineEdit::editingFinished, this,
                [this, f] { commit(static_cast<Field>(f)); });
    }
    auto point = [this](Field x, const QString& tip) {
        auto* row = new QHBoxLayout;
        for (int k = 0; k < 3; ++k) {
            fields_[x + k]->setPlaceholderText(QString("xyz"[k]));
            fields_[x + k]->setToolTip(tip.arg(QChar("xyz"[k])));
            row->addWidget(fields_[x + k]);
        }
        row->addWidget(new QLabel(tr("m")));
        return row;
    };
    timeLaw_->addItems({"cubic", "quintic"});
    timeLaw_->setToolTip(tr("the rest-to-rest law s(u), u = t/T: cubic 3u² − 2u³, quintic "
                            "10u³ − 15u⁴ + 6u⁵"));
    connect(timeLaw_, &QComboBox::activated, this,
            [this](int) { setTimeLaw(timeLaw_->currentText()); });
    for (QLabel* l : {startMark_, goalMark_, message_}) l->setWordWrap(true);
    message_->setStyleSheet("color: #c62828");
    message_->setObjectName("taskMessage");
    fields_[Duration]->setToolTip(tr("the motion time T, s (an expression such as 2*pi works)"));
    fields_[Points]->setToolTip(tr("the number of intervals m of the transcription"));
    auto* form = new QFormLayout(this);
    form->addRow(tr("Start"), point(StartX, tr("start of the tool, %1 in m")));
    form->addRow(QString(), startMark_);
    form->addRow(tr("Goal"), point(GoalX, tr("goal of the tool, %1 in m")));
    form->addRow(QString(), goalMark_);
    form->addRow(tr("Duration T [s]"), fields_[Duration]);
    form->addRow(tr("Intervals m"), fields_[Points]);
    form->addRow(tr("Time law"), timeLaw_);
    form->addRow(message_);
    connect(editor_, &SceneEditor::documentShown, this, &TaskEditor::refresh);
}

QString TaskEditor::startMark() const {
    return startMark_->text();
}
QString TaskEditor::goalMark() const {
    return goalMark_->text();
}
QString TaskEditor::message() const {
    return message_->text();
}

void TaskEditor::refresh() {
    updating_ = true;
    const Json& doc = editor_->document();
    const Json task =
        doc.contains("task") && doc["task"].is_object() ? doc["task"] : Json::object();
    for (int p = 0; p < 2; ++p) {
        const Json v = task.value(p == 0 ? "start" : "goal", Json::array());
        for (int k = 0; k < 3; ++k)
            fields_[3 * p + k]->setText(v.is_array() && v.size() == 3 ? fieldText(v[size_t(k)])
                                                                      : QString());
    }
    fields_[Duration]->setText(fieldText(task.value("duration", Json())));
    fields_[Points]->setText(fieldText(task.value("points", Json())));
    timeLaw_->setCurrentText(QString::fromStdString(task.value("time_law", std::string("cubic"))));
    updating_ = false;
    updateMarks();
}

/// The marks from the initial trajectory as it is built: an error names /task/start or
/// /task/goal (or the path between them); else both ends with their det(J_a).
void TaskEditor::updateMarks() {
    auto mark = [](QLabel* l, bool ok, const QString& text) {
        l->setText((ok ? QString::fromUtf8("\u2714 ") : QString::fromUtf8("\u2716 ")) + text);
        l->setStyleSheet(ok ? "color: #1a7f37" : "color: #c62828");
    };
    const Scenario* sc = editor_->scenario();
    if (!sc) { // no scene: nothing to judge
        startMark_->clear(), goalMark_->clear();
        return;
    }
    if (const auto& t = editor_->initial().trajectory) {
        auto reached = [&](int j) {
            return tr("reachable; det(J_a) = %1")
                .arg(augmentedJacobianDeterminant(sc->model, t->q.col(j)), 0, 'g', 3);
        };
        mark(startMark_, true, reached(0));
        mark(goalMark_, true, reached(t->points));
    } else {
        QStringList start, goal;
        for (const auto& issue : editor_->initial().issues) {
            const QString text = QString::fromStdString(issue.text());
            (QString::fromStdString(issue.pointer).startsWith("/task/start") ? start : goal)
                << text;
        }
        if (start.isEmpty())
            mark(startMark_, true, tr("reachable"));
        else
            mark(startMark_, false, start.join("\n"));
        if (!goal.isEmpty()) {
            mark(goalMark_, false, goal.join("\n"));
        } else { // the path is built from the start: the goal is judged once the start holds
            goalMark_->setText(tr("not judged until the start is reachable"));
            goalMark_->setStyleSheet("color: palette(mid)");
        }
    }
}

bool TaskEditor::commit(Field field) {
    if (updating_) return true;
    QString value = fields_[field]->text().trimmed();
    if (field < Duration) { // the point as a JSON array of its three fields
        const int first = field < GoalX ? StartX : GoalX;
        QStringList xyz;
        for (int k = 0; k < 3; ++k) xyz << fields_[first + k]->text().trimmed();
        value = "[" + xyz.join(", ") + "]";
    }
    const QString path = kPaths[field];
    if (unchanged(editor_->document(), path, value)) return true; // no undo step for a revisit
    const bool ok = editor_->setValue(path, value);
    message_->setText(ok ? QString() : editor_->lastError());
    if (!ok) refresh(); // the values as they were
    return ok;
}

bool TaskEditor::edit(Field field, const QString& text) {
    fields_[field]->setText(text);
    return commit(field);
}

bool TaskEditor::setTimeLaw(const QString& law) {
    if (updating_) return true;
    const bool ok = editor_->setValue("task.time_law", law);
    message_->setText(ok ? QString() : editor_->lastError());
    if (!ok) refresh();
    return ok;
}

} // namespace maxload
