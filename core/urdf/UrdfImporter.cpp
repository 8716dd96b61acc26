// The URDF importer (UrdfImporter.h, docs/urdf.md): an outline of the document from TinyXML
// (the order of the joints, their lines, closed loops: what urdfdom's maps do not keep), the
// model from urdfdom, then the tree walked from the base link, merging what does not move.

#include "urdf/UrdfImporter.h"

#include "io/InputFile.h"
#include "model/Scenario.h"
#include "support/Format.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>
#include <set>

namespace maxload {

RigidBody combinedBody(const RigidBody& a, const RigidBody& b) {
    if (b.mass <= 0.0) return a; // (exactly: m com / m need not be com)
    if (a.mass <= 0.0) {
        RigidBody c = b;
        c.name = a.name;
        return c;
    }
    RigidBody c;
    c.name = a.name;
    c.mass = a.mass + b.mass;
    c.com = (a.mass * a.com + b.mass * b.com) / c.mass;
    auto shifted = [&](const RigidBody& x) { // about c.com: I + m (|d|^2 E - d d')
        const Vec3 d = x.com - c.com;
        return Mat3(x.inertia + x.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
    };
    c.inertia = shifted(a) + shifted(b);
    return c;
}

namespace {

/// A rigid transform: a point p in the child frame is R p + t in the parent frame.
struct Frame {
    Mat3 R = Mat3::Identity();
    Vec3 t = Vec3::Zero();
    Frame operator*(const Frame& o) const { return {R * o.R, R * o.t + t}; }
    Vec3 apply(const Vec3& p) const { return R * p + t; }
};

/// urdfdom keeps an origin's rpy as a quaternion. Quarter turns are meant exactly, but
/// cos(pi/2) is 6e-17 in floating point and the quaternion's products leave entries a few
/// 1e-16 off 0 and 1: those are snapped to 0 and +-1, so that a frame written as rpy gives
/// the same model as its exact rotation matrix (scenes/puma_tracked.urdf against
/// scenes/puma_tracked.json). A rotation with such entries is orthonormal to 1e-15 either way.
double snapped(double v) {
    constexpr double tol = 1e-15;
    if (std::fabs(v) < tol) return 0.0;
    if (std::fabs(v - 1.0) < tol) return 1.0;
    if (std::fabs(v + 1.0) < tol) return -1.0;
    return v;
}

Frame frameOf(const urdf::Pose& pose) {
    const auto& q = pose.rotation;
    const auto& p = pose.position;
    Mat3 R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
    R = R.unaryExpr(&snapped);
    return {R, Vec3(p.x, p.y, p.z)};
}
Vec3 vec(const urdf::Vector3& v) {
    return {v.x, v.y, v.z};
}

/// What urdfdom's maps lose: the file's order of the joints, each element's line, and how many
/// joints name a link as their child.
struct Outline {
    std::vector<std::string> jointOrder;
    std::map<std::string, int> jointLine, linkLine;
    std::map<std::string, std::vector<std::string>> parentsOfLink; ///< child link -> joints
};

class Namer {
public:
    Namer(const std::string& label, const Outline& o) : label_(label), o_(o) {}
    std::string joint(const std::string& name) const {
        return element("joint", name, o_.jointLine);
    }
    std::string link(const std::string& name) const { return element("link", name, o_.linkLine); }
    [[noreturn]] void fail(const std::string& what) const { throw UrdfError(label_ + ": " + what); }

private:
    static std::string element(const char* kind, const std::string& name,
                               const std::map<std::string, int>& lines) {
        const auto it = lines.find(name);
        return std::string(kind) + " '" + name + "'" +
               (it != lines.end() ? " (line " + std::to_string(it->second) + ")" : "");
    }
    std::string label_;
    const Outline& o_;
};

/// An unexpanded xacro: macros or properties (xacro:* elements) or substitutions (${...},
/// $(...)) left in it. (A URDF written by xacro keeps the xmlns:xacro declaration: that alone
/// is no sign.) Iterative: the document's depth is bounded, but not by the stack.
bool isXacro(const TiXmlElement* root) {
    std::vector<const TiXmlElement*> open{root};
    while (!open.empty()) {
        const TiXmlElement* e = open.back();
        open.pop_back();
        if (std::string(e->Value()).rfind("xacro:", 0) == 0) return true;
        for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
            const std::string v = a->Value();
            if (v.find("${") != std::string::npos || v.find("$(") != std::string::npos) return true;
        }
        for (const TiXmlElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
            open.push_back(c);
    }
    return false;
}

/// TinyXML parses by recursion: a document nested deeper than this is refused before it is
/// parsed (a URDF nests five or six levels). A scan of the tags, comments, declarations and
/// CDATA skipped, that may overcount (never undercount) the depth.
constexpr int kMaxXmlDepth = 256;
void checkNesting(const std::string& xml, const std::string& label) {
    int depth = 0;
    for (size_t i = xml.find('<'); i != std::string::npos; i = xml.find('<', i + 1)) {
        if (xml.compare(i, 4, "<!--") == 0) {
            i = xml.find("-->", i);
        } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
            i = xml.find("]]>", i);
        } else if (i + 1 < xml.size() && (xml[i + 1] == '!' || xml[i + 1] == '?')) {
            i = xml.find('>', i);
        } else if (i + 1 < xml.size() && xml[i + 1] == '/') {
            --depth;
        } else {
            const size_t close = xml.find('>', i);
            if (close == std::string::npos) break; // TinyXML says what is wrong
            if (xml[close - 1] != '/' && ++depth > kMaxXmlDepth)
                throw UrdfError(label + ": elements nested more than " +
                                std::to_string(kMaxXmlDepth) + " deep; a URDF is not");
            i = close;
        }
        if (i == std::string::npos) break;
    }
}

/// TinyXML 2.6.2 walks a multi-byte UTF-8 character by its lead byte's length, past a
/// terminating NUL where the text ends inside one (a heap overflow fuzz_urdf found): a URDF
/// must be text, UTF-8 with whole characters and no NUL, before TinyXML or urdfdom read it.
void checkText(const std::string& xml, const std::string& label) {
    for (size_t i = 0; i < xml.size();) {
        const auto c = static_cast<unsigned char>(xml[i]);
        if (c == 0)
            throw UrdfError(label + ": a NUL byte at offset " + std::to_string(i) +
                            ": not a text file");
        const size_t len = c < 0x80           ? 1
                           : (c >> 5) == 0x6  ? 2
                           : (c >> 4) == 0xE  ? 3
                           : (c >> 3) == 0x1E ? 4
                                              : 0;
        bool whole = len > 0 && i + len <= xml.size();
        for (size_t k = 1; whole && k < len; ++k)
            whole = (static_cast<unsigned char>(xml[i + k]) & 0xC0) == 0x80;
        if (!whole) throw UrdfError(label + ": not UTF-8 text (byte " + std::to_string(i) + ")");
        i += len;
    }
}

Outline outlineOf(const std::string& xml, const std::string& label) {
    checkText(xml, label);
    checkNesting(xml, label);
    TiXmlDocument doc;
    doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
    if (doc.Error())
        throw UrdfError(label + ": not well-formed XML (line " + std::to_string(doc.ErrorRow()) +
                        ", column " + std::to_string(doc.ErrorCol()) + "): " + doc.ErrorDesc());
    const TiXmlElement* robot = doc.RootElement();
    if (!robot || std::string(robot->Value()) != "robot")
        throw UrdfError(label + ": the document's root element is <" +
                        (robot ? robot->Value() : "") + ">, not <robot>");
    if (isXacro(robot))
        throw UrdfError(label +
                        ": a xacro file (xacro: macros or ${...} left in it); run xacro first "
                        "(xacro FILE.xacro > FILE.urdf) and import the URDF it writes");
    Outline o;
    for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const std::string kind = e->Value();
        const char* name = e->Attribute("name");
        if (kind == "link" && name) o.linkLine.emplace(name, e->Row());
        if (kind != "joint" || !name) continue;
        o.jointOrder.push_back(name);
        o.jointLine.emplace(name, e->Row());
        if (const TiXmlElement* c = e->FirstChildElement("child"))
            if (const char* l = c->Attribute("link")) o.parentsOfLink[l].push_back(name);
    }
    for (const auto& [link, joints] : o.parentsOfLink)
        if (joints.size() > 1) {
            const Namer nm(label, o);
            nm.fail(nm.link(link) + " is the child of " + std::to_string(joints.size()) +
                    " joints (" + nm.joint(joints[0]) + ", " + nm.joint(joints[1]) +
                    "): a closed loop, which a tree of joints cannot hold");
        }
    return o;
}

/// urdfdom's parser, its log captured (it reports through console_bridge, which is global:
/// one parse at a time).
urdf::ModelInterfaceSharedPtr parseModel(const std::string& xml, const std::string& label) {
    struct Capture : console_bridge::OutputHandler {
        std::vector<std::string> errors;
        void log(const std::string& text, console_bridge::LogLevel level, const char*,
                 int) override {
            if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) errors.push_back(text);
        }
    };
    struct Installed { // the handler goes when the parse ends, however it ends
        explicit Installed(Capture* c) { console_bridge::useOutputHandler(c); }
        ~Installed() { console_bridge::restorePreviousOutputHandler(); }
    };
    static std::mutex mutex;
    std::lock_guard<std::mutex> lock(mutex);
    Capture capture;
    urdf::ModelInterfaceSharedPtr model;
    {
        const Installed installed(&capture);
        try {
            model = urdf::parseURDF(xml);
        } catch (const std::exception& e) {
            capture.errors.push_back(e.what());
        }
    }
    if (!model) {
        std::string why;
        for (const auto& e : capture.errors) why += (why.empty() ? "" : "; ") + e;
        throw UrdfError(label + ": urdfdom refused it: " + (why.empty() ? "no reason given" : why));
    }
    return model;
}

