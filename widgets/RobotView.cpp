#include "RobotView.h"

#include "transcription/Transcription.h"

#include "constraints/StabilityRows.h"
#include "dynamics/ConstrainedDynamics.h"
#include "geometry/ConvexHull.h"
#include "kinematics/Kinematics.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QToolButton>
#include <QVBoxLayout>
#include <Qt3DCore/QAttribute>
#include <Qt3DCore/QBuffer>
#include <Qt3DCore/QEntity>
#include <Qt3DCore/QGeometry>
#include <Qt3DCore/QTransform>
#include <Qt3DExtras/QCuboidMesh>
#include <Qt3DExtras/QCylinderMesh>
#include <Qt3DExtras/QForwardRenderer>
#include <Qt3DExtras/QOrbitCameraController>
#include <Qt3DExtras/QPhongAlphaMaterial>
#include <Qt3DExtras/QPhongMaterial>
#include <Qt3DExtras/QPlaneMesh>
#include <Qt3DExtras/QSphereMesh>
#include <Qt3DExtras/Qt3DWindow>
#include <Qt3DRender/QCamera>
#include <Qt3DRender/QDirectionalLight>
#include <Qt3DRender/QGeometryRenderer>
#include <Qt3DRender/QRenderCapture>
#include <cmath>
#include <numbers>

