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

/// The pointer as a dotted path in `doc`, an array element by its "name" where it has one.
std::string dottedPath(const Json& doc, const std::string& pointer) {
    std::string out;
    const Json* at = &doc;
    for (const std::string& t : tokensOf(pointer)) {
        std::string part = t;
        const Json* next = nullptr;
        if (at && at->is_array() && !t.empty() &&
            t.find_first_not_of("0123456789") == std::string::npos) {
            const size_t k = std::stoul(t);
            if (k < at->size()) {
                next = &(*at)[k];
                if (next->is_object() && next->contains("name") && (*next)["name"].is_string())
                    part = (*next)["name"].get<std::string>();
            }
        } else if (at && at->is_object() && at->contains(t)) {
            next = &(*at)[t];
        }
        out += (out.empty() ? "" : ".") + part;
        at = next;
    }
    return out.empty() ? std::string("(the whole scene)") : out;
}

std::string shortText(const Json& v) {
    std::string s = v.is_string() ? v.get<std::string>() : v.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}
} // namespace

std::vector<std::string> sceneChanges(const Json& before, const Json& after) {
    std::vector<std::string> out;
    for (const Json& op : Json::diff(before, after)) {
        const std::string kind = op.value("op", ""), pointer = op.value("path", "");
        // (named in the document the path exists in: the old one for a removal)
        const std::string path = dottedPath(kind == "remove" ? before : after, pointer);
        if (kind == "replace") {
            const Json::json_pointer p(pointer);
            out.push_back(path + ": " + shortText(before.at(p)) + " -> " + shortText(op["value"]));
        } else if (kind == "add") {
            out.push_back(path + ": added (" + shortText(op["value"]) + ")");
        } else if (kind == "remove") {
            out.push_back(path + ": removed");
        }
    }
    return out;
}

} // namespace maxload
