// The "base" section: what carries the arm, and which joints are the base's
// (docs/scene-format.md). Without it the joint tree implies the base (impliedBase).

#include "scene/SceneSections.h"

namespace maxload::scene {

namespace {
/// /base/joints: names of joints, each once; a rail's are prismatic and stand at the root of
/// the tree or on another of the base's joints.
std::vector<int> readBaseJoints(Reader& rd, const Json& bj, const std::string& p,
                                const std::vector<Joint>& joints) {
    std::vector<int> out;
    const Json* ja = rd.member(bj, p, "joints", true);
    if (!ja) return out;
    const std::string jp = child(p, "joints");
    if (!ja->is_array() || ja->empty()) {
        rd.error(jp, std::string("must be a non-empty array of joint names, not ") +
                         (ja->is_array() ? "an empty array" : typeName(*ja)));
        return out;
    }
    for (size_t k = 0; k < ja->size(); ++k) {
        const std::string ep = child(jp, k);
        const Json& e = (*ja)[k];
        if (!e.is_string()) {
            rd.error(ep, std::string("must be a joint's name, not ") + typeName(e));
            continue;
        }
        const int i = jointIndex(joints, e.get<std::string>());
        if (i < 0)
            rd.error(ep, "no joint named '" + e.get<std::string>() + "'");
        else if (std::find(out.begin(), out.end(), i) != out.end())
            rd.error(ep, "'" + e.get<std::string>() + "' is named twice");
        else
            out.push_back(i);
    }
    for (size_t k = 0; k < out.size(); ++k) {
        const Joint& J = joints[static_cast<size_t>(out[k])];
        const std::string ep = child(jp, k);
        if (J.type != JointType::Prismatic)
            rd.error(ep, "'" + J.name + "' is revolute; a rail's joints slide (prismatic)");
        else if (J.parent >= 0 && std::find(out.begin(), out.end(), J.parent) == out.end())
            rd.error(ep, "'" + J.name + "' rides on '" +
                             joints[static_cast<size_t>(J.parent)].name +
                             "', not on the world or another of the base's joints");
    }
    return out;
}
} // namespace

std::optional<BaseDescription> readBase(Reader& rd, const Json& doc,
                                        const std::vector<Joint>& joints) {
    const Json* bj = rd.member(doc, "", "base", false);
    const std::string p = "/base";
    if (!bj || !rd.isObject(*bj, p)) return std::nullopt;
    rd.checkKeys(*bj, p, {"kind", "joints"});
    BaseDescription base;
    rd.choice(*bj, p, "kind", base.kind, {{"rail", BaseKind::Rail}, {"fixed", BaseKind::Fixed}});
    if (base.kind == BaseKind::Fixed) {
        if (bj->contains("joints"))
            rd.error(child(p, "joints"), "a fixed base has no joints (remove the key)");
        return base;
    }
    base.joints = readBaseJoints(rd, *bj, p, joints);
    return base;
}

} // namespace maxload::scene