namespace maxload {

namespace {
QVector3D qv(const Vec3& v) {
    return QVector3D(float(v.x()), float(v.y()), float(v.z()));
}

Qt3DCore::QTransform* addBody(Qt3DCore::QEntity* parent, Qt3DCore::QComponent* mesh, QColor color,
                              Qt3DExtras::QPhongMaterial** materialOut = nullptr) {
    auto* e = new Qt3DCore::QEntity(parent);
    auto* mat = new Qt3DExtras::QPhongMaterial(e);
    mat->setDiffuse(color);
    mat->setAmbient(color.darker(250));
    auto* tr = new Qt3DCore::QTransform(e);
    e->addComponent(mesh);
    e->addComponent(mat);
    e->addComponent(tr);
    if (materialOut) *materialOut = mat;
    return tr;
}

void placeSegment(Qt3DCore::QTransform* tr, const QVector3D& a, const QVector3D& b) {
    const QVector3D d = b - a;
    const float len = d.length();
    tr->setTranslation((a + b) / 2);
    tr->setRotation(
        QQuaternion::rotationTo(QVector3D(0, 1, 0), len > 1e-6f ? d / len : QVector3D(0, 1, 0)));
    tr->setScale3D(QVector3D(1, std::max(len, 1e-4f), 1)); // unit cylinder stretched to the link
}

const QColor kLink(90, 110, 130), kSingular(255, 140, 0), kAtLimit(214, 39, 40),
    kLoad(230, 165, 30), kTooClose(220, 20, 20), kObstacle(160, 110, 60), kCapsule(120, 160, 200),
    kFloor(205, 205, 200);
/// Qt 3D's cylinders and planes lie along y; the scene's along z.
const QQuaternion kYToZ = QQuaternion::fromAxisAndAngle(1, 0, 0, 90);

QQuaternion qq(const Eigen::Matrix3d& R) {
    const Eigen::Quaterniond e(R);
    return QQuaternion(float(e.w()), float(e.x()), float(e.y()), float(e.z()));
}

/// A part of a collision body's drawing: a mesh at a fixed pose in the body's frame. Opaque
/// parts get an opaque material: a blended one does not write depth, so whatever is drawn
/// after it would paint over it.
/// A convex hull's faces as a mesh: every triangle with its own three vertices and its face
/// normal, so that the flat faces shade flat.
Qt3DRender::QGeometryRenderer* hullMesh(const HullPoints& points) {
    const HullFaces hull = convexHull(points);
    QByteArray data;
    data.resize(qsizetype(hull.triangles.size() * 3 * 6 * sizeof(float)));
    auto* f = reinterpret_cast<float*>(data.data());
    for (const auto& t : hull.triangles) {
        const Vec3 &a = hull.vertices[size_t(t[0])], &b = hull.vertices[size_t(t[1])],
                   &c = hull.vertices[size_t(t[2])];
        const Vec3 n = (b - a).cross(c - a).normalized();
        for (const Vec3* v : {&a, &b, &c})
            for (double x : {v->x(), v->y(), v->z(), n.x(), n.y(), n.z()}) *f++ = float(x);
    }
    auto* geometry = new Qt3DCore::QGeometry;
    auto* buffer = new Qt3DCore::QBuffer(geometry);
    buffer->setData(data);
    const auto count = uint(hull.triangles.size() * 3);
    auto attribute = [&](const QString& name, uint offset) {
        auto* a = new Qt3DCore::QAttribute(geometry);
        a->setName(name);
        a->setAttributeType(Qt3DCore::QAttribute::VertexAttribute);
        a->setVertexBaseType(Qt3DCore::QAttribute::Float);
        a->setVertexSize(3);
        a->setBuffer(buffer);
        a->setByteStride(6 * sizeof(float));
        a->setByteOffset(offset);
        a->setCount(count);
        geometry->addAttribute(a);
    };
    attribute(Qt3DCore::QAttribute::defaultPositionAttributeName(), 0);
    attribute(Qt3DCore::QAttribute::defaultNormalAttributeName(), 3 * sizeof(float));
    auto* renderer = new Qt3DRender::QGeometryRenderer;
    renderer->setGeometry(geometry);
    renderer->setPrimitiveType(Qt3DRender::QGeometryRenderer::Triangles);
    return renderer;
}

QObject* addPart(Qt3DCore::QEntity* body, Qt3DCore::QComponent* mesh, QColor color, float alpha,
                 const QVector3D& at = {}, const QQuaternion& turn = {}) {
    Qt3DCore::QTransform* tr = nullptr;
    QObject* mat = nullptr;
    if (alpha < 1.0f) {
        auto* e = new Qt3DCore::QEntity(body);
        auto* m = new Qt3DExtras::QPhongAlphaMaterial(e);
        m->setDiffuse(color), m->setAmbient(color.darker(250)), m->setAlpha(alpha);
        tr = new Qt3DCore::QTransform(e);
        e->addComponent(mesh);
        e->addComponent(m);
        e->addComponent(tr);
        mat = m;
    } else {
        Qt3DExtras::QPhongMaterial* m = nullptr;
        tr = addBody(body, mesh, color, &m);
        mat = m;
    }
    tr->setTranslation(at);
    tr->setRotation(turn);
    return mat;
}
} // namespace

RobotView::RobotView(QWidget* parent) : QWidget(parent), window_(new Qt3DExtras::Qt3DWindow) {
    window_->defaultFrameGraph()->setClearColor(QColor(235, 240, 245));
    auto* container = QWidget::createWindowContainer(window_, this);
    container->setMinimumSize(240, 180); // (a column beside the charts on a laptop screen)
    container->setFocusPolicy(Qt::StrongFocus);

    slider_ = new QSlider(Qt::Horizontal);
    slider_->setRange(0, 1000);
    playButton_ = new QPushButton(tr("Play"));
    speed_ = new QComboBox;
    for (const char* s : {"0.25x", "0.5x", "1x", "2x"}) speed_->addItem(s);
    speed_->setCurrentIndex(2);
    which_ = new QComboBox;
    which_->addItems({tr("optimal"), tr("initial")});
    info_ = new QLabel;
    info_->setWordWrap(true); // the clearance and limit notes can be long
    // (tool buttons: narrower than push buttons, for the column beside the charts)
    auto* front = new QToolButton;
    front->setText(tr("Front"));
    auto* top = new QToolButton;
    top->setText(tr("Top"));
    auto* iso = new QToolButton;
    iso->setText(tr("3D"));
    // two rows: the view sits in a column as narrow as the summary (320 px and up)
    auto* timeline = new QHBoxLayout;
    timeline->addWidget(playButton_);
    timeline->addWidget(slider_, 1);
    auto* options = new QHBoxLayout;
    options->addWidget(speed_);
    options->addWidget(which_);
    options->addStretch(1);
    for (QToolButton* b : {front, top, iso}) options->addWidget(b);
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    lay->setSpacing(2);
    lay->addWidget(container, 1);
    lay->addLayout(timeline);
    lay->addLayout(options);
    lay->addWidget(info_);

    connect(playButton_, &QPushButton::clicked, this, [this] { isPlaying() ? pause() : play(); });
    connect(slider_, &QSlider::valueChanged, this, [this](int v) {
        if (const Trajectory* t = current()) {
            time_ = t->duration * v / 1000.0;
            updatePose();
        }
    });
    connect(which_, &QComboBox::currentIndexChanged, this,
            [this](int i) { setShowOptimal(i == 0); });
    connect(front, &QToolButton::clicked, this, &RobotView::viewFront);
    connect(top, &QToolButton::clicked, this, &RobotView::viewTop);
    connect(iso, &QToolButton::clicked, this, &RobotView::viewIso);
    timer_.setInterval(33);
    connect(&timer_, &QTimer::timeout, this, [this] {
        const Trajectory* t = current();
        if (!t) return;
        const double speeds[] = {0.25, 0.5, 1.0, 2.0};
        double nt = time_ + 0.033 * speeds[speed_->currentIndex()];
        if (nt > t->duration) nt = 0.0; // loop
        setTime(nt);
    });

    root_ = new Qt3DCore::QEntity;
    auto* lightEntity = new Qt3DCore::QEntity(root_);
    auto* light = new Qt3DRender::QDirectionalLight(lightEntity);
    light->setWorldDirection(QVector3D(-0.4f, 0.6f, -1.0f));
    light->setIntensity(0.9f);
    lightEntity->addComponent(light);
    auto* cam = window_->camera();
    cam->lens()->setPerspectiveProjection(40.0f, 16.0f / 9.0f, 0.05f, 100.0f);
    cam->setUpVector(QVector3D(0, 0, 1));
    auto* orbit = new Qt3DExtras::QOrbitCameraController(root_);
    orbit->setCamera(cam);
    orbit->setLinearSpeed(3.0f);
    orbit->setLookSpeed(120.0f);
    window_->setRootEntity(root_);
    viewIso();
}

Qt3DRender::QRenderCaptureReply* RobotView::captureFrame() {
    if (!capture_) { // (the capture node above the frame graph, as Qt 3D's example does)
        capture_ = new Qt3DRender::QRenderCapture;
        window_->activeFrameGraph()->setParent(capture_);
        window_->setActiveFrameGraph(capture_);
    }
    return capture_->requestCapture();
}

QPointF RobotView::projectToFrame(const QVector3D& p, const QSize& size) const {
    auto* cam = window_->camera();
    const QVector4D clip = cam->projectionMatrix() * cam->viewMatrix() * QVector4D(p, 1.0f);
    const QVector3D ndc = clip.toVector3DAffine();
    return QPointF((ndc.x() + 1) / 2 * size.width(), (1 - ndc.y()) / 2 * size.height());
}

void RobotView::viewFront() {
    window_->camera()->setPosition(QVector3D(1.0f, -3.2f, 0.4f));
    window_->camera()->setUpVector(QVector3D(0, 0, 1));
    window_->camera()->setViewCenter(QVector3D(1.0f, 0.2f, 0.0f));
}
void RobotView::viewTop() {
    window_->camera()->setPosition(QVector3D(1.0f, 0.2f, 4.0f));
    window_->camera()->setUpVector(QVector3D(0, 1, 0));
    window_->camera()->setViewCenter(QVector3D(1.0f, 0.2f, 0.0f));
}
void RobotView::viewIso() {
    window_->camera()->setPosition(QVector3D(2.9f, -2.3f, 1.7f));
    window_->camera()->setUpVector(QVector3D(0, 0, 1));
    window_->camera()->setViewCenter(QVector3D(1.0f, 0.2f, -0.1f));
}

double RobotView::duration() const {
    const Trajectory* t = current();
    return t ? t->duration : 0.0;
}

const Trajectory* RobotView::current() const {
    if (r_) return optimal_ ? &r_->optimal : &r_->initial;
    return preview_ ? &*preview_ : nullptr;
}

void RobotView::clearResult() {
    pause();
    r_.reset();
    preview_.reset();
    geometry_.reset();
    delete dynamicRoot_; // (the iterates' robots with it)
    dynamicRoot_ = nullptr;
    ghosts_.clear();
    linkTransforms_.clear();
    linkMaterials_.clear();
    segments_.clear();
    bodyTransforms_.clear();
    bodyMaterials_.clear();
    bodyColors_.clear();
    tooClose_.clear();
    loadTransform_ = baseTransform_ = nullptr;
    polygonEdges_.clear();
    chassisTransform_ = zmpTransform_ = nullptr;
    wheelTransforms_ = {};
    zmpMaterial_ = nullptr;
    zmpOutside_ = false;
    wheelAnglesOf_ = nullptr;
    info_->clear();
}

void RobotView::setResult(const Scenario& sc, const IlpResult& r) {
    if (r.optimal.q.rows() != sc.model.dof() || r.initial.q.rows() != sc.model.dof()) {
        setScenario(sc); // a result of another robot: show this scene instead
        return;
    }
    clearResult();
    sc_ = sc;
    r_ = r;
    buildScene();
    setTime(0.0);
}

void RobotView::setScenario(const Scenario& sc, const InitialOutcome* initial) {
    // the result's trajectories still mean something for the same joints (an obstacle moved)
    std::optional<IlpResult> keep;
    if (r_ && r_->optimal.q.rows() == sc.model.dof()) keep = std::move(r_);
    const double t = time_;
    const bool playing = isPlaying();
    clearResult();
    sc_ = sc;
    r_ = std::move(keep);
    QString why;
    if (!r_) {
        const InitialOutcome built = initial ? InitialOutcome{} : tryInitialTrajectory(*sc_);
        const InitialOutcome& shown = initial ? *initial : built;
        preview_ = shown.trajectory;
        if (!preview_ && !shown.issues.empty())
            why = QString::fromStdString(shown.issues.front().text());
    }
    if (!current()) {
        info_->setText(tr("No initial trajectory to show: %1").arg(why));
        return;
    }
    buildScene();
    setTime(std::min(t, current()->duration));
    if (playing) play();
}

QString RobotView::bodyName(int body) const {
    return geometry_ ? QString::fromStdString(geometry_->world().name(body)) : QString();
}

QString RobotView::infoText() const {
    return info_->text();
}

void RobotView::buildGeometry() {
    if (sc_->geometry.empty()) return;
    try {
        geometry_ = std::make_unique<RobotGeometry>(*sc_);
    } catch (const std::exception& e) { // the loader checks every size; this is a last guard
        info_->setText(tr("The collision bodies cannot be built: %1").arg(e.what()));
        return;
    }
    const CollisionWorld& w = geometry_->world();
    const auto n = size_t(w.size());
    bodyTransforms_.assign(n, nullptr);
    bodyMaterials_.assign(n, {});
    bodyColors_.assign(n, QColor());
    // Opaque bodies first, the see-through link bodies last: a blended surface writes no depth,
    // so anything drawn after it would paint over it.
    for (int pass = 0; pass < 2; ++pass)
        for (int b = 0; b < w.size(); ++b)
            if ((geometry_->bodyKind(b) == RobotGeometry::BodyKind::Link) == (pass == 1))
                buildBody(b);
}

namespace {
QColor bodyColour(RobotGeometry::BodyKind kind) {
    switch (kind) {
    case RobotGeometry::BodyKind::Link:
        return kCapsule;
    case RobotGeometry::BodyKind::Load:
        return kLoad;
    case RobotGeometry::BodyKind::Obstacle:
        return kObstacle;
    case RobotGeometry::BodyKind::Track:
        return QColor(150, 150, 150);
    default:
        return kFloor;
    }
}
} // namespace

/// Collision body b of the world: its entity, meshes and materials (the link bodies
/// see-through), and its transform, which updatePose() moves (the floor does not move).
void RobotView::buildBody(int b) {
    const auto kind = geometry_->bodyKind(b);
    auto* e = new Qt3DCore::QEntity(dynamicRoot_);
    auto* tr = new Qt3DCore::QTransform(e);
    e->addComponent(tr);
    const QColor color = bodyColour(kind);
    std::vector<QObject*> mats;
    if (kind == RobotGeometry::BodyKind::Floor) {
        // a 6 m square under the task (the collision slab is 200 m wide)
        auto* plane = new Qt3DExtras::QPlaneMesh;
        plane->setWidth(6.0f), plane->setHeight(6.0f);
        const Vec3 c = 0.5 * (sc_->task.start + sc_->task.goal);
        tr->setTranslation(
            QVector3D(float(c.x()), float(c.y()), float(sc_->geometry.floorHeight) - 0.001f));
        mats.push_back(addPart(e, plane, color, 1.0f, {}, kYToZ));
    } else {
        mats = addShape(e, geometry_->world().shape(b), kind == RobotGeometry::BodyKind::Load,
                        color, kind == RobotGeometry::BodyKind::Link ? 0.4f : 1.0f);
        bodyTransforms_[size_t(b)] = tr;
    }
    bodyMaterials_[size_t(b)] = std::move(mats);
    bodyColors_[size_t(b)] = color;
}

/// The meshes of a box, sphere, cylinder or capsule under entity e; returns their materials.
/// The load's sphere is a unit sphere, scaled to its radius (which can follow m_L) in
/// updatePose().
std::vector<QObject*> RobotView::addShape(Qt3DCore::QEntity* e, const ShapeSpec& sh, bool load,
                                          QColor color, float alpha) {
    std::vector<QObject*> mats;
    switch (sh.kind) {
    case ShapeKind::Box: {
        auto* m = new Qt3DExtras::QCuboidMesh;
        m->setXExtent(float(2 * sh.halfExtents.x()));
        m->setYExtent(float(2 * sh.halfExtents.y()));
        m->setZExtent(float(2 * sh.halfExtents.z()));
        mats.push_back(addPart(e, m, color, alpha));
        break;
    }
    case ShapeKind::Sphere: {
        auto* m = new Qt3DExtras::QSphereMesh;
        m->setRadius(load ? 1.0f : float(sh.radius));
        m->setRings(20), m->setSlices(20);
        mats.push_back(addPart(e, m, color, alpha));
        break;
    }
    case ShapeKind::Cylinder:
    case ShapeKind::Capsule: {
        auto* m = new Qt3DExtras::QCylinderMesh;
        m->setRadius(float(sh.radius));
        m->setLength(float(2 * sh.halfLength));
        m->setSlices(24);
        mats.push_back(addPart(e, m, color, alpha, {}, kYToZ));
        if (sh.kind == ShapeKind::Capsule)
            for (float z : {-1.0f, 1.0f}) {
                auto* cap = new Qt3DExtras::QSphereMesh;
                cap->setRadius(float(sh.radius));
                cap->setRings(16), cap->setSlices(24);
                mats.push_back(
                    addPart(e, cap, color, alpha, QVector3D(0, 0, z * float(sh.halfLength))));
            }
        break;
    }
    case ShapeKind::Hull:
        mats.push_back(addPart(e, hullMesh(*sh.points), color, alpha));
        break;
    }
    return mats;
}

void RobotView::buildScene() {
    which_->setEnabled(r_.has_value()); // the preview has only the initial trajectory
    which_->blockSignals(true);
    which_->setCurrentIndex(r_ && optimal_ ? 0 : 1);
    which_->blockSignals(false);
    const RobotModel& m = sc_->model;
    dynamicRoot_ = new Qt3DCore::QEntity(root_);
    // the track: a rail joint at the root with finite limits, drawn along its axis (unless the
    // scene's geometry has its own track and carriage bodies)
    const auto& G = sc_->geometry;
    const bool ownBase = std::any_of(G.links.begin(), G.links.end(), [&](const LinkGeometry& l) {
        return m.base().contains(l.joint);
    });
    // the carriage under the arm: 0.6 m below a rail frame the arm's first joint sits on (the
    // paper's shoulder, its waist column drawn down to it), else just below the rail's frame,
    // on which the arm stands (a URDF robot mounted on the slide)
    carriageDrop_ = 0.6f;
    if (!m.base().joints.empty())
        for (int c = 0; c < m.dof(); ++c)
            if (m.joint(c).parent == m.base().joints.back() && !m.base().contains(c) &&
                m.joint(c).origin.norm() > 1e-9)
                carriageDrop_ = 0.04f; // (half the carriage's height: its top at the frame)
    for (int i : m.base().joints) {
        const Joint& J = m.joint(i);
        if ((G.hasTrack && ownBase) || m.base().kind != BaseKind::Rail || J.parent >= 0 ||
            !std::isfinite(J.lower) || !std::isfinite(J.upper))
            continue;
        auto* mesh = new Qt3DExtras::QCuboidMesh;
        const Vec3 a = J.origin + J.rotation * J.axis * J.lower,
                   b = J.origin + J.rotation * J.axis * J.upper;
        mesh->setXExtent(float((b - a).norm()) + 0.3f);
        mesh->setYExtent(0.12f);
        mesh->setZExtent(0.02f);
        auto* tr = addBody(dynamicRoot_, mesh, QColor(150, 150, 150));
        tr->setTranslation(qv((a + b) / 2) + QVector3D(0, 0, -carriageDrop_ - 0.02f));
        tr->setRotation(QQuaternion::rotationTo(QVector3D(1, 0, 0), qv((b - a).normalized())));
        auto* base = new Qt3DExtras::QCuboidMesh;
        base->setXExtent(0.3f), base->setYExtent(0.25f), base->setZExtent(0.08f);
        baseTransform_ = addBody(dynamicRoot_, base, QColor(60, 60, 70));
    }
    // links: from each joint frame to each child joint frame, and to the tool point
    const bool wheeled = m.base().kind == BaseKind::DifferentialDrive;
    for (int i = 0; i < m.dof(); ++i) {
        for (int c = 0; c < m.dof(); ++c)
            // a differential drive's pose joints are drawn as its chassis, not as links
            if (m.joint(c).parent == i && !(wheeled && m.base().contains(c)))
                segments_.emplace_back(i, c);
        if (i == m.toolParent()) segments_.emplace_back(i, -1);
    }
    for (auto [i, c] : segments_) {
        auto* mesh = new Qt3DExtras::QCylinderMesh;
        mesh->setRadius(0.035f);
        mesh->setLength(1.0f);
        Qt3DExtras::QPhongMaterial* mat = nullptr;
        linkTransforms_.push_back(addBody(dynamicRoot_, mesh, kLink, &mat));
        linkMaterials_.push_back(mat);
        (void)i, (void)c;
    }
    // load: a sphere of the scene's load body, or one whose volume follows m_L
    // (SceneGeometry::displayedLoadRadius)
    auto* sphere = new Qt3DExtras::QSphereMesh;
    sphere->setRadius(1.0f);
    sphere->setRings(24), sphere->setSlices(24);
    loadTransform_ = addBody(dynamicRoot_, sphere, kLoad);
    // start and goal markers, and the tool path of both trajectories
    for (const auto& [p, col] : {std::pair{sc_->task.start, QColor(44, 160, 44)},
                                 std::pair{sc_->task.goal, QColor(31, 119, 180)}}) {
        auto* s = new Qt3DExtras::QSphereMesh;
        s->setRadius(0.025f);
        addBody(dynamicRoot_, s, col)->setTranslation(qv(p));
    }
    toolPaths_.clear();
    if (r_) {
        addToolPath(r_->initial, QColor(150, 150, 150));
        addToolPath(r_->optimal, QColor(31, 119, 180));
    } else {
        addToolPath(*preview_, QColor(150, 150, 150));
    }
    buildBase();
    buildGeometry(); // last: its see-through bodies must be drawn after everything opaque
    if (sc_->geometry.hasLoad()) // the load's collision sphere is drawn instead
        if (auto* e = qobject_cast<Qt3DCore::QEntity*>(loadTransform_->parent()))
            e->setEnabled(false);
}

namespace {
constexpr float kFloorLift = 0.003f; ///< m: the floor drawings just above the floor
const QColor kPolygon(40, 40, 40), kZmpInside(20, 150, 60), kZmpOutside(220, 30, 30);

/// The polygon's bounding box: its lowest and highest x and y.
std::pair<Eigen::Vector2d, Eigen::Vector2d> bounds(const std::vector<Eigen::Vector2d>& poly) {
    Eigen::Vector2d lo(kInf, kInf), hi(-kInf, -kInf);
    for (const auto& v : poly) {
        lo.x() = std::min(lo.x(), v.x()), lo.y() = std::min(lo.y(), v.y());
        hi.x() = std::max(hi.x(), v.x()), hi.y() = std::max(hi.y(), v.y());
    }
    return {lo, hi};
}

/// Cumulative trapezoid of the wheels' speeds at the nodes: each wheel's angle at every node.
MatX wheelAngles(const RobotModel& m, const Trajectory& t) {
    MatX speed(2, t.points + 1);
    for (int j = 0; j <= t.points; ++j) {
        const VecX nu = actuatorSpeeds(m, t.q.col(j), t.qd.col(j));
        speed(0, j) = nu(0), speed(1, j) = nu(1);
    }
    MatX a = MatX::Zero(2, t.points + 1);
    for (int j = 1; j <= t.points; ++j)
        for (int k = 0; k < 2; ++k)
            a(k, j) = a(k, j - 1) + 0.5 * t.h() * (speed(k, j - 1) + speed(k, j));
    return a;
}
} // namespace

/// The base's drawings: the support polygon's edges (thin tubes on the floor), a differential
/// drive's chassis box and its two wheels, the ZMP marker, and the ZMP's trace along the shown
/// trajectories (red where it leaves the polygon).
void RobotView::buildBase() {
    const auto poly = basePolygon(*sc_);
    if (poly.empty()) return;
    auto tube = [&](QColor colour, float radius) {
        auto* mesh = new Qt3DExtras::QCylinderMesh;
        mesh->setRadius(radius), mesh->setLength(1.0f), mesh->setSlices(8);
        return addBody(dynamicRoot_, mesh, colour);
    };
    for (size_t e = 0; e < poly.size(); ++e) polygonEdges_.push_back(tube(kPolygon, 0.006f));
    const BaseDescription& b = sc_->model.base();
    if (b.kind == BaseKind::DifferentialDrive) {
        const auto [lo, hi] = bounds(poly);
        auto* box = new Qt3DExtras::QCuboidMesh;
        box->setXExtent(float(hi.x() - lo.x())), box->setYExtent(float(hi.y() - lo.y()) * 0.8f);
        box->setZExtent(0.06f);
        chassisTransform_ = addBody(dynamicRoot_, box, QColor(90, 90, 105));
        for (auto& w : wheelTransforms_) {
            auto* wheel = new Qt3DExtras::QCylinderMesh;
            wheel->setRadius(float(b.drive.wheelRadius)), wheel->setLength(0.04f);
            wheel->setSlices(12); // few slices: the turning shows
            w = addBody(dynamicRoot_, wheel, QColor(30, 30, 30));
        }
    }
    auto* marker = new Qt3DExtras::QSphereMesh;
    marker->setRadius(0.02f);
    zmpTransform_ = addBody(dynamicRoot_, marker, kZmpInside, &zmpMaterial_);
    if (r_) {
        addZmpTrace(stabilityAlong(*sc_, r_->initial, 1, false), QColor(150, 150, 150));
        addZmpTrace(r_->stability, QColor(31, 119, 180)); // (the solve's checks have it)
    } else {
        addZmpTrace(stabilityAlong(*sc_, *preview_, 1, false), QColor(150, 150, 150));
    }
}

/// The ZMP at a trajectory's nodes as a line on the floor, red where it is outside the polygon.
void RobotView::addZmpTrace(const StabilityReport& s, QColor colour) {
    const float z = float(sc_->stability.floorHeight) + kFloorLift;
    for (size_t j = 0; j + 1 < s.zmp.size(); ++j) {
        if (!s.zmp[j].allFinite() || !s.zmp[j + 1].allFinite()) continue; // the floor pulls
        const bool outside = s.margin[j] < 0 || s.margin[j + 1] < 0;
        auto* mesh = new Qt3DExtras::QCylinderMesh;
        mesh->setRadius(0.004f), mesh->setLength(1.0f), mesh->setSlices(6);
        auto* tr = addBody(dynamicRoot_, mesh, outside ? kZmpOutside : colour);
        placeSegment(tr, QVector3D(float(s.zmp[j].x()), float(s.zmp[j].y()), z),
                     QVector3D(float(s.zmp[j + 1].x()), float(s.zmp[j + 1].y()), z));
    }
}

/// The base at fraction s of interval j (pose q): the polygon's edges where the base stands,
/// the chassis and its wheels turned by their integrated speeds, the ZMP of the nearest node.
void RobotView::placeBase(const Trajectory& t, int j, double s, const VecX& q) {
    if (polygonEdges_.empty()) return;
    const auto poly = supportPolygonAt(*sc_, q);
    const float z = float(sc_->stability.floorHeight) + kFloorLift;
    for (size_t e = 0; e < poly.size() && e < polygonEdges_.size(); ++e) {
        const auto& a = poly[e];
        const auto& b = poly[(e + 1) % poly.size()];
        placeSegment(polygonEdges_[e], QVector3D(float(a.x()), float(a.y()), z),
                     QVector3D(float(b.x()), float(b.y()), z));
    }
    const int node = std::clamp(int(std::lround(j + s)), 0, t.points);
    const StabilityMargin m =
        stabilityMargin(*sc_, t.q.col(node), t.qd.col(node), t.qdd.col(node), t.loadMass);
    zmpOutside_ = m.margin < 0;
    if (!m.lifts) // (where the floor would pull there is no ZMP: the marker stays, red)
        zmpTransform_->setTranslation(QVector3D(float(m.zmp.x()), float(m.zmp.y()), z));
    zmpMaterial_->setDiffuse(zmpOutside_ ? kZmpOutside : kZmpInside);
    const BaseDescription& b = sc_->model.base();
    if (!chassisTransform_) return;
    const DifferentialDrive& w = b.drive;
    const double phi = q(w.phi);
    const QQuaternion heading =
        QQuaternion::fromAxisAndAngle(0, 0, 1, float(phi * 180 / std::numbers::pi));
    const Eigen::Rotation2Dd R(phi);
    const Eigen::Vector2d o(q(w.x), q(w.y));
    const auto [lo, hi] = bounds(basePolygon(*sc_));
    const Eigen::Vector2d mid = o + R * (0.5 * (lo + hi));
    chassisTransform_->setTranslation(
        QVector3D(float(mid.x()), float(mid.y()), float(2 * w.wheelRadius)));
    chassisTransform_->setRotation(heading);
    if (wheelAnglesOf_ != &t) wheelAngles_ = wheelAngles(sc_->model, t), wheelAnglesOf_ = &t;
    const MatX& angles = wheelAngles_;
    for (int k = 0; k < 2; ++k) {
        const Eigen::Vector2d c = o + R * w.wheelContact(k);
        const double angle = (1 - (j + s - std::floor(j + s))) * angles(k, j) +
                             (j + s - std::floor(j + s)) * angles(k, std::min(j + 1, t.points));
        wheelTransforms_[size_t(k)]->setTranslation(
            QVector3D(float(c.x()), float(c.y()), float(w.wheelRadius)));
        // the cylinder's axis (y) along the axle, turned about it by the wheel's angle
        wheelTransforms_[size_t(k)]->setRotation(
            heading *
            QQuaternion::fromAxisAndAngle(0, 1, 0, float(angle * 180 / std::numbers::pi)));
    }
}

/// The tool's position at the nodes of t: at most kPathSegments + 1 of them (every k-th node),
/// the goal node always.
std::vector<QVector3D> RobotView::toolPathVertices(const Trajectory& t) const {
    constexpr int kPathSegments = 120;
    const RobotModel& m = sc_->model;
    std::vector<QVector3D> vertices;
    const int stride = std::max(1, (t.points + kPathSegments - 1) / kPathSegments);
    for (int j = 0; j <= t.points; j += stride) vertices.push_back(qv(toolPosition(m, t.q.col(j))));
    if (t.points % stride != 0) vertices.push_back(qv(toolPosition(m, t.q.col(t.points))));
    return vertices;
}

namespace {
/// A path as a line in space: a tube of thin cylinders through its vertices, one mesh and one
/// material for all its segments. (A tube, not GL lines: core-profile OpenGL draws lines 1 px
/// wide.)
void addTube(Qt3DCore::QEntity* parent, const std::vector<QVector3D>& vertices, QColor colour) {
    auto* path = new Qt3DCore::QEntity(parent);
    auto* mesh = new Qt3DExtras::QCylinderMesh(path);
    mesh->setRadius(0.004f);
    mesh->setLength(1.0f);
    mesh->setSlices(8);
    auto* mat = new Qt3DExtras::QPhongMaterial(path);
    mat->setDiffuse(colour);
    mat->setAmbient(colour.darker(150));
    for (size_t k = 0; k + 1 < vertices.size(); ++k) {
        auto* segment = new Qt3DCore::QEntity(path);
        auto* tr = new Qt3DCore::QTransform(segment);
        placeSegment(tr, vertices[k], vertices[k + 1]);
        segment->addComponent(mesh);
        segment->addComponent(mat);
        segment->addComponent(tr);
    }
}
} // namespace

/// A trajectory's tool path as a line in space (toolPathLines).
void RobotView::addToolPath(const Trajectory& t, QColor colour) {
    std::vector<QVector3D> vertices = toolPathVertices(t);
    addTube(dynamicRoot_, vertices, colour);
    toolPaths_.push_back(std::move(vertices));
}

void RobotView::setShowOptimal(bool optimal) {
    optimal_ = optimal;
    which_->blockSignals(true);
    which_->setCurrentIndex(optimal ? 0 : 1);
    which_->blockSignals(false);
    updatePose();
}

void RobotView::play() {
    if (!current()) return;
    timer_.start();
    playButton_->setText(tr("Pause"));
}

void RobotView::pause() {
    timer_.stop();
    playButton_->setText(tr("Play"));
}

void RobotView::setTime(double t) {
    time_ = t;
    if (const Trajectory* tr = current()) {
        slider_->blockSignals(true);
        slider_->setValue(int(std::lround(1000.0 * t / tr->duration)));
        slider_->blockSignals(false);
    }
    updatePose();
}

QVector3D RobotView::loadPosition() const {
    return loadTransform_ ? loadTransform_->translation() : QVector3D();
}
float RobotView::loadRadius() const {
    return loadRadius_;
}

void RobotView::updatePose() {
    const Trajectory* t = current();
    if (!t || !sc_) return;
    emit timeChanged(time_);
    // pose between the nodes: as the trajectory's transcription interpolates them (the motion
    // the clearance report and the closed-loop check follow)
    const double s = std::clamp(time_ / t->h(), 0.0, double(t->points));
    const int j = std::min(int(std::floor(s)), t->points - 1);
    const VecX q = positionAt(*t, j, s - j);
    const int node = std::clamp(int(std::lround(s)), 0, t->points);
    markHighlights(*t, node);
    placeLinks(q, t->loadMass);
    placeBase(*t, j, s - j, q);
    placeIterates();
    const QString clearance = placeBodies(q, t->loadMass);
    showInfo(*t, node, clearance);
}

/// The highlights at this instant: near a singularity of J_a, and the joints at a torque limit
/// of the plan's window (the motor's less the task's reserve).
void RobotView::markHighlights(const Trajectory& t, int node) {
    const RobotModel& m = sc_->model;
    nearSingular_ = std::fabs(augmentedJacobianDeterminant(m, t.q.col(node))) <
                    sc_->solver.singularityThreshold;
    atLimit_.clear();
    if (node >= t.tau.cols()) return;
    const VecX speed = actuatorSpeeds(m, t.q.col(node), t.qd.col(node));
    const Actuators& a = m.actuators();
    for (int k : limitedActuators(*sc_)) {
        if (k < a.wheels) continue; // a wheel has no link of its own to colour
        const double tol = 1e-3 * m.actuatorMotor(k).K1;
        const TorqueWindow w = planWindow(*sc_, k, speed(k));
        if (t.tau(k, node) >= w.upper - tol || t.tau(k, node) <= w.lower + tol)
            atLimit_.push_back(a.joints[static_cast<size_t>(k - a.wheels)]);
    }
}

/// The links from joint frame to joint frame (red at a torque limit, orange near a
/// singularity), the base on its track, the load sphere at the tool point.
void RobotView::placeLinks(const VecX& q, double loadMass) {
    const RobotModel& m = sc_->model;
    const std::vector<Eigen::Isometry3d> frames = jointFrames(m, q);
    const auto ends = segmentEnds(q, frames);
    for (size_t k = 0; k < segments_.size(); ++k) {
        const auto [i, c] = segments_[k];
        placeSegment(linkTransforms_[k], ends[k].first, ends[k].second);
        const bool limit =
            std::find(atLimit_.begin(), atLimit_.end(), c >= 0 ? c : i) != atLimit_.end();
        linkMaterials_[k]->setDiffuse(limit ? kAtLimit : nearSingular_ ? kSingular : kLink);
    }
    if (baseTransform_ && !m.base().joints.empty()) // the carriage: the base's last joint
        baseTransform_->setTranslation(qv(frames[size_t(m.base().joints.back())].translation()) +
                                       QVector3D(0, 0, -carriageDrop_));
    loadRadius_ = float(sc_->geometry.displayedLoadRadius(loadMass));
    loadTransform_->setTranslation(qv(toolPosition(m, q)));
    loadTransform_->setScale(loadRadius_);
}

std::vector<std::pair<QVector3D, QVector3D>>
RobotView::segmentEnds(const VecX& q, const std::vector<Eigen::Isometry3d>& frames) const {
    const RobotModel& m = sc_->model;
    auto origin = [&](int i) -> Vec3 { return frames[size_t(i)].translation(); };
    const Vec3 tool = toolPosition(m, q);
    std::vector<std::pair<QVector3D, QVector3D>> ends;
    for (const auto& [i, c] : segments_) {
        const Vec3 a = origin(i);
        const Vec3 b = c >= 0 ? origin(c) : tool;
        Vec3 bb = b;
        // the arm's first joint on the base with no offset to the next (the paper's waist): a
        // column down to the carriage (0.6 m: the paper's shoulder above it) or to a
        // differential drive's chassis; a joint with no offset elsewhere in the arm (a URDF's
        // coincident axes, as the Panda's first two) has no link to draw
        const int parent = m.joint(i).parent;
        const bool onBase = parent >= 0 && m.base().contains(parent) && !m.base().contains(i);
        if ((b - a).norm() < 1e-9 && onBase)
            bb = m.base().kind == BaseKind::DifferentialDrive
                     ? Vec3(a.x(), a.y(), std::min(a.z(), 2 * m.base().drive.wheelRadius + 0.03))
                     : a + Vec3(0, 0, -double(carriageDrop_));
        ends.emplace_back(qv(a), qv(bb));
    }
    return ends;
}

namespace {
/// The inspector's colours: an LP's result or the trajectory an LP linearized about, and a
/// rejected candidate (ResultCharts' kIterate and kRejected).
const QColor kIterate3d(148, 103, 189), kRejected3d(227, 119, 194);
} // namespace

void RobotView::showIterates(const QList<IterateOverlay>& shown) {
    for (Ghost& g : ghosts_) delete g.root;
    ghosts_.clear();
    if (!sc_ || !dynamicRoot_) return;
    for (const IterateOverlay& o : shown) {
        const Trajectory* t = o.trajectory.get();
        if (!t || t->q.rows() != sc_->model.dof() || t->points < 1) continue;
        Ghost g;
        g.overlay = o;
        g.root = new Qt3DCore::QEntity(dynamicRoot_);
        const QColor colour = o.rejected ? kRejected3d : kIterate3d;
        // one see-through material and mesh for its links: drawn over the robot shown, not
        // hiding it
        auto* mat = new Qt3DExtras::QPhongAlphaMaterial(g.root);
        mat->setDiffuse(colour), mat->setAmbient(colour.darker(200)), mat->setAlpha(0.45f);
        auto* mesh = new Qt3DExtras::QCylinderMesh(g.root);
        mesh->setRadius(0.03f), mesh->setLength(1.0f);
        for (size_t k = 0; k < segments_.size(); ++k) {
            auto* e = new Qt3DCore::QEntity(g.root);
            auto* tr = new Qt3DCore::QTransform(e);
            e->addComponent(mesh), e->addComponent(mat), e->addComponent(tr);
            g.links.push_back(tr);
        }
        auto* sphere = new Qt3DExtras::QSphereMesh(g.root);
        sphere->setRadius(0.03f);
        auto* e = new Qt3DCore::QEntity(g.root);
        g.tool = new Qt3DCore::QTransform(e);
        e->addComponent(sphere), e->addComponent(mat), e->addComponent(g.tool);
        g.path = toolPathVertices(*t); // (its tool path, as the result's is drawn)
        addTube(g.root, g.path, colour);
        ghosts_.push_back(std::move(g));
    }
    updatePose();
}

QVector3D RobotView::iterateToolPosition(int k) const {
    return ghosts_[size_t(k)].tool->translation();
}

/// Each iterate's robot at this instant, as its transcription interpolates it (its own T: the
/// run's).
void RobotView::placeIterates() {
    for (Ghost& g : ghosts_) {
        const Trajectory& t = *g.overlay.trajectory;
        const double s = std::clamp(time_ / t.h(), 0.0, double(t.points));
        const int j = std::min(int(std::floor(s)), t.points - 1);
        const VecX q = positionAt(t, j, s - j);
        const auto ends = segmentEnds(q, jointFrames(sc_->model, q));
        for (size_t k = 0; k < g.links.size() && k < ends.size(); ++k)
            placeSegment(g.links[k], ends[k].first, ends[k].second);
        g.tool->setTranslation(qv(toolPosition(sc_->model, q)));
    }
}

/// The collision bodies at this pose, red where closer than d_min to another; returns the
/// info line's clearance part (empty without a geometry section).
QString RobotView::placeBodies(const VecX& q, double loadMass) {
    tooClose_.clear();
    if (!geometry_ || geometry_->empty()) return {};
    geometry_->setLoadMass(loadMass);
    const ClearanceSample c = geometry_->closestAt(q);
    const std::vector<double> d = geometry_->bodyDistances();
    const CollisionWorld& w = geometry_->world();
    const double dMin = sc_->geometry.clearance;
    QString names;
    for (int b = 0; b < w.size(); ++b) {
        if (auto* tr = bodyTransforms_[size_t(b)]) {
            const Eigen::Isometry3d T = w.pose(b);
            tr->setTranslation(qv(T.translation()));
            tr->setRotation(qq(T.rotation()));
            if (geometry_->bodyKind(b) == RobotGeometry::BodyKind::Load)
                tr->setScale(float(w.shape(b).radius));
        }
        const bool close = d[size_t(b)] < dMin - kTooCloseTolerance;
        if (close) {
            tooClose_.push_back(b);
            names += (names.isEmpty() ? "" : ", ") + QString::fromStdString(w.name(b));
        }
        if (geometry_->bodyKind(b) != RobotGeometry::BodyKind::Floor)
            for (QObject* m : bodyMaterials_[size_t(b)])
                m->setProperty("diffuse", close ? kTooClose : bodyColors_[size_t(b)]);
    }
    QString clearance =
        tr("; clearance %1 m (%2)")
            .arg(QString::number(c.distance, 'f', 4), QString::fromStdString(c.pair));
    if (!names.isEmpty()) clearance += tr("; closer than d_min = %1 m: ").arg(dMin) + names;
    return clearance;
}

/// The line under the view: the instant, which trajectory, the clearance, the joints at a
/// limit, a singularity nearby.
void RobotView::showInfo(const Trajectory& t, int node, const QString& clearance) {
    const RobotModel& m = sc_->model;
    QString limits;
    for (int i : atLimit_)
        limits += (limits.isEmpty() ? "" : ", ") + QString::fromStdString(m.joint(i).name);
    QString beside;
    for (const Ghost& g : ghosts_)
        beside += (beside.isEmpty() ? tr("; beside it: ") : QStringLiteral(", ")) + g.overlay.name +
                  (g.overlay.rejected ? tr(" (pink, see-through)") : tr(" (purple, see-through)"));
    info_->setText(
        // one multi-argument arg(): a body name with "%1" in it is not substituted again
        tr("t = %1 s, %2%3%4%5%6")
            .arg(QString::number(time_, 'f', 3),
                 !r_ ? tr("initial trajectory (not solved yet)")
                     : tr("%1 trajectory, m_L = %2 kg")
                           .arg(optimal_ ? tr("optimal") : tr("initial"))
                           .arg(t.loadMass, 0, 'f', 3),
                 clearance, limits.isEmpty() ? QString() : tr("; at a torque limit: ") + limits,
                 nearSingular_
                     ? tr("; near a %1 singularity of J_a")
                           .arg(QString::fromStdString(singularityDirection(m, t.q.col(node)).kind))
                     : QString(),
                 beside));
}

} // namespace maxload