const char* typeName(int type) {
    switch (type) {
    case urdf::Joint::REVOLUTE:
        return "revolute";
    case urdf::Joint::CONTINUOUS:
        return "continuous";
    case urdf::Joint::PRISMATIC:
        return "prismatic";
    case urdf::Joint::FLOATING:
        return "floating";
    case urdf::Joint::PLANAR:
        return "planar";
    case urdf::Joint::FIXED:
        return "fixed";
    default:
        return "unknown";
    }
}

/// A link's <inertial> as a body in the link's frame; checked (finite, mass >= 0, the tensor
/// positive semi-definite with principal moments that satisfy the triangle inequality).
RigidBody linkBody(const urdf::Link& link, const Namer& nm) {
    RigidBody b;
    b.name = link.name;
    if (!link.inertial) return b;
    const urdf::Inertial& in = *link.inertial;
    Mat3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Frame f = frameOf(in.origin);
    if (!std::isfinite(in.mass) || !I.allFinite() || !f.R.allFinite() || !f.t.allFinite())
        nm.fail(nm.link(link.name) + ": its <inertial> has a value that is not finite");
    if (in.mass < 0)
        nm.fail(nm.link(link.name) + ": <mass value> must be >= 0 kg (got " +
                numberText(in.mass, 10) + ")");
    const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Mat3>(I).eigenvalues();
    const double tol = 1e-9 * std::max(1e-12, I.cwiseAbs().maxCoeff());
    if (lambda.minCoeff() < -tol)
        nm.fail(nm.link(link.name) +
                ": its <inertia> is not positive semi-definite (smallest "
                "principal moment " +
                numberText(lambda.minCoeff(), 6) + " kg m^2)");
    // no rigid body has one principal moment above the sum of the other two
    if (lambda(0) + lambda(1) < lambda(2) - tol)
        nm.fail(nm.link(link.name) +
                ": its <inertia> breaks the triangle inequality (principal "
                "moments " +
                numberText(lambda(0), 6) + ", " + numberText(lambda(1), 6) + ", " +
                numberText(lambda(2), 6) + " kg m^2: the largest exceeds the sum of the others)");
    b.mass = in.mass;
    b.com = f.t;
    b.inertia = f.R * I * f.R.transpose();
    return b;
}

