// Dotted paths into a scene document: --set overrides and the messages of a path that names
// nothing.

#include "scene/SceneReader.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace maxload {

using namespace scene;

namespace {
// Resolve one dotted-path segment inside `node`; returns nullptr and sets `why` on failure.
Json* step(Json& node, const std::string& seg, bool last, std::string& ptr, std::string& why) {
    if (node.is_object()) {
        if (!node.contains(seg) && !last) {
            why = "has no key '" + seg + "'" +
                  (node.empty() ? std::string("; it is empty") : "; its keys: " + keyList(node));
            return nullptr;
        }
        ptr = child(ptr, seg);
        return &node[seg];
    }
    if (node.is_array()) {
        for (size_t i = 0; i < node.size(); ++i)
            if (node[i].is_object() && node[i].contains("name") && node[i]["name"] == seg) {
                ptr = child(ptr, i);
                return &node[i];
            }
        if (!seg.empty() && seg.find_first_not_of("0123456789") == std::string::npos) {
            const size_t i =
                seg.size() <= 9 ? std::stoul(seg) : node.size(); // absurd index: absent
            if (i < node.size()) {
                ptr = child(ptr, i);
                return &node[i];
            }
        }
        why = "has no element named '" + seg + "'; " +
              elementList(node, ptr.substr(ptr.rfind('/') + 1));
        return nullptr;
    }
    why = "is not an object or array";
    return nullptr;
}

std::vector<std::string> splitPath(const std::string& path) {
    std::vector<std::string> segs;
    std::string cur;
    for (char c : path) {
        if (c == '.') {
            segs.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    segs.push_back(cur);
    return segs;
}
} // namespace

std::string pathProblem(const Json& doc, const std::string& dottedPath, std::string& deepest) {
    Json copy = doc;
    std::string why;
    deepest.clear();
    Json* node = &copy;
    const auto segs = splitPath(dottedPath);
    for (size_t k = 0; k < segs.size() && node; ++k) {
        if (segs[k].empty()) return "has an empty path segment";
        node = step(*node, segs[k], k + 1 == segs.size(), deepest, why);
    }
    return node ? "" : why; // (deepest "": the whole scene)
}

std::string pointerOfPath(const Json& doc, const std::string& dottedPath) {
    Json copy = doc;
    std::string ptr, why;
    Json* node = &copy;
    const auto segs = splitPath(dottedPath);
    for (size_t k = 0; k < segs.size() && node; ++k)
        node = step(*node, segs[k], k + 1 == segs.size(), ptr, why);
    return node ? ptr : std::string();
}

void applyOverride(Json& doc, const std::string& dottedPath, const std::string& value) {
    const auto segs = splitPath(dottedPath);
    for (const auto& s : segs)
        if (s.empty()) throw ScenarioError("", "--set " + dottedPath + ": empty path segment");
    Json* node = &doc;
    std::string ptr, why;
    for (size_t k = 0; k < segs.size(); ++k) {
        Json* next = step(*node, segs[k], k + 1 == segs.size(), ptr, why);
        if (!next) // ("": the whole scene, which SceneIssue::text() writes "the scene")
            throw ScenarioError(ptr, "--set " + dottedPath + ": " +
                                         (ptr.empty() ? "the scene" : ptr) + " " + why);
        node = next;
    }
    try {
        *node = parseSceneValue(value, ptr);
    } catch (const Json::parse_error&) {
        *node = value; // bare words and expressions are strings
    } catch (const Json::exception&) {
        throw ScenarioError(ptr,
                            "--set " + dottedPath + ": '" + value + "' is not a finite number");
    }
}

} // namespace maxload
