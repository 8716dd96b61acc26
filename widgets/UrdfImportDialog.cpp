#include "UrdfImportDialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace maxload {

namespace {
QComboBox* linkBox(const UrdfSummary& s, const std::string& selected) {
    auto* box = new QComboBox;
    for (const auto& l : s.links) box->addItem(QString::fromStdString(l));
    box->setCurrentText(QString::fromStdString(selected));
    return box;
}
} // namespace

UrdfImportDialog::UrdfImportDialog(const QString& path, const UrdfSummary& summary, QWidget* parent)
    : QDialog(parent), summary_(summary) {
    setWindowTitle(tr("Import URDF"));
    setObjectName("urdfImportDialog");
    auto* form = new QFormLayout;
    form->addRow(tr("Robot:"), new QLabel(tr("%1 (%2)").arg(QString::fromStdString(summary.name),
                                                            QFileInfo(path).fileName())));
    baseLink_ = linkBox(summary, summary.rootLink);
    baseLink_->setToolTip(tr("The link the robot is mounted by; the links above it are left out"));
    form->addRow(tr("&Base link:"), baseLink_);
    toolLink_ = linkBox(summary, summary.defaultToolLink);
    toolLink_->setObjectName("toolLink");
    toolLink_->setToolTip(tr("The link that carries the tool point, where the load m_L sits"));
    form->addRow(tr("&Tool link:"), toolLink_);
    auto* point = new QHBoxLayout;
    for (auto*& spin : toolPoint_) {
        spin = new QDoubleSpinBox;
        spin->setRange(-10, 10);
        spin->setDecimals(4);
        spin->setSingleStep(0.01);
        spin->setSuffix(" m");
        point->addWidget(spin);
    }
    form->addRow(tr("Tool point (x, y, z in the tool link):"), point);

    joints_ = new QTableWidget(static_cast<int>(summary.joints.size()), Columns);
    joints_->setObjectName("urdfJoints");
    joints_->setHorizontalHeaderLabels({tr("Joint"), tr("Type"), tr("Lock"), tr("at")});
    joints_->verticalHeader()->hide();
    joints_->horizontalHeader()->setSectionResizeMode(Name, QHeaderView::Stretch);
    for (int r = 0; r < joints_->rowCount(); ++r) {
        const auto& j = summary.joints[static_cast<size_t>(r)];
        auto* name = new QTableWidgetItem(QString::fromStdString(j.name));
        name->setFlags(Qt::ItemIsEnabled);
        joints_->setItem(r, Name, name);
        const bool continuous = !std::isfinite(j.lower);
        auto* type = new QTableWidgetItem(j.type == JointType::Prismatic
                                              ? tr("prismatic")
                                              : (continuous ? tr("continuous") : tr("revolute")));
        type->setFlags(Qt::ItemIsEnabled);
        if (!j.mimics.empty())
            type->setToolTip(tr("mimics %1: MaxLoad has no coupled joints, so it is locked")
                                 .arg(QString::fromStdString(j.mimics)));
        joints_->setItem(r, Type, type);
        auto* lock = new QCheckBox;
        lock->setChecked(!j.mimics.empty()); // a mimic joint must be locked
        lock->setEnabled(j.mimics.empty());
        auto* value = new QDoubleSpinBox;
        value->setDecimals(6);
        value->setRange(std::isfinite(j.lower) ? j.lower : -1e4,
                        std::isfinite(j.upper) ? j.upper : 1e4);
        value->setValue(std::clamp(0.0, value->minimum(), value->maximum()));
        value->setSuffix(j.type == JointType::Prismatic ? " m" : " rad");
        value->setEnabled(lock->isChecked());
        connect(lock, &QCheckBox::toggled, value, &QWidget::setEnabled);
        connect(lock, &QCheckBox::toggled, this, &UrdfImportDialog::updateCount);
        joints_->setCellWidget(r, Lock, lock);
        joints_->setCellWidget(r, Value, value);
    }
    joints_->resizeColumnsToContents();
    count_ = new QLabel;
    collision_ = new QCheckBox(
        tr("&Collision bodies from the URDF's <collision> shapes (%1 of %2 are meshes: their "
           "convex hulls, or a capsule along the link where the file is not found)")
            .arg(summary.collisionMeshes)
            .arg(summary.collisionShapes));
    collision_->setObjectName("collisionBodies");
    collision_->setEnabled(summary.collisionShapes > 0);
    collision_->setToolTip(tr("Clearances to obstacles, the floor and each other then hold for "
                              "them (docs/urdf.md)"));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("&Import"));
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(new QLabel(tr("Joints (the file's order, the order of q):")));
    layout->addWidget(joints_);
    layout->addWidget(count_);
    layout->addWidget(collision_);
    layout->addWidget(buttons);
    updateCount();
    resize(560, 480);
}

void UrdfImportDialog::updateCount() {
    const UrdfImportOptions o = options();
    const int moving = joints_->rowCount() - static_cast<int>(o.locked.size());
    count_->setText(tr("%1 moving joint(s); the tool point takes 3, redundancy functions hold "
                       "the rest (a starter task: edit it after the import)")
                        .arg(moving));
}

bool UrdfImportDialog::collisionBodies() const {
    return collision_->isEnabled() && collision_->isChecked();
}

UrdfImportOptions UrdfImportDialog::options() const {
    UrdfImportOptions o;
    o.baseLink = baseLink_->currentText().toStdString();
    o.toolLink = toolLink_->currentText().toStdString();
    o.toolPoint = Vec3(toolPoint_[0]->value(), toolPoint_[1]->value(), toolPoint_[2]->value());
    for (int r = 0; r < joints_->rowCount(); ++r) {
        const auto* lock = qobject_cast<QCheckBox*>(joints_->cellWidget(r, Lock));
        const auto* value = qobject_cast<QDoubleSpinBox*>(joints_->cellWidget(r, Value));
        const auto& j = summary_.joints[static_cast<size_t>(r)];
        // (the box rounds its range to its decimals: a lock at a limit stays within it)
        if (lock && lock->isChecked() && value)
            o.locked[j.name] = std::clamp(value->value(), std::isfinite(j.lower) ? j.lower : -1e4,
                                          std::isfinite(j.upper) ? j.upper : 1e4);
    }
    return o;
}

} // namespace maxload
