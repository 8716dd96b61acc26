#pragma once
// The robot in 3D (Qt 3D): the track, the base, every link with its real length, the load as a
// sphere sized by m_L, start and goal markers and the tool paths as lines. Play, pause, scrub,
// speed, initial or optimal trajectory; orbit and zoom with the mouse, preset views. At each
// instant the links turn orange near a singularity of J_a and a joint at a torque limit turns red.
// A scene with a "geometry" section also shows its collision bodies (link capsules, load sphere,
// obstacles, floor); a body closer than d_min to another at that instant turns red. Before a
// solve, or after an edit, the view shows the scene's initial trajectory.

#include "IterateOverlay.h"
#include "geometry/Clearance.h"
#include "ilp/IlpSolver.h"
#include "model/Scenario.h"

#include <QTimer>
#include <QVector3D>
#include <QWidget>
#include <array>
#include <memory>
#include <optional>

namespace Qt3DCore {
class QEntity;
class QTransform;
} // namespace Qt3DCore
namespace Qt3DRender {
class QRenderCapture;
class QRenderCaptureReply;
} // namespace Qt3DRender
namespace Qt3DExtras {
class Qt3DWindow;
class QPhongMaterial;
class QPhongAlphaMaterial;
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
    /// A new or edited scene: keeps the result's trajectories when the robot has the same
    /// joints (so a moved obstacle shows against them), otherwise previews the initial
    /// trajectory (nothing, and the reason in the info line, if it cannot be built): `initial`
    /// where the caller has it, else built here.
    void setScenario(const Scenario& sc, const InitialOutcome* initial = nullptr);
    bool hasResult() const { return r_.has_value(); }
    /// The iteration inspector: each trajectory drawn as a see-through robot beside the one
    /// shown, at the same instant, with its tool path; another call replaces them, an empty
    /// list removes them (as does a new result or scene).
    void showIterates(const QList<IterateOverlay>& shown);
    int iterateCount() const { return int(ghosts_.size()); }
    /// The tool point of iterate k's robot at this instant, and its tool path's vertices.
    QVector3D iterateToolPosition(int k) const;
    const std::vector<QVector3D>& iteratePath(int k) const { return ghosts_[size_t(k)].path; }

    /// Show the instant t (s) of the chosen trajectory.
    void setTime(double t);
    double time() const { return time_; }
    /// The shown trajectory's T (s); 0 with none.
    double duration() const;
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
    /// Asks Qt 3D for the next rendered frame (the animation export): its reply's completed()
    /// carries the image; null without a scene.
    Qt3DRender::QRenderCaptureReply* captureFrame();
    /// Where world point p falls in a captured frame of `size` pixels (the camera's
    /// projection; for tests of the exported frames).
    QPointF projectToFrame(const QVector3D& p, const QSize& size) const;
    /// Collision bodies drawn (0 without a geometry section), and which are closer than d_min
    /// to another body at this instant (indices into RobotGeometry::world()).
    int geometryBodyCount() const { return int(bodyTransforms_.size()); }
    std::vector<int> tooCloseBodies() const { return tooClose_; }
    QString bodyName(int body) const;
    QString infoText() const;
    /// The tool paths drawn as lines, the vertices of each (the initial trajectory's first,
    /// then the optimal one's after a solve).
    const std::vector<std::vector<QVector3D>>& toolPathLines() const { return toolPaths_; }
    /// Below d_min by more than this (m) counts as too close: the pose between two nodes is
    /// interpolated, and the ILP keeps d_min at the nodes and 3 points between them.
    static constexpr double kTooCloseTolerance = 1e-4;

signals:
    /// The instant shown changed (s): a scrub, the animation, a new trajectory.
    void timeChanged(double t);

public slots:
    void viewFront();
    void viewTop();
    void viewIso();

private:
    void buildScene();
    void buildGeometry();
    void buildBody(int body);
    std::vector<QObject*> addShape(Qt3DCore::QEntity* e, const ShapeSpec& shape, bool load,
                                   QColor color, float alpha);
    void addToolPath(const Trajectory& t, QColor colour);
    void buildBase();
    void addZmpTrace(const StabilityReport& s, QColor colour);
    void updatePose();
    // updatePose's steps
    void markHighlights(const Trajectory& t, int node);
    void placeLinks(const VecX& q, double loadMass);
    /// Each drawn link's ends at q (segments_' order; a column down to the carriage under a
    /// joint on the base with no offset to the next).
    std::vector<std::pair<QVector3D, QVector3D>>
    segmentEnds(const VecX& q, const std::vector<Eigen::Isometry3d>& frames) const;
    void placeIterates();
    std::vector<QVector3D> toolPathVertices(const Trajectory& t) const;
    void placeBase(const Trajectory& t, int j, double s, const VecX& q);
    QString placeBodies(const VecX& q, double loadMass);
    void showInfo(const Trajectory& t, int node, const QString& clearance);
    const Trajectory* current() const;

