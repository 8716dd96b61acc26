#include "scene/SceneDiff.h"

namespace maxload {

namespace {
/// A JSON Pointer's reference tokens ("/joints/1/motor" -> joints, 1, motor; ~1 is '/', ~0 '~').
std::vector<std::string> tokensOf(const std::string& pointer) {
    std::vector<std::string> out;
    std::string t;
    for (size_t k = 1; k <= pointer.size(); ++k) {
        if (k == pointer.size() || pointer[k] == '/') {
            out.push_back(t);
            t.clear();
        } else if (pointer[k] == '~' && k + 1 < pointer.size()) {
            t.push_back(pointer[k + 1] == '1' ? '/' : '~');
            ++k;
        } else {
            t.push_back(pointer[k]);
        }
    }
    return out;
}

/// The pointer as a dotted path ("/joints/theta1/motor/K1" -> joints.theta1.motor.K1).
std::string dottedPath(const std::string& pointer) {
    std::string out;
    for (const std::string& t : tokensOf(pointer)) out += (out.empty() ? "" : ".") + t;
    return out.empty() ? std::string("(the whole scene)") : out;
}

/// j with each array of objects that all have distinct string names turned into an object by
/// those names: elements are compared by name, not by place (removing the first of two
/// obstacles removes it, it does not rename the second).
Json keyedByName(const Json& j) {
    if (j.is_object()) {
        Json out = Json::object();
        for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = keyedByName(it.value());
        return out;
    }
    if (!j.is_array()) return j;
    Json byName = Json::object();
    bool named = !j.empty();
    for (const Json& e : j) {
        if (!e.is_object() || !e.contains("name") || !e["name"].is_string() ||
            byName.contains(e["name"].get<std::string>())) {
            named = false;
            break;
        }
        byName[e["name"].get<std::string>()] = keyedByName(e);
    }
    if (named) return byName;
    Json out = Json::array();
    for (const Json& e : j) out.push_back(keyedByName(e));
    return out;
}

std::string shortText(const Json& v) {
    std::string s = v.is_string() ? v.get<std::string>() : v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}
} // namespace

std::vector<std::string> sceneChanges(const Json& before, const Json& after) {
    const Json a = keyedByName(before), b = keyedByName(after);
    std::vector<std::string> out;
    for (const Json& op : Json::diff(a, b)) {
        const std::string kind = op.value("op", ""), pointer = op.value("path", "");
        const std::string path = dottedPath(pointer);
        if (kind == "replace") {
            const Json::json_pointer p(pointer);
            out.push_back(path + ": " + shortText(a.at(p)) + " -> " + shortText(op["value"]));
        } else if (kind == "add") {
            out.push_back(path + ": added (" + shortText(op["value"]) + ")");
        } else if (kind == "remove") {
            out.push_back(path + ": removed");
        }
    }
    return out;
}

} // namespace maxload
