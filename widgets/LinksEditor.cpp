#include "LinksEditor.h"

#include "SceneDocument.h"
#include "SceneEditor.h"
#include "scene/SceneLoader.h"

#include <Eigen/Eigenvalues>
#include <QComboBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <cmath>

namespace maxload {

LinksEditor::LinksEditor(SceneEditor* editor, QWidget* parent)
    : QWidget(parent), editor_(editor), joints_(new QComboBox), length_(new QLabel),
      inertiaMark_(new QLabel), message_(new QLabel), mass_(new QLineEdit) {
    auto* form = new QFormLayout(this);
    form->addRow(tr("Joint"), joints_);
    form->addRow(tr("Link length [m]"), length_);
    length_->setToolTip(tr("the offset to the next joint (or to the tool point): edit it as that "
                           "joint's origin in All values"));
    form->addRow(tr("Mass [kg]"), mass_);
    auto* com = new QHBoxLayout;
    for (int k = 0; k < 3; ++k) {
        com_[k] = new QLineEdit;
        com_[k]->setPlaceholderText(QString("xyz"[k]));
        com->addWidget(com_[k]);
        connect(com_[k], &QLineEdit::editingFinished, this,
                [this, k] { editCom(k, com_[k]->text()); });
    }
    com->addWidget(new QLabel(tr("m")));
    form->addRow(tr("Centre of mass"), com);
    auto* grid = new QGridLayout;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            inertia_[r][c] = new QLineEdit;
            grid->addWidget(inertia_[r][c], r, c);
            connect(inertia_[r][c], &QLineEdit::textEdited, this, &LinksEditor::checkInertia);
            connect(inertia_[r][c], &QLineEdit::editingFinished, this,
                    [this, r, c] { editInertia(r, c, inertia_[r][c]->text()); });
        }
    form->addRow(tr("Inertia [kg·m²]"), grid);
    form->addRow(QString(), inertiaMark_);
    for (QLabel* l : {inertiaMark_, message_}) l->setWordWrap(true);
    message_->setStyleSheet("color: #c62828");
    form->addRow(message_);
    mass_->setToolTip(tr("the link's mass, kg"));
    connect(mass_, &QLineEdit::editingFinished, this, [this] { editMass(mass_->text()); });
    connect(joints_, &QComboBox::currentIndexChanged, this, [this](int) {
        if (!updating_) refresh();
    });
    connect(editor_, &SceneEditor::documentShown, this, &LinksEditor::refresh);
}

int LinksEditor::joint() const {
    return joints_->currentIndex();
}
void LinksEditor::selectJoint(int index) {
    joints_->setCurrentIndex(index);
}
QString LinksEditor::inertiaMark() const {
    return inertiaMark_->text();
}
QString LinksEditor::length() const {
    return length_->text();
}
QString LinksEditor::message() const {
    return message_->text();
}

QString LinksEditor::jointPath() const {
    return "joints." + joints_->currentText();
}

void LinksEditor::refresh() {
    updating_ = true;
    const Json& doc = editor_->document();
    const Json* joints = jsonAt(doc, {"joints"});
    const int keep = std::max(0, joints_->currentIndex());
    joints_->clear();
    if (joints && joints->is_array())
        for (const auto& j : *joints) joints_->addItem(fieldText(j.value("name", Json())));
    joints_->setCurrentIndex(std::min(keep, joints_->count() - 1));
    const int i = joints_->currentIndex();
    if (i >= 0) {
        const Json& jj = (*joints)[size_t(i)];
        length_->setText(QString::number(linkLength(doc, jj), 'g', 6));
        const Json* m = jsonAt(jj, {"body", "mass"});
        mass_->setText(m ? fieldText(*m) : QString());
        const Json* c = jsonAt(jj, {"body", "com"});
        for (int k = 0; k < 3; ++k)
            com_[k]->setText(c && c->is_array() && c->size() == 3 ? fieldText((*c)[size_t(k)])
                                                                  : QString("0"));
        const Json* I = jsonAt(jj, {"body", "inertia"});
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 3; ++col)
                inertia_[r][col]->setText(I && I->is_array() && I->size() == 3 &&
                                                  (*I)[size_t(r)].is_array() &&
                                                  (*I)[size_t(r)].size() == 3
                                              ? fieldText((*I)[size_t(r)][size_t(col)])
                                              : QString("0"));
    }
    updating_ = false;
    checkInertia();
}

/// The grid as typed: every entry a number, the matrix symmetric, its eigenvalues >= 0 (to
/// rounding), as the scene loader requires.
void LinksEditor::checkInertia() {
    Eigen::Matrix3d I;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            bool ok = false;
            I(r, c) = inertia_[r][c]->text().toDouble(&ok);
            if (!ok) {
                inertiaMark_->setText(tr("entry (%1, %2) is not a number").arg(r + 1).arg(c + 1));
                inertiaMark_->setStyleSheet("color: #c62828");
                return;
            }
        }
    const double scale = std::max(1e-12, I.cwiseAbs().maxCoeff());
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
        inertiaMark_->setText(tr("not symmetric"));
        inertiaMark_->setStyleSheet("color: #c62828");
        return;
    }
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    const bool psd = ev.minCoeff() >= -1e-9 * scale;
    inertiaMark_->setText(
        (psd ? tr("symmetric, positive semi-definite") : tr("NOT positive semi-definite")) +
        tr("; eigenvalues %1, %2, %3 kg·m²")
            .arg(ev(0), 0, 'g', 4)
            .arg(ev(1), 0, 'g', 4)
            .arg(ev(2), 0, 'g', 4));
    inertiaMark_->setStyleSheet(psd ? "color: #1a7f37" : "color: #c62828");
}

bool LinksEditor::commit(const QString& key, const QString& value) {
    if (updating_) return true;
    const QString path = jointPath() + ".body." + key;
    try { // a revisited value makes no undo step
        const Json* now = jsonAt(editor_->document(), {"joints"});
        if (now && joint() >= 0 &&
            parseSceneValue(value.toStdString(), "") == (*now)[size_t(joint())]
                                                            .value("body", Json::object())
                                                            .value(key.toStdString(), Json()))
            return true;
    } catch (const std::exception&) {
    }
    const bool ok = editor_->setValue(path, value);
    message_->setText(ok ? QString() : editor_->lastError());
    if (!ok) refresh();
    return ok;
}

bool LinksEditor::editMass(const QString& t) {
    mass_->setText(t);
    return commit("mass", t.trimmed());
}

bool LinksEditor::editCom(int axis, const QString& t) {
    com_[axis]->setText(t);
    QStringList xyz;
    for (int k = 0; k < 3; ++k) xyz << com_[k]->text().trimmed();
    return commit("com", "[" + xyz.join(", ") + "]");
}

QString LinksEditor::commitInertia() {
    QStringList rows;
    for (int r = 0; r < 3; ++r) {
        QStringList row;
        for (int c = 0; c < 3; ++c) row << inertia_[r][c]->text().trimmed();
        rows << "[" + row.join(", ") + "]";
    }
    return "[" + rows.join(", ") + "]";
}

bool LinksEditor::editInertia(int row, int column, const QString& t) {
    inertia_[row][column]->setText(t);
    checkInertia();
    return commit("inertia", commitInertia());
}

} // namespace maxload