/// The body `b` (in a link's frame) seen from a frame in which that link sits at `f`.
RigidBody moved(const RigidBody& b, const Frame& f) {
    RigidBody m = b;
    m.com = f.apply(b.com);
    m.inertia = f.R * b.inertia * f.R.transpose();
    return m;
}

/// The joint's own motion at value q: a turn about the axis, or a slide along it.
Frame motion(const urdf::Joint& j, double q) {
    const Vec3 axis = vec(j.axis).normalized();
    if (j.type == urdf::Joint::PRISMATIC) return {Mat3::Identity(), q * axis};
    return {Eigen::AngleAxisd(q, axis).toRotationMatrix(), Vec3::Zero()};
}

/// The tool link when none is named: a leaf link below `from` with a word of its name that says
/// it is the tool (tcp, tool, tool0, flange, ee, eef, effector, as vendors name them: not the
/// "ee" of "wheel"), the deepest such; else the
/// deepest leaf (most moving joints above it); on ties the one reached through the joint first
/// by name (urdfdom keeps a link's children in that order).
std::string defaultToolLink(const urdf::ModelInterface& model, const urdf::Link& from) {
    auto toolish = [](const std::string& n) { // a word of the name, not a part of one
        std::string word;
        for (size_t i = 0; i <= n.size(); ++i) {
            const unsigned char c = i < n.size() ? static_cast<unsigned char>(n[i]) : '_';
            if (std::isalnum(c)) {
                word += static_cast<char>(std::tolower(c));
                continue;
            }
            for (const char* w : {"tcp", "tool", "tool0", "flange", "ee", "eef", "effector"})
                if (word == w) return true;
            word.clear();
        }
        return false;
    };
    std::string best, bestNamed;
    int bestDepth = -1, bestNamedDepth = -1;
    std::vector<std::pair<const urdf::Link*, int>> open{{&from, 0}};
    while (!open.empty()) {
        const auto [l, depth] = open.back();
        open.pop_back();
        if (l->child_links.empty()) {
            if (depth > bestDepth) best = l->name, bestDepth = depth;
            if (toolish(l->name) && depth > bestNamedDepth)
                bestNamed = l->name, bestNamedDepth = depth;
        }
        for (auto it = l->child_joints.rbegin(); it != l->child_joints.rend(); ++it) {
            const urdf::LinkConstSharedPtr c = model.getLink((*it)->child_link_name);
            if (c) open.push_back({c.get(), depth + ((*it)->type == urdf::Joint::FIXED ? 0 : 1)});
        }
    }
    return bestNamed.empty() ? best : bestNamed;
}

