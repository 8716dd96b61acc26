#pragma once
// Every value of the scene document as an editable tree: links (mass, COM, inertia), motors
// (K1, K2), limits, task (start, goal, T, m, beta profile, time law, the prescribed-joint
// torque switch) and solver settings. An edit is validated by the core as typed: a bad value
// shows the core's message beside the field and leaves the scenario unchanged; a good one is
// an undoable command (QUndoStack).

#include "scene/SceneLoader.h"
#include "trajectory/InitialTrajectory.h"

#include <QTreeWidget>
#include <QUndoStack>
#include <functional>
#include <optional>

namespace maxload {

class SceneEditor : public QTreeWidget {
    Q_OBJECT
public:
    explicit SceneEditor(QUndoStack* undo, QWidget* parent = nullptr);

    /// Show a document (resets the edits' messages; the undo stack is the owner's).
    void setDocument(const Json& doc);
    const Json& document() const { return doc_; }
    /// The document as the core reads it, parsed once per change for every view (null when the
    /// document is not a valid scene, e.g. before one is opened).
    const Scenario* scenario() const { return scenario_ ? &*scenario_ : nullptr; }
    /// Why scenario() is null: the core's message.
    QString scenarioError() const { return scenarioError_; }
    /// The scenario's initial trajectory or why it has none, built once per change (empty
    /// without a scenario).
    const InitialOutcome& initial() const { return initial_; }

    /// Edit the value at a dotted path as if typed; returns false (and shows why) if the core
    /// rejects it. Used by the tree's delegate and by tests.
    bool setValue(const QString& dottedPath, const QString& text);
    /// Replace the document by an edited one (add or remove an element, change a shape) as
    /// one undoable command named `what`; returns false, with the core's message in *error,
    /// if the core rejects it (the document stays as it was).
    bool setEditedDocument(const Json& candidate, const QString& what, QString* error = nullptr);
    QString messageFor(const QString& dottedPath) const;
    /// The core's message for the last refused setValue() (empty after an accepted one).
    QString lastError() const { return lastError_; }
    QString valueFor(const QString& dottedPath) const;
    QString unitFor(const QString& dottedPath) const;

    /// Applied by the undo commands: replace the document and rebuild the scenario.
    void applyDocument(const Json& doc);

signals:
    /// A new valid document (after an edit, undo or redo).
    void documentChanged(const maxload::Json& doc);
    /// The shown document changed (loaded, edited, undone): views of it refresh.
    void documentShown();

private:
    void rebuild();
    void show(const Json& doc);
    void addNode(QTreeWidgetItem* parent, const QString& label, const QString& path, const Json& v);
    QTreeWidgetItem* itemFor(const QString& dottedPath) const;
    void onItemChanged(QTreeWidgetItem* item, int column);

    QUndoStack* undo_;
    Json doc_;
    std::optional<Scenario> scenario_; ///< of doc_
    QString scenarioError_;
    InitialOutcome initial_; ///< of scenario_
    bool updating_ = false;
    QString lastError_;
};

} // namespace maxload
