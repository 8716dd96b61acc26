#pragma once
// The robot in 3D (Qt 3D): the track, the base, every link with its real length, the load as a
// sphere sized by m_L, start and goal markers and the tool path. Play, pause, scrub, speed,
// initial or optimal trajectory; orbit and zoom with the mouse, preset views. At each instant
// the links turn orange near a singularity of J_a and a joint at a torque limit turns red.

#include "ilp/IlpSolver.h"
#include "model/Scenario.h"

#include <QTimer>
#include <QWidget>
#include <optional>

namespace Qt3DCore {
class QEntity;
class QTransform;
} // namespace Qt3DCore
namespace Qt3DExtras {
class Qt3DWindow;
class QPhongMaterial;
} // namespace Qt3DExtras
class QSlider;
class QPushButton;
class QComboBox;
class QLabel;

namespace maxload {

class RobotView : public QWidget {
    Q_OBJECT
public:
    explicit RobotView(QWidget* parent = nullptr);
    void setResult(const Scenario& sc, const IlpResult& r);
    void clearResult();

    /// Show the instant t (s) of the chosen trajectory.
    void setTime(double t);
    double time() const { return time_; }
    void setShowOptimal(bool optimal);
    void play();
    void pause();
    bool isPlaying() const { return timer_.isActive(); }

    // what is shown now, for tests
    QVector3D loadPosition() const;
    float loadRadius() const;
    bool nearSingular() const { return nearSingular_; }
    std::vector<int> jointsAtLimit() const { return atLimit_; }
    Qt3DExtras::Qt3DWindow* window3d() const { return window_; }

public slots:
    void viewFront();
    void viewTop();
    void viewIso();

private:
    void buildScene();
    void updatePose();
    const Trajectory* current() const;

    Qt3DExtras::Qt3DWindow* window_;
    Qt3DCore::QEntity* root_ = nullptr;
    Qt3DCore::QEntity* dynamicRoot_ = nullptr;
    std::vector<Qt3DCore::QTransform*> linkTransforms_;
    std::vector<Qt3DExtras::QPhongMaterial*> linkMaterials_;
    std::vector<std::pair<int, int>> segments_; ///< (joint, child joint or -1 for the tool)
    Qt3DCore::QTransform* loadTransform_ = nullptr;
    Qt3DCore::QTransform* baseTransform_ = nullptr;
    std::optional<Scenario> sc_;
    std::optional<IlpResult> r_;
    bool optimal_ = true;
    double time_ = 0.0;
    bool nearSingular_ = false;
    std::vector<int> atLimit_;
    float loadRadius_ = 0.05f;
    QTimer timer_;
    QSlider* slider_;
    QPushButton* playButton_;
    QComboBox* speed_;
    QComboBox* which_;
    QLabel* info_;
};

} // namespace maxload