class Importer {
public:
    Importer(const urdf::ModelInterface& model, const Outline& outline,
             const UrdfImportOptions& options, const std::string& label)
        : model_(model), outline_(outline), opt_(options), nm_(label, outline) {}

    UrdfRobot run() {
        out_.name = model_.getName();
        const urdf::Link* base = baseLink();
        out_.baseLink = base->name;
        checkJoints();
        checkLockedNames();
        orderOfMoving(*base);
        walk(*base, -1, Frame{});
        checkBodies();
        placeTool();
        noteWhatIsIgnored(*base);
        return std::move(out_);
    }

private:
    const urdf::Link* baseLink() {
        const urdf::LinkConstSharedPtr root = model_.getRoot();
        if (!root) nm_.fail("no root link");
        if (opt_.baseLink.empty()) return root.get();
        const urdf::LinkConstSharedPtr b = model_.getLink(opt_.baseLink);
        if (!b)
            nm_.fail("no link named '" + opt_.baseLink + "' (base_link); the root link is '" +
                     root->name + "'");
        if (b != root)
            out_.notes.push_back("the links above base link '" + b->name + "' (from the root '" +
                                 root->name + "') are not part of the robot");
        return b.get();
    }

    /// Every joint's type and values are ones the engine can model; links reach the root.
    void checkJoints() {
        for (const auto& [name, j] : model_.joints_) {
            const bool locked = opt_.locked.count(name) > 0;
            if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR ||
                j->type == urdf::Joint::UNKNOWN)
                nm_.fail(nm_.joint(name) + " is " + typeName(j->type) +
                         ": MaxLoad models 1-DOF joints (revolute, continuous, prismatic) and "
                         "fixed ones; make it fixed, or split it into 1-DOF joints");
            if (j->mimic && !locked)
                nm_.fail(nm_.joint(name) + " mimics joint '" + j->mimic->joint_name +
                         "' (<mimic>): MaxLoad has no coupled joints; lock it at a value "
                         "(robot.locked in the scene, --lock in import-urdf), docs/urdf.md");
            const Frame f = frameOf(j->parent_to_joint_origin_transform);
            if (!f.R.allFinite() || !f.t.allFinite() || !vec(j->axis).allFinite())
                nm_.fail(nm_.joint(name) + ": its <origin> or <axis> has a value that is not "
                                           "finite");
            if (j->type != urdf::Joint::FIXED && vec(j->axis).norm() < 1e-12)
                nm_.fail(nm_.joint(name) + ": its <axis> is the zero vector");
            checkLimits(*j);
        }
        // urdfdom finds a root but does not ask that every link hangs from it: a loop of joints
        // among links off the tree is a closed loop too
        if (model_.links_.size() > kMaxLinks)
            nm_.fail(std::to_string(model_.links_.size()) + " links; at most " +
                     std::to_string(kMaxLinks) + " are imported");
        std::set<std::string> reached;
        std::vector<const urdf::Link*> open{model_.getRoot().get()};
        while (!open.empty()) {
            const urdf::Link* l = open.back();
            open.pop_back();
            reached.insert(l->name);
            for (const auto& c : l->child_links) open.push_back(c.get());
        }
        for (const auto& [name, j] : model_.joints_)
            if (!reached.count(j->child_link_name))
                nm_.fail(nm_.joint(name) + " is part of a closed loop (its child link '" +
                         j->child_link_name + "' does not hang from the root '" +
                         model_.getRoot()->name + "'), which a tree of joints cannot hold");
    }

    void checkLimits(const urdf::Joint& j) {
        const bool moving = j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC ||
                            j.type == urdf::Joint::CONTINUOUS;
        if (!moving || !j.limits) return;
        const urdf::JointLimits& L = *j.limits;
        if (!std::isfinite(L.effort) || !std::isfinite(L.velocity) ||
            (j.type != urdf::Joint::CONTINUOUS &&
             (!std::isfinite(L.lower) || !std::isfinite(L.upper))))
            nm_.fail(nm_.joint(j.name) + ": its <limit> has a value that is not finite");
        if (j.type != urdf::Joint::CONTINUOUS && !(L.lower < L.upper) && !opt_.locked.count(j.name))
            nm_.fail(nm_.joint(j.name) + ": <limit lower> " + numberText(L.lower, 10) +
                     " must be below upper " + numberText(L.upper, 10) +
                     " (a joint that cannot move: make it fixed or lock it)");
    }

    void checkLockedNames() {
        for (const auto& [name, value] : opt_.locked) {
            const urdf::JointConstSharedPtr j = model_.getJoint(name);
            if (!j) nm_.fail("no joint named '" + name + "' to lock");
            if (j->type == urdf::Joint::FIXED)
                nm_.fail(nm_.joint(name) + " is fixed already: it cannot be locked");
            if (!std::isfinite(value))
                nm_.fail(nm_.joint(name) + ": its locked value is not finite");
            if (j->type != urdf::Joint::CONTINUOUS && j->limits &&
                (value < j->limits->lower || value > j->limits->upper))
                nm_.fail(nm_.joint(name) + ": locked at " + numberText(value, 10) +
                         ", outside its <limit> [" + numberText(j->limits->lower, 10) + ", " +
                         numberText(j->limits->upper, 10) + "]");
        }
    }

    bool isMoving(const urdf::Joint& j) const {
        return j.type != urdf::Joint::FIXED && !opt_.locked.count(j.name);
    }

    /// The moving joints below the base link, indexed in the file's order (the order of q).
    void orderOfMoving(const urdf::Link& base) {
        std::set<std::string> below;
        std::vector<const urdf::Link*> open{&base};
        while (!open.empty()) {
            const urdf::Link* l = open.back();
            open.pop_back();
            for (const auto& j : l->child_joints) below.insert(j->name);
            for (const auto& c : l->child_links) open.push_back(c.get());
        }
        for (const auto& name : outline_.jointOrder) {
            const urdf::JointConstSharedPtr j = model_.getJoint(name);
            if (j && below.count(name) && isMoving(*j) && !index_.count(name)) {
                const int k = static_cast<int>(index_.size());
                index_[name] = k;
            }
        }
        if (index_.size() > static_cast<size_t>(kMaxJoints))
            nm_.fail(std::to_string(index_.size()) + " moving joints; at most " +
                     std::to_string(kMaxJoints) +
                     " are supported (lock the ones the task does not use)");
        out_.joints.resize(index_.size());
    }

    /// Depth first from `link`, which sits at `f` in the frame of moving joint `group` (-1:
    /// the base link's): its body joins the group's, and each child joint either starts a
    /// group of its own (moving) or extends this one (fixed, locked).
    void walk(const urdf::Link& link, int group, const Frame& f) {
        linkOfGroup_[link.name] = {group, f};
        RigidBody b = moved(linkBody(link, nm_), f);
        RigidBody& body = group < 0 ? out_.baseBody : out_.joints[static_cast<size_t>(group)].body;
        if (b.mass > 0) body = combinedBody(body, b);
        if (b.mass > 0 && group >= 0 && &link != groupLink_[group])
            merged_[group].push_back(link.name);
        addShapes(link, group, f);
        for (const auto& cj : link.child_joints) {
            const urdf::Joint& j = *cj;
            const urdf::LinkConstSharedPtr child = model_.getLink(j.child_link_name);
            const Frame origin = f * frameOf(j.parent_to_joint_origin_transform);
            if (!isMoving(j)) {
                const double q = opt_.locked.count(j.name) ? opt_.locked.at(j.name) : 0.0;
                if (j.type != urdf::Joint::FIXED)
                    out_.notes.push_back(nm_.joint(j.name) + " locked at " + numberText(q, 10));
                walk(*child, group, j.type == urdf::Joint::FIXED ? origin : origin * motion(j, q));
                continue;
            }
            const int k = index_.at(j.name);
            Joint& J = out_.joints[static_cast<size_t>(k)];
            J.name = j.name;
            J.type = j.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
            J.parent = group;
            J.origin = origin.t;
            J.rotation = origin.R;
            J.axis = vec(j.axis).normalized();
            if (j.type != urdf::Joint::CONTINUOUS && j.limits)
                J.lower = j.limits->lower, J.upper = j.limits->upper;
            J.motor = motorOf(j);
            J.body = RigidBody{};
            J.body.name = child->name;
            groupLink_[k] = child.get();
            walk(*child, k, Frame{});
        }
    }

    TorqueSpeedLimits motorOf(const urdf::Joint& j) {
        if (const auto it = opt_.motors.find(j.name); it != opt_.motors.end()) return it->second;
        const double effort = j.limits ? j.limits->effort : 0.0;
        const double velocity = j.limits ? j.limits->velocity : 0.0;
        if (!(effort > 0))
            nm_.fail(nm_.joint(j.name) +
                     " has no <limit effort> > 0 to take its motor's stall "
                     "torque K1 from; give K1 and K2 (robot.motors." +
                     j.name + " in the scene, --motor in import-urdf)");
        if (!(velocity > 0))
            nm_.fail(nm_.joint(j.name) +
                     " has no <limit velocity> > 0 to take its motor's slope "
                     "K2 = effort / velocity from; give K1 and K2 "
                     "(robot.motors." +
                     j.name + ")");
        return {effort, effort / velocity};
    }

    /// Every moving joint moves some mass: a body without one has no place in the dynamics.
    void checkBodies() {
        for (size_t k = 0; k < out_.joints.size(); ++k) {
            const Joint& J = out_.joints[k];
            if (!std::isfinite(J.body.mass) || !J.body.com.allFinite() ||
                !J.body.inertia.allFinite())
                nm_.fail(nm_.link(J.body.name) + ", moved by " + nm_.joint(J.name) +
                         ": its merged mass, centre of mass or inertia is not finite (the "
                         "<inertial> values are too large)");
            if (!std::isfinite(J.motor.K1) || !std::isfinite(J.motor.K2))
                nm_.fail(nm_.joint(J.name) + ": its motor's K1 or K2 = effort / velocity is not "
                                             "finite (a <limit velocity> too small)");
            if (!(J.body.mass > 0))
                nm_.fail(nm_.link(J.body.name) + ", moved by " + nm_.joint(J.name) +
                         ", has no mass (no <inertial>, or mass 0, on it and the links fixed to "
                         "it): the dynamics need one; give it an <inertial>");
        }
        for (const auto& [k, links] : merged_) {
            std::string list;
            for (const auto& l : links) list += (list.empty() ? "'" : ", '") + l + "'";
            out_.notes.push_back("merged into the body of joint '" +
                                 out_.joints[static_cast<size_t>(k)].name + "' (fixed to link '" +
                                 out_.joints[static_cast<size_t>(k)].body.name + "'): " + list);
        }
    }

    void placeTool() {
        std::string tool = opt_.toolLink;
        if (tool.empty()) {
            tool = defaultToolLink(model_, *model_.getLink(out_.baseLink));
            out_.notes.push_back("tool link: '" + tool +
                                 "' (none named: the deepest link that "
                                 "is named as a tool, else the deepest)");
        }
        const auto it = linkOfGroup_.find(tool);
        if (it == linkOfGroup_.end())
            nm_.fail(model_.getLink(tool)
                         ? nm_.link(tool) + " (tool_link) is not below base link '" +
                               out_.baseLink + "'"
                         : "no link named '" + tool + "' (tool_link)");
        if (it->second.first < 0)
            nm_.fail(nm_.link(tool) + " (tool_link) is fixed to the base link: no joint moves it");
        out_.toolJoint = it->second.first;
        out_.toolPoint = it->second.second.apply(opt_.toolPoint);
    }

    void addShapes(const urdf::Link& link, int group, const Frame& f) {
        for (const auto& c : link.collision_array) {
            if (!c || !c->geometry) continue;
            UrdfShape s;
            s.link = link.name;
            s.joint = group;
            const Frame g = f * frameOf(c->origin);
            s.position = g.t;
            s.rotation = g.R;
            switch (c->geometry->type) {
            case urdf::Geometry::BOX: {
                const auto& b = static_cast<const urdf::Box&>(*c->geometry);
                s.kind = UrdfShape::Kind::Box;
                s.halfExtents = 0.5 * vec(b.dim);
                break;
            }
            case urdf::Geometry::CYLINDER: {
                const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
                s.kind = UrdfShape::Kind::Cylinder;
                s.radius = y.radius, s.length = y.length;
                break;
            }
            case urdf::Geometry::SPHERE:
                s.kind = UrdfShape::Kind::Sphere;
                s.radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
                break;
            case urdf::Geometry::MESH: {
                const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
                s.kind = UrdfShape::Kind::Mesh;
                s.mesh = m.filename;
                s.meshScale = vec(m.scale);
                break;
            }
            default:
                continue;
            }
            const bool finite = s.position.allFinite() && s.rotation.allFinite() &&
                                s.halfExtents.allFinite() && std::isfinite(s.radius) &&
                                std::isfinite(s.length) && s.meshScale.allFinite();
            if (!finite)
                nm_.fail(nm_.link(link.name) + ": a <collision> has a value that is not finite");
            out_.shapes.push_back(s);
        }
    }

    void noteWhatIsIgnored(const urdf::Link& base) {
        int damped = 0;
        for (const auto& [name, j] : model_.joints_)
            if (j->dynamics && (j->dynamics->damping != 0 || j->dynamics->friction != 0)) ++damped;
        if (damped)
            out_.notes.push_back(std::to_string(damped) +
                                 " joint(s) give <dynamics> damping or friction, which the "
                                 "model does not have: ignored");
        int meshes = 0;
        for (const auto& sh : out_.shapes) meshes += sh.kind == UrdfShape::Kind::Mesh;
        if (!out_.shapes.empty())
            out_.notes.push_back(std::to_string(out_.shapes.size()) + " <collision> shape(s), " +
                                 std::to_string(meshes) +
                                 " of them mesh(es): the scene's link bodies with "
                                 "robot.collision true (docs/urdf.md)");
        (void)base;
    }

    static constexpr size_t kMaxLinks = 4096; // the walk's depth stays far from the stack's
    const urdf::ModelInterface& model_;
    const Outline& outline_;
    const UrdfImportOptions& opt_;
    Namer nm_;
    UrdfRobot out_;
    std::map<std::string, int> index_;
    std::map<int, const urdf::Link*> groupLink_;
    std::map<int, std::vector<std::string>> merged_;
    std::map<std::string, std::pair<int, Frame>> linkOfGroup_;
};

} // namespace