    Qt3DExtras::Qt3DWindow* window_;
    Qt3DRender::QRenderCapture* capture_ = nullptr; ///< in the frame graph once asked for
    Qt3DCore::QEntity* root_ = nullptr;
    Qt3DCore::QEntity* dynamicRoot_ = nullptr;
    std::vector<Qt3DCore::QTransform*> linkTransforms_;
    std::vector<Qt3DExtras::QPhongMaterial*> linkMaterials_;
    std::vector<std::pair<int, int>> segments_;     ///< (joint, child joint or -1 for the tool)
    std::vector<std::vector<QVector3D>> toolPaths_; ///< the tool paths drawn (toolPathLines)
    /// the inspector's iterates: their links and tool point, placed at each instant
    struct Ghost {
        IterateOverlay overlay;
        Qt3DCore::QEntity* root = nullptr; ///< under dynamicRoot_: goes with the scene
        std::vector<Qt3DCore::QTransform*> links;
        Qt3DCore::QTransform* tool = nullptr;
        std::vector<QVector3D> path;
    };
    std::vector<Ghost> ghosts_;
    Qt3DCore::QTransform* loadTransform_ = nullptr;
    Qt3DCore::QTransform* baseTransform_ = nullptr;
    float carriageDrop_ = 0.6f; ///< the carriage's centre below the rail's frame, m
    /// A base with a support polygon: its edges on the floor (moving with the base), a
    /// differential drive's chassis and wheels (turning by their integrated speeds), and the
    /// ZMP at this instant (red outside the polygon).
    std::vector<Qt3DCore::QTransform*> polygonEdges_;
    Qt3DCore::QTransform* chassisTransform_ = nullptr;
    std::array<Qt3DCore::QTransform*, 2> wheelTransforms_{};
    Qt3DCore::QTransform* zmpTransform_ = nullptr;
    Qt3DExtras::QPhongMaterial* zmpMaterial_ = nullptr;
    bool zmpOutside_ = false;
    /// each wheel's angle at the nodes of the trajectory shown (computed once per trajectory)
    MatX wheelAngles_;
    const Trajectory* wheelAnglesOf_ = nullptr;

public:
    /// The ZMP at this instant is outside the support polygon (false without one).
    bool zmpOutside() const { return zmpOutside_; }
    /// The support polygon's edges drawn on the floor (0 without one).
    int supportEdgeCount() const { return int(polygonEdges_.size()); }

private:
    std::optional<Scenario> sc_;
    std::optional<IlpResult> r_;
    std::optional<Trajectory> preview_;       ///< the initial trajectory, shown without a result
    std::unique_ptr<RobotGeometry> geometry_; ///< refers to *sc_: reset before sc_ changes
    std::vector<Qt3DCore::QTransform*> bodyTransforms_;
    std::vector<std::vector<QObject*>> bodyMaterials_; ///< Phong materials ("diffuse")
    std::vector<QColor> bodyColors_;
    std::vector<int> tooClose_;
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