UrdfRobot importUrdf(const std::string& xml, const UrdfImportOptions& options,
                     const std::string& label) {
    const Outline outline = outlineOf(xml, label);
    const urdf::ModelInterfaceSharedPtr model = parseModel(xml, label);
    return Importer(*model, outline, options, label).run();
}

namespace {
std::string readUrdfText(const std::string& path) {
    const auto dot = path.rfind('.');
    if (dot != std::string::npos && path.substr(dot) == ".xacro")
        throw UrdfError(path + ": a xacro file; run xacro first (xacro " + path +
                        " > robot.urdf) and import the URDF it writes");
    using P = BoundedRead::Problem;
    BoundedRead r = readBoundedFile(path, kMaxUrdfBytes);
    switch (r.problem) {
    case P::None:
        break;
    case P::Missing:
        throw UrdfError(path + ": no such file");
    case P::Directory:
    case P::NotRegular:
        throw UrdfError(path + ": not a regular file");
    case P::TooLarge:
        throw UrdfError(path + ": larger than " + std::to_string(kMaxUrdfBytes >> 20) +
                        " MiB, which is as much as is read");
    case P::Unreadable:
        throw UrdfError(path + ": cannot be read");
    }
    return std::move(r.text);
}
} // namespace

UrdfRobot importUrdfFile(const std::string& path, const UrdfImportOptions& options) {
    return importUrdf(readUrdfText(path), options, path);
}

UrdfSummary summarizeUrdfFile(const std::string& path) {
    const std::string xml = readUrdfText(path);
    const Outline outline = outlineOf(xml, path);
    const urdf::ModelInterfaceSharedPtr model = parseModel(xml, path);
    UrdfSummary s;
    s.name = model->getName();
    s.rootLink = model->getRoot()->name;
    s.defaultToolLink = defaultToolLink(*model, *model->getRoot());
    std::vector<std::pair<int, std::string>> links;
    for (const auto& [name, line] : outline.linkLine) links.push_back({line, name});
    std::sort(links.begin(), links.end());
    for (const auto& [line, name] : links) s.links.push_back(name);
    for (const auto& [name, link] : model->links_)
        for (const auto& c : link->collision_array)
            if (c && c->geometry) {
                ++s.collisionShapes;
                s.collisionMeshes += c->geometry->type == urdf::Geometry::MESH;
            }
    for (const auto& name : outline.jointOrder) {
        const urdf::JointConstSharedPtr j = model->getJoint(name);
        if (!j || (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS &&
                   j->type != urdf::Joint::PRISMATIC))
            continue;
        UrdfSummary::MovingJoint mj;
        mj.name = name;
        mj.type = j->type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
        if (j->type != urdf::Joint::CONTINUOUS && j->limits)
            mj.lower = j->limits->lower, mj.upper = j->limits->upper;
        if (j->mimic) mj.mimics = j->mimic->joint_name;
        s.joints.push_back(mj);
    }
    return s;
}

} // namespace maxload
