#include "scene/SceneLoader.h"

#include "support/Format.h"
#include "scene/Expression.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace maxload {

namespace {

std::string escapeToken(const std::string& key) {
    std::string out;
    for (char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}
std::string child(const std::string& ptr, const std::string& key) {
    return ptr + "/" + escapeToken(key);
}
std::string child(const std::string& ptr, size_t index) {
    return ptr + "/" + std::to_string(index);
}

const char* typeName(const Json& v) {
    switch (v.type()) {
    case Json::value_t::null:
        return "null";
    case Json::value_t::object:
        return "an object";
    case Json::value_t::array:
        return "an array";
    case Json::value_t::string:
        return "a string";
    case Json::value_t::boolean:
        return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
        return "a number";
    default:
        return "an unsupported value";
    }
}

/// The edit distance of two keys with case ignored, a swap of two neighbours counting as one
/// edit (the optimal string alignment distance).
size_t keyDistance(const std::string& a, const std::string& b) {
    const auto low = [](char c) {
        return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    };
    const size_t n = a.size(), m = b.size();
    std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1, 0));
    for (size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            const size_t cost = low(a[i - 1]) == low(b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && low(a[i - 1]) == low(b[j - 2]) && low(a[i - 2]) == low(b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

/// Whether the key `typed` is a near miss of the key `meant`: the same but for case, or a few
/// edits off for its length (two from 6 characters, one from 3, none below: "K1" and "K2" are
/// both keys). -1: no, else the distance.
int nearMiss(const std::string& typed, const std::string& meant) {
    const size_t longer = std::max(typed.size(), meant.size());
    if (longer - std::min(typed.size(), meant.size()) > 2) return -1; // (and a huge key is cheap)
    const size_t d = keyDistance(typed, meant);
    return d <= std::min<size_t>(2, meant.size() / 3) ? static_cast<int>(d) : -1;
}

/// At most this many keys or names are listed in a message (a stranger's file may have millions).
constexpr size_t kMaxListed = 24;

/// The object's keys as a message lists them: "start, goal, duration".
std::string keyList(const Json& obj) {
    std::string s;
    size_t k = 0;
    for (auto it = obj.begin(); it != obj.end(); ++it, ++k) {
        if (k == kMaxListed) {
            s += ", ... (" + std::to_string(obj.size()) + " keys)";
            break;
        }
        s += (k > 0 ? ", " : "") + it.key();
    }
    return s;
}

/// An array's elements as a message names them, by the array's key `key`: "the joints are
/// theta0, theta1 (or 0 to 1 by index)".
std::string elementList(const Json& arr, const std::string& key) {
    if (arr.empty()) return "the array is empty";
    const std::string what = key == "joints"       ? "joints"
                             : key == "redundancy" ? "redundancy functions"
                             : key == "obstacles"  ? "obstacles"
                             : key == "links"      ? "links"
                                                   : "elements";
    const std::string byIndex =
        arr.size() == 1 ? "0 by index" : "0 to " + std::to_string(arr.size() - 1) + " by index";
    std::string names;
    bool named = false;
    for (size_t i = 0; i < arr.size(); ++i) {
        if (i == kMaxListed) {
            names += ", ...";
            break;
        }
        const Json& e = arr[i];
        const bool hasName = e.is_object() && e.contains("name") && e["name"].is_string();
        named = named || hasName;
        names += (i > 0 ? ", " : "") + (hasName ? e["name"].get<std::string>() : std::to_string(i));
    }
    if (!named) return "the " + what + " have no names: " + byIndex;
    return "the " + what + " are " + names + " (or " + byIndex + ")";
}

/// A physically meaningful range of a scene number: the loader refuses a value outside it with
/// the range in the message, so nothing absurd (1e-9 N·m motors, 1e300 m tool points) reaches
/// the kinematics, the LP or the files.
struct Range {
    double lo, hi;
    const char* unit; ///< with its leading space, or ""
};

/// Every range in one table (docs/scene-format.md lists them). The bounds leave room around
/// any real mobile manipulator; they are what the engine's scaling and tolerances are made for.
namespace ranges {
constexpr Range kCoordinate{-1e3, 1e3, " m"};  ///< points, offsets, positions
constexpr Range kSize{0, 1e3, " m"};           ///< radii, half lengths, half extents
constexpr Range kGravity{-100, 100, " m/s^2"}; ///< each component
constexpr Range kAxis{-1e6, 1e6, ""};          ///< each component, before normalization
constexpr Range kStallTorque{1e-3, 1e6, " N·m (N for a prismatic joint)"}; ///< K1
constexpr Range kSlope{0, 1e6, " N·m·s/rad (N·s/m)"};                      ///< K2
constexpr Range kMass{1e-6, 1e6, " kg"};
constexpr Range kInertia{-1e6, 1e6, " kg·m^2"};
constexpr Range kJointValue{-1e4, 1e4, " rad (m)"}; ///< limits, IK seeds
constexpr Range kRedundancyValue{-1e4, 1e4, ""};    ///< offset, start, end
constexpr Range kCoefficient{-1e3, 1e3, ""};
constexpr Range kEndTolerance{0, 1e3, " (m or rad, /s)"};
constexpr Range kEndWeight{0, 1e6, ""};
constexpr Range kMaxLoad{0, 1e6, " kg"};
constexpr Range kClearance{0, 10, " m"};
constexpr Range kFloor{-1e3, 1e3, " m"};
constexpr Range kTrustRadius{1e-9, 1e3, ""};
constexpr Range kDefect{1e-15, 1e3, ""};
constexpr Range kLoadChange{1e-12, 1, ""};
constexpr Range kElasticWeight{1e-6, 1e12, ""};
constexpr Range kSingularity{1e-15, 1e6, ""};
constexpr Range kLpTimeLimit{1e-2, 86400, " s"};
constexpr Range kRateWeight{0, 1e3, ""};
} // namespace ranges

class Reader {
public:
    std::vector<SceneIssue> errors, warnings;

    /// Whether `v` lies in `r`; if not, an error at `ptr` with the range.
    bool within(const std::string& ptr, double v, const Range& r) {
        if (v >= r.lo && v <= r.hi) return true;
        error(ptr, "must be within " + numberText(r.lo, 10) + " to " + numberText(r.hi, 10) +
                       r.unit + " (got " + numberText(v, 10) + ")");
        return false;
    }

    void error(const std::string& ptr, const std::string& msg) { errors.push_back({ptr, msg}); }
    void warn(const std::string& ptr, const std::string& msg) { warnings.push_back({ptr, msg}); }

    bool isObject(const Json& v, const std::string& ptr) {
        if (v.is_object()) return true;
        error(ptr, std::string("must be an object, not ") + typeName(v));
        return false;
    }

    /// The keys the object at `ptr` may have (checkKeys says them), for the guesses at a typo.
    void knownKeys(const std::string& ptr, std::vector<std::string> keys) {
        known_[ptr] = std::move(keys);
    }

    /// Warns of each key of `obj` not in `known`, naming the known key it is a near miss of
    /// (one the object lacks: "duraton" beside "duration" is a second key, not a typo).
    void checkKeys(const Json& obj, const std::string& ptr,
                   std::initializer_list<const char*> known) {
        knownKeys(ptr, std::vector<std::string>(known.begin(), known.end()));
        const std::set<std::string> k(known.begin(), known.end());
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            if (k.count(it.key())) continue;
            const std::string* meant = nullptr;
            int best = -1;
            for (const std::string& m : known_[ptr])
                if (const int d = nearMiss(it.key(), m);
                    d >= 0 && !obj.contains(m) && (best < 0 || d < best))
                    meant = &m, best = d;
            warn(child(ptr, it.key()),
                 "unknown key, ignored" + (meant ? "; did you mean '" + *meant + "'?" : ""));
        }
    }

    const Json* member(const Json& obj, const std::string& ptr, const char* key, bool required) {
        if (!obj.is_object()) return nullptr;
        auto it = obj.find(key);
        if (it == obj.end()) {
            if (required) error(child(ptr, key), "is missing" + typoOf(obj, ptr, key));
            return nullptr;
        }
        return &*it;
    }

    std::optional<double> number(const Json& v, const std::string& ptr) {
        if (v.is_number()) {
            const double d = v.get<double>();
            if (!std::isfinite(d)) {
                error(ptr, "must be a finite number");
                return std::nullopt;
            }
            return d;
        }
        if (v.is_string()) {
            std::string why;
            auto d = evaluateExpression(v.get<std::string>(), &why);
            if (!d)
                error(ptr, "\"" + v.get<std::string>() + "\" is not a number or expression (" +
                               why + ")");
            return d;
        }
        error(ptr, std::string("must be a number, not ") + typeName(v));
        return std::nullopt;
    }

    std::optional<double> number(const Json& obj, const std::string& ptr, const char* key,
                                 std::optional<double> fallback = std::nullopt) {
        const Json* v = member(obj, ptr, key, !fallback.has_value());
        if (!v) return fallback;
        return number(*v, child(ptr, key));
    }

    std::optional<int> integer(const Json& obj, const std::string& ptr, const char* key,
                               std::optional<int> fallback = std::nullopt) {
        const Json* v = member(obj, ptr, key, !fallback.has_value());
        if (!v) return fallback;
        const std::string p = child(ptr, key);
        if (v->is_number_integer() || v->is_number_unsigned()) {
            // unsigned first: 2^64 - 1 read as a signed number would wrap to -1
            const bool tooLarge =
                v->is_number_unsigned() && v->get<unsigned long long>() > 1000000000ULL;
            const long long i = tooLarge ? 0 : v->get<long long>();
            if (tooLarge || i < -1000000000LL || i > 1000000000LL) {
                error(p, "is out of range (got " + v->dump() + ")");
                return std::nullopt;
            }
            return static_cast<int>(i);
        }
        if (v->is_number_float()) {
            const double d = v->get<double>();
            if (std::isfinite(d) && d == std::floor(d)) {
                if (std::fabs(d) < 1e9) return static_cast<int>(d);
                error(p, "is out of range");
                return std::nullopt;
            }
        }
        error(p, std::string("must be an integer, not ") + typeName(*v) +
                     (v->is_number() ? " with a fraction" : ""));
        return std::nullopt;
    }

    std::optional<bool> boolean(const Json& obj, const std::string& ptr, const char* key,
                                bool fallback) {
        const Json* v = member(obj, ptr, key, false);
        if (!v) return fallback;
        if (!v->is_boolean()) {
            error(child(ptr, key), std::string("must be true or false, not ") + typeName(*v));
            return std::nullopt;
        }
        return v->get<bool>();
    }

    /// A string member that names one of `options` (the first is the default); sets `target`.
    template <class E>
    void choice(const Json& obj, const std::string& ptr, const char* key, E& target,
                std::initializer_list<std::pair<const char*, E>> options) {
        auto v = string(obj, ptr, key, std::string(options.begin()->first));
        if (!v) return;
        std::string names;
        for (const auto& [name, value] : options) {
            if (*v == name) {
                target = value;
                return;
            }
            names += (names.empty() ? "\"" : " or \"") + std::string(name) + "\"";
        }
        error(ptr + "/" + key, "must be " + names + ", not \"" + *v + "\"");
    }

    std::optional<std::string> string(const Json& obj, const std::string& ptr, const char* key,
                                      std::optional<std::string> fallback = std::nullopt) {
        const Json* v = member(obj, ptr, key, !fallback.has_value());
        if (!v) return fallback;
        if (!v->is_string()) {
            error(child(ptr, key), std::string("must be a string, not ") + typeName(*v));
            return std::nullopt;
        }
        return v->get<std::string>();
    }

    std::optional<Vec3> vec3(const Json& v, const std::string& ptr,
                             const Range& r = ranges::kCoordinate) {
        if (!v.is_array() || v.size() != 3) {
            error(ptr,
                  std::string("must be an array of 3 numbers, not ") +
                      (v.is_array() ? "an array of " + std::to_string(v.size()) : typeName(v)));
            return std::nullopt;
        }
        Vec3 out;
        bool ok = true;
        for (size_t i = 0; i < 3; ++i) {
            auto d = number(v[i], child(ptr, i));
            if (d && within(child(ptr, i), *d, r))
                out(static_cast<Eigen::Index>(i)) = *d;
            else
                ok = false;
        }
        return ok ? std::optional<Vec3>(out) : std::nullopt;
    }

    std::optional<Vec3> vec3(const Json& obj, const std::string& ptr, const char* key,
                             std::optional<Vec3> fallback = std::nullopt,
                             const Range& r = ranges::kCoordinate) {
        const Json* v = member(obj, ptr, key, !fallback.has_value());
        if (!v) return fallback;
        return vec3(*v, child(ptr, key), r);
    }

    std::optional<Mat3> mat3(const Json& obj, const std::string& ptr, const char* key,
                             std::optional<Mat3> fallback, const Range& r) {
        const Json* v = member(obj, ptr, key, !fallback.has_value());
        if (!v) return fallback;
        const std::string p = child(ptr, key);
        if (!v->is_array() || v->size() != 3) {
            error(p, "must be a 3 x 3 matrix: an array of 3 rows of 3 numbers");
            return std::nullopt;
        }
        Mat3 m;
        bool ok = true;
        for (size_t k = 0; k < 3; ++k) {
            auto row = vec3((*v)[k], child(p, k), r);
            if (row)
                m.row(static_cast<Eigen::Index>(k)) = row->transpose();
            else
                ok = false;
        }
        return ok ? std::optional<Mat3>(m) : std::nullopt;
    }

    std::optional<Mat3> rotation(const Json& obj, const std::string& ptr, const char* key) {
        auto R = mat3(obj, ptr, key, Mat3::Identity(), Range{-2, 2, ""});
        if (!R) return R;
        const double orth = (R->transpose() * *R - Mat3::Identity()).cwiseAbs().maxCoeff();
        if (orth > 1e-6 || R->determinant() < 0) {
            error(child(ptr, key), "must be a rotation matrix (orthonormal rows, determinant +1)");
            return std::nullopt;
        }
        return R;
    }

private:
    /// For a missing required `key`: the unknown key of `obj` that is its nearest near miss, as
    /// "; did you mean 'K1' (the scene has 'k1')?"; "" if there is none.
    std::string typoOf(const Json& obj, const std::string& ptr, const std::string& key) const {
        const auto known = known_.find(ptr);
        const auto isKnown = [&](const std::string& k) {
            return known != known_.end() &&
                   std::find(known->second.begin(), known->second.end(), k) != known->second.end();
        };
        std::string typed;
        int best = -1;
        for (auto it = obj.begin(); it != obj.end(); ++it)
            if (const int d = nearMiss(it.key(), key);
                d >= 0 && !isKnown(it.key()) && (best < 0 || d < best))
                typed = it.key(), best = d;
        return best < 0 ? "" : "; did you mean '" + key + "' (the scene has '" + typed + "')?";
    }

    std::map<std::string, std::vector<std::string>> known_; ///< by the object's pointer
};

double limitValue(Reader& rd, const Json& lim, const std::string& ptr, const char* key,
                  double inf) {
    const Json* v = rd.member(lim, ptr, key, false);
    if (!v || v->is_null()) return inf;
    auto d = rd.number(*v, child(ptr, key));
    // a joint without a limit says null; 1e300 is not a limit
    return d && rd.within(child(ptr, key), *d, ranges::kJointValue) ? *d : inf;
}

} // namespace

namespace {
/// Tracks where the parser is (as a JSON pointer) and refuses values nested deeper than
/// kMaxSceneDepth: a scene needs about six levels, and a document nested tens of thousands deep
/// would overflow the stack of any recursive walk over it (the loader's, the app's, a dump).
class DepthGuard {
public:
    explicit DepthGuard(std::string base = "") : base_(std::move(base)) {}
    bool operator()(int depth, Json::parse_event_t event, Json& parsed) {
        using E = Json::parse_event_t;
        switch (event) {
        case E::object_start:
        case E::array_start:
            if (depth >= kMaxSceneDepth)
                throw ScenarioError(pointer(), "nested deeper than " +
                                                   std::to_string(kMaxSceneDepth) +
                                                   " levels (a scene needs about 6)");
            frames_.push_back({event == E::array_start, 0, {}});
            break;
        case E::key:
            // an ordered object looks a key up by a linear search, so a million keys in one
            // object (a 10 MB file) would take the parser minutes
            if (++frames_.back().index > kMaxObjectKeys)
                throw ScenarioError(pointer(frames_.size() - 1),
                                    "has more than " + std::to_string(kMaxObjectKeys) +
                                        " keys (a scene's objects have a few dozen)");
            frames_.back().key = parsed.get<std::string>();
            break;
        case E::object_end:
        case E::array_end:
            frames_.pop_back();
            next();
            break;
        case E::value:
            next();
            break;
        }
        return true;
    }

private:
    struct Frame {
        bool array;
        size_t index; ///< an array's element, or the number of an object's keys so far
        std::string key;
    };
    void next() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    }
    /// Where the parser is: the pointer through the first `frames` containers (all of them by
    /// default; one fewer names the innermost container itself).
    std::string pointer(size_t frames = size_t(-1)) const {
        std::string p = base_;
        for (size_t k = 0; k < std::min(frames, frames_.size()); ++k) {
            const Frame& f = frames_[k];
            p = f.array ? child(p, f.index) : child(p, f.key);
        }
        return p;
    }
    std::string base_; ///< where the parsed text goes in the scene (a --set value's field)
    std::vector<Frame> frames_;
};
} // namespace

Json parseSceneValue(const std::string& text, const std::string& pointer) {
    DepthGuard guard(pointer); // a value nested 100,000 deep is as hostile as such a file
    return Json::parse(text, std::ref(guard));
}

Json parseSceneText(const std::string& text) {
    try {
        DepthGuard guard;
        return Json::parse(text, std::ref(guard));
    } catch (const Json::parse_error& e) {
        size_t line = 1, col = 1;
        const size_t upto = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
        for (size_t i = 0; i < upto; ++i) {
            if (text[i] == '\n') {
                ++line;
                col = 1;
            } else {
                ++col;
            }
        }
        std::string what = e.what();
        const auto pos = what.find("syntax error");
        if (pos != std::string::npos) what = what.substr(pos);
        throw ScenarioError("", "malformed JSON at line " + std::to_string(line) + ", column " +
                                    std::to_string(col) + ": " + what);
    } catch (const Json::exception& e) {
        // e.g. out_of_range 406 for a number like 1e999 that does not fit a double
        std::string what = e.what();
        const auto pos = what.find("] ");
        throw ScenarioError("", "invalid JSON: " +
                                    (pos != std::string::npos ? what.substr(pos + 2) : what));
    }
}

Json readSceneFile(const std::string& path) {
    // Regular files only, asked before opening: opening a FIFO blocks until a writer comes,
    // and a device (/dev/zero, /dev/urandom) never ends.
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st))
        throw ScenarioError("", "cannot open scene file '" + path + "': no such file");
    if (std::filesystem::is_directory(st))
        throw ScenarioError("", "'" + path + "' is a directory, not a scene file");
    if (!std::filesystem::is_regular_file(st))
        throw ScenarioError("", "'" + path +
                                    "' is not a regular file (a FIFO, a socket or a device): "
                                    "a scene must be a JSON file");
    const auto tooLarge = [&] {
        return ScenarioError("", "scene file '" + path + "' is larger than " +
                                     std::to_string(kMaxSceneBytes >> 20) + " MiB");
    };
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxSceneBytes) throw tooLarge();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ScenarioError("", "cannot open scene file '" + path + "'");
    // Read by the size the file has, in chunks: a file that grows while it is read is still
    // cut at the limit and one byte more, and a 2 KB scene costs 2 KB, not the limit.
    std::string text;
    text.reserve(ec ? 0 : static_cast<size_t>(size) + 1);
    char chunk[64 * 1024];
    while (in && text.size() <= kMaxSceneBytes) {
        in.read(chunk, sizeof chunk);
        text.append(chunk, static_cast<size_t>(in.gcount()));
    }
    if (text.size() > kMaxSceneBytes) throw tooLarge();
    return parseSceneText(text);
}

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

namespace {
/// The "checks" section: settings of the closed-loop execution check (checks/Tracking.h).
void readChecks(Reader& rd, const Json& doc, TrackingSettings& t) {
    const Json* cj = rd.member(doc, "", "checks", false);
    if (!cj || !rd.isObject(*cj, "/checks")) return;
    rd.checkKeys(*cj, "/checks", {"tracking"});
    const Json* tj = rd.member(*cj, "/checks", "tracking", false);
    if (!tj || !rd.isObject(*tj, "/checks/tracking")) return;
    const std::string p = "/checks/tracking";
    rd.checkKeys(*tj, p, {"natural_frequency", "damping", "tolerance", "substeps"});
    auto bounded = [&](const char* key, double& target, double lo, double hi, const char* unit) {
        if (auto v = rd.number(*tj, p, key, target)) {
            if (!(*v > lo && *v <= hi))
                rd.error(child(p, key), "must be > " + numberText(lo, 10) +
                                            " and <= " + numberText(hi, 10) + unit + " (got " +
                                            numberText(*v, 10) + ")");
            else
                target = *v;
        }
    };
    bounded("natural_frequency", t.naturalFrequency, 0.0, 1e4, " rad/s");
    bounded("damping", t.damping, 0.0, 100.0, "");
    bounded("tolerance", t.tolerance, 0.0, 100.0, " m");
    if (auto v = rd.integer(*tj, p, "substeps", t.substeps)) {
        if (*v < 20 || *v > 1000)
            rd.error(child(p, "substeps"), "RK4 steps per interval must be 20 to 1000 (h/20 or "
                                           "finer; got " +
                                               std::to_string(*v) + ")");
        else
            t.substeps = *v;
    }
}

/// The "geometry" section (docs/scene-format.md): read after the robot model, whose joint
/// names and child origins it uses.
/// A length of /geometry that may be 0 (clearance, load radius), in its range.
void nonNegativeLength(Reader& rd, const Json& obj, const std::string& ptr, const char* key,
                       double def, double& target, const Range& range) {
    if (auto v = rd.number(obj, ptr, key, def)) {
        if (*v < 0)
            rd.error(child(ptr, key), "must be >= 0 m (got " + numberText(*v, 10) + ")");
        else if (rd.within(child(ptr, key), *v, range))
            target = *v;
    }
}

/// A box's half extents, each > 0 m.
Vec3 boxHalfExtents(Reader& rd, const Json& obj, const std::string& ptr) {
    // (each element's magnitude first; the sign is the vector's rule)
    const auto h = rd.vec3(obj, ptr, "half_extents", std::nullopt, ranges::kCoordinate);
    if (h && !(h->minCoeff() > 0))
        rd.error(ptr + "/half_extents", "every half extent must be > 0 m");
    return h.value_or(Vec3::Zero());
}

/// The load: a radius (m), or {"radius": r} or {"density": rho} (the radius follows m_L).
void readLoadGeometry(Reader& rd, const Json& gj, const std::string& p, SceneGeometry& G) {
    if (const Json* lj = rd.member(gj, p, "load", false)) {
        if (lj->is_object()) {
            const std::string lp = p + "/load";
            rd.checkKeys(*lj, lp, {"radius", "density"});
            if (lj->contains("radius") == lj->contains("density"))
                rd.error(lp, "give the load's radius or its density (one of them)");
            nonNegativeLength(rd, *lj, lp, "radius", 0.0, G.loadRadius, ranges::kClearance);
            if (lj->contains("density"))
                if (auto rho = rd.number(*lj, lp, "density")) {
                    // from a foam to the densest metals, with room: outside it the radius is
                    // not a sensible body
                    if (!(*rho >= 1 && *rho <= 1e5))
                        rd.error(lp + "/density",
                                 "must be 1 to 100000 kg/m^3 (got " + numberText(*rho, 10) + ")");
                    else
                        G.loadDensity = *rho;
                }
        } else {
            nonNegativeLength(rd, gj, p, "load", 0.0, G.loadRadius, ranges::kClearance);
        }
    }
}

void readTrack(Reader& rd, const Json& gj, const std::string& p, SceneGeometry& G) {
    if (const Json* tj = rd.member(gj, p, "track", false)) {
        const std::string tp = p + "/track";
        if (rd.isObject(*tj, tp)) {
            rd.checkKeys(*tj, tp, {"position", "half_extents", "rotation"});
            G.hasTrack = true;
            G.track.name = "track";
            G.track.position = rd.vec3(*tj, tp, "position").value_or(Vec3::Zero());
            G.track.rotation = rd.rotation(*tj, tp, "rotation").value_or(Mat3::Identity());
            const Vec3 h = boxHalfExtents(rd, *tj, tp);
            G.track.shape = ShapeSpec::box(h);
        }
    }
}

/// One link body of /geometry/links: a capsule (radius, from, to) or a box, on its joint.
/// Returns false where the joint is unknown (the error is recorded).
bool readLinkGeometry(Reader& rd, const Json& l, const std::string& lp, const RobotModel& model,
                      LinkGeometry& g) {
    rd.checkKeys(l, lp,
                 {"joint", "shape", "radius", "from", "to", "half_extents", "center", "rotation"});
    if (auto name = rd.string(l, lp, "joint")) {
        g.joint = model.jointIndex(*name);
        if (g.joint < 0) rd.error(lp + "/joint", "no joint named \"" + *name + "\"");
    }
    rd.choice(l, lp, "shape", g.box, {{"capsule", false}, {"box", true}});
    if (g.box) {
        for (const char* k : {"radius", "from", "to"})
            if (l.contains(k))
                rd.error(child(lp, k), std::string("a box link takes half_extents, "
                                                   "center and rotation, not ") +
                                           k);
        const Vec3 h = boxHalfExtents(rd, l, lp);
        g.halfExtents = h;
        g.rotation = rd.rotation(l, lp, "rotation").value_or(Mat3::Identity());
    } else {
        for (const char* k : {"half_extents", "center", "rotation"})
            if (l.contains(k))
                rd.error(child(lp, k),
                         std::string("a capsule link takes radius, from and to, not ") + k +
                             " (or set \"shape\": \"box\")");
        if (auto r = rd.number(l, lp, "radius")) {
            if (!(*r > 0))
                rd.error(lp + "/radius",
                         "link radius must be > 0 m (got " + numberText(*r, 10) + ")");
            else if (rd.within(lp + "/radius", *r, ranges::kSize))
                g.radius = *r;
        }
    }
    if (g.joint < 0) return false;
    // Default segment: the joint frame's origin to the link's far end
    const Vec3 to = model.linkEnd(g.joint);
    g.from = rd.vec3(l, lp, "from", Vec3::Zero()).value_or(Vec3::Zero());
    g.to = rd.vec3(l, lp, "to", to).value_or(to);
    if (g.box) {
        const Vec3 mid = 0.5 * to; // the default segment's middle
        g.center = rd.vec3(l, lp, "center", mid).value_or(mid);
    }
    return true;
}

/// One obstacle of /geometry/obstacles: a box, sphere, cylinder or capsule, placed in the world.
Obstacle readObstacle(Reader& rd, const Json& o, const std::string& op, size_t i) {
    rd.checkKeys(
        o, op, {"name", "shape", "position", "rotation", "radius", "half_length", "half_extents"});
    Obstacle ob;
    ob.name = rd.string(o, op, "name", "obstacle " + std::to_string(i + 1)).value_or("");
    ob.position = rd.vec3(o, op, "position").value_or(Vec3::Zero());
    ob.rotation = rd.rotation(o, op, "rotation").value_or(Mat3::Identity());
    ShapeKind kind = ShapeKind::Box;
    rd.choice(o, op, "shape", kind,
              {{"box", ShapeKind::Box},
               {"sphere", ShapeKind::Sphere},
               {"cylinder", ShapeKind::Cylinder},
               {"capsule", ShapeKind::Capsule}});
    auto positiveAt = [&](const char* key) {
        const auto v = rd.number(o, op, key);
        if (v && !(*v > 0))
            rd.error(child(op, key), "must be > 0 m (got " + numberText(*v, 10) + ")");
        else if (v && !rd.within(child(op, key), *v, ranges::kSize))
            return 0.0;
        return v.value_or(0.0);
    };
    if (kind == ShapeKind::Box) {
        const Vec3 h = boxHalfExtents(rd, o, op);
        ob.shape = ShapeSpec::box(h);
    } else if (kind == ShapeKind::Sphere) {
        ob.shape = ShapeSpec::sphere(positiveAt("radius"));
    } else {
        const double r = positiveAt("radius"), hl = positiveAt("half_length");
        ob.shape =
            kind == ShapeKind::Cylinder ? ShapeSpec::cylinder(r, hl) : ShapeSpec::capsule(r, hl);
    }
    return ob;
}

void readGeometry(Reader& rd, const Json& gj, Scenario& sc) {
    const std::string p = "/geometry";
    SceneGeometry& G = sc.geometry;
    rd.checkKeys(
        gj, p,
        {"clearance", "floor", "links", "load", "obstacles", "samples_per_interval", "track"});
    nonNegativeLength(rd, gj, p, "clearance", 0.0, G.clearance, ranges::kClearance);
    if (auto S = rd.integer(gj, p, "samples_per_interval", G.samplesPerInterval)) {
        if (*S < 1 || *S > 100)
            rd.error(p + "/samples_per_interval",
                     "must be 1 (the nodes only) to 100 (got " + std::to_string(*S) + ")");
        else
            G.samplesPerInterval = *S;
    }
    if (const Json* fl = rd.member(gj, p, "floor", false)) {
        if (auto z = rd.number(*fl, p + "/floor"); z && rd.within(p + "/floor", *z, ranges::kFloor))
            G.hasFloor = true, G.floorHeight = *z;
    }
    readLoadGeometry(rd, gj, p, G);
    readTrack(rd, gj, p, G);
    if (const Json* la = rd.member(gj, p, "links", false)) {
        if (!la->is_array()) rd.error(p + "/links", "must be an array of {joint, radius}");
        for (size_t i = 0; la->is_array() && i < la->size(); ++i) {
            const std::string lp = child(p + "/links", i);
            LinkGeometry g;
            if (rd.isObject((*la)[i], lp) && readLinkGeometry(rd, (*la)[i], lp, sc.model, g))
                G.links.push_back(g);
        }
    }
    if (const Json* oa = rd.member(gj, p, "obstacles", false)) {
        if (!oa->is_array()) rd.error(p + "/obstacles", "must be an array of shapes");
        for (size_t i = 0; oa->is_array() && i < oa->size(); ++i) {
            const std::string op = child(p + "/obstacles", i);
            if (rd.isObject((*oa)[i], op)) G.obstacles.push_back(readObstacle(rd, (*oa)[i], op, i));
        }
    }
}

int jointIndex(const std::vector<Joint>& joints, const std::string& name) {
    for (size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

/// An inertia tensor must be symmetric and positive semi-definite (to its rounding).
void checkInertia(Reader& rd, const Mat3& I, const std::string& ptr) {
    const double scale = std::max(1.0, I.cwiseAbs().maxCoeff());
    if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
        rd.error(ptr, "inertia tensor must be symmetric");
    } else {
        const double minEig = Eigen::SelfAdjointEigenSolver<Mat3>(I).eigenvalues().minCoeff();
        if (minEig < -1e-12 * scale)
            rd.error(ptr, "inertia tensor must be positive semi-definite (smallest "
                          "eigenvalue " +
                              numberText(minEig, 10) + ")");
    }
}

void readLimits(Reader& rd, const Json& lim, const std::string& lp, Joint& J) {
    if (!rd.isObject(lim, lp)) return;
    rd.checkKeys(lim, lp, {"lower", "upper"});
    const double inf = std::numeric_limits<double>::infinity();
    J.lower = limitValue(rd, lim, lp, "lower", -inf);
    J.upper = limitValue(rd, lim, lp, "upper", inf);
    if (J.lower >= J.upper)
        rd.error(lp, "lower limit " + numberText(J.lower, 10) + " must be below upper limit " +
                         numberText(J.upper, 10));
}

void readMotor(Reader& rd, const Json& mo, const std::string& mp, TorqueSpeedLimits& motor) {
    if (!rd.isObject(mo, mp)) return;
    rd.checkKeys(mo, mp, {"K1", "K2"});
    if (auto k1 = rd.number(mo, mp, "K1")) {
        motor.K1 = *k1;
        if (*k1 <= 0)
            rd.error(child(mp, "K1"),
                     "stall torque K1 must be > 0 (got " + numberText(*k1, 10) + ")");
        else
            rd.within(child(mp, "K1"), *k1, ranges::kStallTorque);
    }
    if (auto k2 = rd.number(mo, mp, "K2")) {
        motor.K2 = *k2;
        if (*k2 < 0)
            rd.error(child(mp, "K2"),
                     "torque-speed slope K2 must be >= 0 (got " + numberText(*k2, 10) + ")");
        else
            rd.within(child(mp, "K2"), *k2, ranges::kSlope);
    }
}

/// The link body: mass, centre of mass and inertia, in the joint frame (or in a link frame
/// placed in it).
void readBody(Reader& rd, const Json& bo, const std::string& bp, Joint& J) {
    if (!rd.isObject(bo, bp)) return;
    rd.checkKeys(bo, bp, {"name", "mass", "com", "inertia", "frame"});
    J.body.name = rd.string(bo, bp, "name", J.name).value_or(J.name);
    if (auto m = rd.number(bo, bp, "mass")) {
        J.body.mass = *m;
        if (*m <= 0)
            rd.error(child(bp, "mass"), "mass must be > 0 kg (got " + numberText(*m, 10) + ")");
        else
            rd.within(child(bp, "mass"), *m, ranges::kMass);
    }
    Vec3 com = rd.vec3(bo, bp, "com", Vec3::Zero()).value_or(Vec3::Zero());
    Mat3 I = rd.mat3(bo, bp, "inertia", Mat3::Zero(), ranges::kInertia).value_or(Mat3::Zero());
    checkInertia(rd, I, child(bp, "inertia"));
    // Body data may be given in a link frame placed in the joint frame.
    if (const Json* fr = rd.member(bo, bp, "frame", false)) {
        const std::string fp = child(bp, "frame");
        if (rd.isObject(*fr, fp)) {
            rd.checkKeys(*fr, fp, {"origin", "rotation"});
            const Vec3 fo = rd.vec3(*fr, fp, "origin", Vec3::Zero()).value_or(Vec3::Zero());
            const Mat3 fR = rd.rotation(*fr, fp, "rotation").value_or(Mat3::Identity());
            com = fo + fR * com;
            I = fR * I * fR.transpose();
        }
    }
    J.body.com = com;
    J.body.inertia = 0.5 * (I + I.transpose());
}

/// One joint of /joints; its parent's name goes to `parent` (resolved once all are read).
Joint readJoint(Reader& rd, const Json& jj, const std::string& p, const std::vector<Joint>& before,
                std::string& parent) {
    Joint J;
    if (!rd.isObject(jj, p)) return J;
    rd.checkKeys(
        jj, p, {"name", "type", "parent", "origin", "rotation", "axis", "limits", "motor", "body"});
    J.name = rd.string(jj, p, "name").value_or("");
    if (J.name.empty() && jj.contains("name")) rd.error(child(p, "name"), "must not be empty");
    for (size_t k = 0; k < before.size() && !J.name.empty(); ++k)
        if (before[k].name == J.name) { // once, naming the first holder
            rd.error(child(p, "name"), "joint name '" + J.name + "' is used twice (also by " +
                                           child("/joints", k) + ")");
            break;
        }
    if (auto t = rd.string(jj, p, "type")) {
        if (*t == "revolute")
            J.type = JointType::Revolute;
        else if (*t == "prismatic")
            J.type = JointType::Prismatic;
        else
            rd.error(child(p, "type"), "must be \"revolute\" or \"prismatic\", not \"" + *t + "\"");
    }
    if (const Json* pv = rd.member(jj, p, "parent", false); pv && !pv->is_null()) {
        if (pv->is_string())
            parent = pv->get<std::string>();
        else
            rd.error(child(p, "parent"), "must be a joint name or null (the world)");
    }
    J.origin = rd.vec3(jj, p, "origin", Vec3::Zero()).value_or(Vec3::Zero());
    J.rotation = rd.rotation(jj, p, "rotation").value_or(Mat3::Identity());
    if (auto a = rd.vec3(jj, p, "axis", std::nullopt, ranges::kAxis)) {
        if (a->norm() < 1e-12)
            rd.error(child(p, "axis"), "must not be the zero vector");
        else
            J.axis = a->normalized();
    }
    if (const Json* lim = rd.member(jj, p, "limits", false))
        readLimits(rd, *lim, child(p, "limits"), J);
    if (const Json* mo = rd.member(jj, p, "motor", true))
        readMotor(rd, *mo, child(p, "motor"), J.motor);
    if (const Json* bo = rd.member(jj, p, "body", true)) readBody(rd, *bo, child(p, "body"), J);
    return J;
}

/// Each joint's parent by name (empty: the world): no unknown name, no joint its own parent, no
/// cycle.
void resolveParents(Reader& rd, std::vector<Joint>& joints,
                    const std::vector<std::string>& parentNames) {
    const int n = static_cast<int>(joints.size());
    for (int i = 0; i < n; ++i) {
        const std::string& pn = parentNames[static_cast<size_t>(i)];
        if (pn.empty()) continue;
        const int pi = jointIndex(joints, pn);
        const std::string p = child(child("/joints", static_cast<size_t>(i)), "parent");
        if (pi < 0)
            rd.error(p, "no joint named '" + pn + "'");
        else if (pi == i)
            rd.error(p, "a joint cannot be its own parent");
        else
            joints[static_cast<size_t>(i)].parent = pi;
    }
    // Cycle check: every chain of parents must reach the world within n steps.
    for (int i = 0; i < n; ++i) {
        int k = i, steps = 0;
        while (k >= 0 && steps <= n) k = joints[static_cast<size_t>(k)].parent, ++steps;
        if (k >= 0) {
            rd.error(child(child("/joints", static_cast<size_t>(i)), "parent"),
                     "the parents form a cycle");
            break;
        }
    }
}

std::vector<Joint> readJoints(Reader& rd, const Json& doc) {
    std::vector<Joint> joints;
    std::vector<std::string> parentNames;
    const Json* jarr = rd.member(doc, "", "joints", true);
    if (jarr && !jarr->is_array())
        rd.error("/joints", std::string("must be an array, not ") + typeName(*jarr));
    if (jarr && jarr->is_array()) {
        if (jarr->empty()) rd.error("/joints", "must list at least one joint");
        // Too many joints: that one error (every joint-count and joint-name check after it would
        // only repeat it).
        if (jarr->size() > static_cast<size_t>(kMaxJoints)) {
            rd.error("/joints", "has " + std::to_string(jarr->size()) + " joints; at most " +
                                    std::to_string(kMaxJoints) + " are supported");
            throw ScenarioError(rd.errors);
        }
        for (size_t i = 0; i < jarr->size(); ++i) {
            std::string parent;
            joints.push_back(readJoint(rd, (*jarr)[i], child("/joints", i), joints, parent));
            parentNames.push_back(parent);
        }
    }
    resolveParents(rd, joints, parentNames);
    return joints;
}

/// The tool point and the joint it rides on (/tool).
struct ToolSpec {
    int parent = -1;
    Vec3 point = Vec3::Zero();
};
ToolSpec readTool(Reader& rd, const Json& doc, const std::vector<Joint>& joints) {
    ToolSpec tool;
    if (const Json* to = rd.member(doc, "", "tool", true); to && rd.isObject(*to, "/tool")) {
        rd.checkKeys(*to, "/tool", {"joint", "point"});
        if (auto jn = rd.string(*to, "/tool", "joint")) {
            tool.parent = jointIndex(joints, *jn);
            if (tool.parent < 0) rd.error("/tool/joint", "no joint named '" + *jn + "'");
        }
        tool.point = rd.vec3(*to, "/tool", "point").value_or(Vec3::Zero());
    }
    return tool;
}

/// One function of /redundancy (eq. 6): g = offset + sum c_i q_i, and the joint it prescribes.
RedundancyFunction readRedundancyFunction(Reader& rd, const Json& rj, const std::string& p,
                                          const std::vector<Joint>& joints) {
    rd.checkKeys(rj, p, {"name", "offset", "coefficients", "prescribes"});
    RedundancyFunction g;
    g.name = rd.string(rj, p, "name").value_or("");
    g.offset = rd.number(rj, p, "offset", 0.0).value_or(0.0);
    rd.within(child(p, "offset"), g.offset, ranges::kRedundancyValue);
    g.coefficients = VecX::Zero(static_cast<int>(joints.size()));
    if (const Json* co = rd.member(rj, p, "coefficients", true);
        co && rd.isObject(*co, child(p, "coefficients"))) {
        for (auto it = co->begin(); it != co->end(); ++it) {
            const std::string cp = child(child(p, "coefficients"), it.key());
            const int ji = jointIndex(joints, it.key());
            if (ji < 0) {
                rd.error(cp, "no joint named '" + it.key() + "'");
                continue;
            }
            if (auto c = rd.number(it.value(), cp); c && rd.within(cp, *c, ranges::kCoefficient))
                g.coefficients(ji) = *c;
        }
        if (!joints.empty() && g.coefficients.cwiseAbs().maxCoeff() == 0.0)
            rd.error(child(p, "coefficients"), "at least one coefficient must be non-zero");
    }
    if (auto pr = rd.string(rj, p, "prescribes", std::string())) {
        if (!pr->empty()) {
            g.prescribed = jointIndex(joints, *pr);
            if (g.prescribed < 0) {
                rd.error(child(p, "prescribes"), "no joint named '" + *pr + "'");
            } else {
                VecX others = g.coefficients;
                others(g.prescribed) = 0.0;
                if (g.coefficients(g.prescribed) == 0.0)
                    rd.error(child(p, "prescribes"),
                             "the function does not depend on joint '" + *pr + "'");
                else if (others.cwiseAbs().maxCoeff() > 0.0)
                    rd.error(child(p, "prescribes"),
                             "a prescribing function must depend on the prescribed "
                             "joint only");
            }
        }
    }
    return g;
}

std::vector<RedundancyFunction> readRedundancy(Reader& rd, const Json& doc,
                                               const std::vector<Joint>& joints) {
    std::vector<RedundancyFunction> red;
    if (const Json* ra = rd.member(doc, "", "redundancy", false)) {
        if (!ra->is_array())
            rd.error("/redundancy", "must be an array of redundancy functions");
        else
            for (size_t k = 0; k < ra->size(); ++k) {
                const std::string p = child("/redundancy", k);
                if (rd.isObject((*ra)[k], p))
                    red.push_back(readRedundancyFunction(rd, (*ra)[k], p, joints));
            }
    }
    const size_t n = joints.size();
    if (n > 0 && 3 + red.size() != n)
        rd.error("/redundancy",
                 "the robot has " + std::to_string(n) + " joints but the tool point and " +
                     std::to_string(red.size()) + " redundancy function(s) fix " +
                     std::to_string(3 + red.size()) + " coordinates: J_a (eq. 5) must be square");

    return red;
}

/// /task's duration T and interval count m, and the time law.
void readTiming(Reader& rd, const Json& tj, const std::string& p, Task& T) {
    if (auto d = rd.number(tj, p, "duration")) {
        T.duration = *d;
        if (*d <= 0)
            rd.error("/task/duration", "duration T must be > 0 s (got " + numberText(*d, 10) + ")");
        else if (*d < 1e-2) // h = T/m would reach the rounding of the states (1e-300: nan)
            rd.error("/task/duration",
                     "duration T of " + numberText(*d, 10) + " s is below the supported 0.01 s");
        else if (*d > 1e4)
            rd.error("/task/duration",
                     "duration T of " + numberText(*d, 10) + " s is beyond the supported 10000 s");
    }
    if (auto m = rd.integer(tj, p, "points")) {
        T.points = *m;
        if (*m < 2)
            rd.error("/task/points", "needs at least 2 intervals (got " + std::to_string(*m) + ")");
        else if (*m > kMaxPoints)
            rd.error("/task/points", std::to_string(*m) +
                                         " intervals is beyond the supported maximum of " +
                                         std::to_string(kMaxPoints));
    }
    rd.choice(tj, p, "time_law", T.timeLaw,
              {{"cubic", TimeLaw::Cubic}, {"quintic", TimeLaw::Quintic}});
}

/// The start and end value of each redundancy function (/task/redundancy).
void readTaskRedundancy(Reader& rd, const Json& tj, const std::string& p,
                        const std::vector<RedundancyFunction>& red, Task& T) {
    T.redundancyStart.assign(red.size(), 0.0);
    T.redundancyEnd.assign(red.size(), 0.0);
    const Json* rj = rd.member(tj, p, "redundancy", !red.empty());
    if (rj && rd.isObject(*rj, "/task/redundancy")) {
        std::vector<std::string> names;
        for (const auto& g : red) names.push_back(g.name);
        rd.knownKeys("/task/redundancy", std::move(names));
        for (auto it = rj->begin(); it != rj->end(); ++it) {
            bool found = false;
            for (const auto& g : red) found = found || g.name == it.key();
            if (!found)
                rd.warn(child("/task/redundancy", it.key()),
                        "no redundancy function of that name, ignored");
        }
        for (size_t k = 0; k < red.size(); ++k) {
            const std::string rp = child("/task/redundancy", red[k].name);
            const Json* e = rd.member(*rj, "/task/redundancy", red[k].name.c_str(), true);
            if (!e || !rd.isObject(*e, rp)) continue;
            rd.checkKeys(*e, rp, {"start", "end"});
            T.redundancyStart[k] = rd.number(*e, rp, "start").value_or(0.0);
            T.redundancyEnd[k] = rd.number(*e, rp, "end").value_or(0.0);
            rd.within(child(rp, "start"), T.redundancyStart[k], ranges::kRedundancyValue);
            rd.within(child(rp, "end"), T.redundancyEnd[k], ranges::kRedundancyValue);
        }
    }
}

/// The IK branch (/task/branch): a seed per joint and the sign of det(J_a).
void readBranch(Reader& rd, const Json& bj, const std::vector<Joint>& joints, Task& T) {
    const std::string p = "/task/branch";
    if (!rd.isObject(bj, p)) return;
    rd.checkKeys(bj, p, {"seed", "det_sign"});
    if (const Json* sj = rd.member(bj, p, "seed", false); sj && rd.isObject(*sj, p + "/seed")) {
        for (auto it = sj->begin(); it != sj->end(); ++it) {
            const std::string sp = child(p + "/seed", it.key());
            const int ji = jointIndex(joints, it.key());
            if (ji < 0)
                rd.error(sp, "no joint named '" + it.key() + "'");
            else if (auto v = rd.number(it.value(), sp);
                     v && rd.within(sp, *v, ranges::kJointValue))
                T.ikSeed(ji) = *v;
        }
    }
    if (auto ds = rd.integer(bj, p, "det_sign", 0)) {
        T.detSign = *ds;
        if (*ds < -1 || *ds > 1) rd.error(p + "/det_sign", "must be -1, 0 or +1");
    }
}

/// A tolerance or weight of /task/end_tolerance: >= 0 and in its range.
double endToleranceValue(Reader& rd, const Json& ej, const char* key, double fallback,
                         const char* what, const Range& range) {
    const std::string ep = "/task/end_tolerance";
    const double v = rd.number(ej, ep, key, fallback).value_or(fallback);
    if (v < 0)
        rd.error(child(ep, key), std::string(what) + " must be >= 0");
    else
        rd.within(child(ep, key), v, range);
    return v;
}

/// The end-state tolerances (eqs. 32-33) and the end error's weight W.
void readEndTolerance(Reader& rd, const Json& ej, Task& T) {
    if (!rd.isObject(ej, "/task/end_tolerance")) return;
    rd.checkKeys(ej, "/task/end_tolerance", {"position", "velocity", "weight"});
    T.endTolerancePosition =
        endToleranceValue(rd, ej, "position", 0.0, "tolerance", ranges::kEndTolerance);
    T.endToleranceVelocity =
        endToleranceValue(rd, ej, "velocity", 0.0, "tolerance", ranges::kEndTolerance);
    T.endErrorWeight = endToleranceValue(rd, ej, "weight", 10.0, "weight W", ranges::kEndWeight);
}

/// The bound on m_L and the torque reserve (the share of K1 held back for feedback).
void readLoadBounds(Reader& rd, const Json& tj, const std::string& p, Task& T) {
    T.limitPrescribedTorque = rd.boolean(tj, p, "limit_prescribed_torque", false).value_or(false);
    T.maxLoad = rd.number(tj, p, "max_load", 1000.0).value_or(1000.0);
    if (T.maxLoad <= 0)
        rd.error("/task/max_load", "upper bound on m_L must be > 0 kg");
    else
        rd.within("/task/max_load", T.maxLoad, ranges::kMaxLoad);
    if (auto r = rd.number(tj, p, "torque_reserve", T.torqueReserve)) {
        if (!(*r >= 0 && *r < 0.5))
            rd.error("/task/torque_reserve",
                     "the share of K1 held back for feedback must be in [0, 0.5) (got " +
                         numberText(*r, 10) + ")");
        else
            T.torqueReserve = *r;
    }
}

/// /task: the straight line from start to goal in T with m intervals, the redundancy profile,
/// the IK branch, the end tolerances and the load's bounds.
void readTask(Reader& rd, const Json& doc, const std::vector<Joint>& joints,
              const std::vector<RedundancyFunction>& red, Task& T) {
    const Json* tj = rd.member(doc, "", "task", true);
    const std::string p = "/task";
    if (!tj || !rd.isObject(*tj, p)) return;
    rd.checkKeys(*tj, p,
                 {"start", "goal", "duration", "points", "time_law", "redundancy", "branch",
                  "end_tolerance", "limit_prescribed_torque", "max_load", "torque_reserve"});
    T.start = rd.vec3(*tj, p, "start").value_or(Vec3::Zero());
    T.goal = rd.vec3(*tj, p, "goal").value_or(Vec3::Zero());
    readTiming(rd, *tj, p, T);
    readTaskRedundancy(rd, *tj, p, red, T);
    T.ikSeed = VecX::Zero(static_cast<int>(joints.size()));
    if (const Json* bj = rd.member(*tj, p, "branch", false)) readBranch(rd, *bj, joints, T);
    if (const Json* ej = rd.member(*tj, p, "end_tolerance", false)) readEndTolerance(rd, *ej, T);
    readLoadBounds(rd, *tj, p, T);
}

/// /solver's choices: the LP form and method, and the transcription that goes with them.
void readSolverChoices(Reader& rd, const Json& sj, const std::string& p, SolverSettings& S) {
    rd.choice(sj, p, "lp", S.lp, {{"sparse", LpForm::Sparse}, {"condensed", LpForm::Condensed}});
    rd.choice(sj, p, "lp_method", S.lpMethod,
              {{"interior-point", LpAlgorithm::InteriorPoint},
               {"simplex", LpAlgorithm::Simplex},
               {"clp", LpAlgorithm::Clp}});
    // Defaults that follow the LP: the paper's condensed form is written for euler, and the
    // simplex slows badly on the torque-rate term.
    const bool simplexLps = S.lp == LpForm::Condensed || S.lpMethod == LpAlgorithm::Simplex;
    if (S.lp == LpForm::Condensed) S.transcription = Transcription::Euler;
    if (simplexLps) S.torqueRateWeight = 0.0;
    if (sj.contains("transcription")) {
        rd.choice(sj, p, "transcription", S.transcription,
                  {{"trapezoidal", Transcription::Trapezoidal}, {"euler", Transcription::Euler}});
        if (S.lp == LpForm::Condensed && S.transcription != Transcription::Euler)
            rd.error("/solver/transcription",
                     "the condensed LP form (the paper's eq. 45) is written for \"euler\"; "
                     "use \"euler\" or the \"sparse\" form");
    }
}

/// /solver: the method's tunables (docs/scene-format.md), each in its range.
void readSolver(Reader& rd, const Json& doc, SolverSettings& S) {
    const Json* sj = rd.member(doc, "", "solver", false);
    const std::string p = "/solver";
    if (!sj || !rd.isObject(*sj, p)) return;
    rd.checkKeys(*sj, p,
                 {"lp", "lp_method", "max_iterations", "initial_radius", "accept_defect",
                  "target_defect", "stop_defect", "stop_load_change", "polish_defect",
                  "elastic_weight", "singularity_threshold", "torque_rate_weight", "lp_time_limit",
                  "transcription"});
    readSolverChoices(rd, *sj, p, S);
    if (auto it = rd.integer(*sj, p, "max_iterations", S.maxIterations)) {
        S.maxIterations = *it;
        if (*it < 1 || *it > 100000)
            rd.error("/solver/max_iterations", "must be between 1 and 100000");
    }
    auto positive = [&](const char* key, double& target, const Range& range) {
        if (auto v = rd.number(*sj, p, key, target)) {
            if (*v <= 0)
                rd.error(child(p, key), "must be > 0 (got " + numberText(*v, 10) + ")");
            else if (rd.within(child(p, key), *v, range))
                target = *v;
        }
    };
    positive("initial_radius", S.initialRadius, ranges::kTrustRadius);
    positive("accept_defect", S.acceptDefect, ranges::kDefect);
    positive("target_defect", S.targetDefect, ranges::kDefect);
    positive("stop_defect", S.stopDefect, ranges::kDefect);
    positive("stop_load_change", S.stopLoadChange, ranges::kLoadChange);
    positive("polish_defect", S.polishDefect, ranges::kDefect);
    positive("elastic_weight", S.elasticWeight, ranges::kElasticWeight);
    positive("singularity_threshold", S.singularityThreshold, ranges::kSingularity);
    positive("lp_time_limit", S.lpTimeLimit, ranges::kLpTimeLimit);
    if (auto v = rd.number(*sj, p, "torque_rate_weight", S.torqueRateWeight)) {
        if (*v < 0)
            rd.error("/solver/torque_rate_weight", "must be >= 0 (got " + numberText(*v, 10) + ")");
        else if (rd.within("/solver/torque_rate_weight", *v, ranges::kRateWeight))
            S.torqueRateWeight = *v;
    }
}

/// The top level: the format version, the name and description, gravity.
void readHeader(Reader& rd, const Json& doc, Scenario& sc, Vec3& gravity) {
    rd.checkKeys(doc, "",
                 {"format_version", "name", "description", "gravity", "joints", "tool",
                  "redundancy", "task", "solver", "checks", "geometry"});
    if (auto v = rd.integer(doc, "", "format_version")) {
        if (*v != kSceneFormatVersion)
            rd.error("/format_version", "version " + std::to_string(*v) +
                                            " is not supported (this MaxLoad reads version " +
                                            std::to_string(kSceneFormatVersion) + ")");
    }
    sc.name = rd.string(doc, "", "name", std::string("unnamed scene")).value_or("");
    sc.description = rd.string(doc, "", "description", std::string()).value_or("");
    gravity = rd.vec3(doc, "", "gravity", Vec3(0, 0, -9.81), ranges::kGravity)
                  .value_or(Vec3(0, 0, -9.81));
}
} // namespace

// Every section is read before the first error is thrown, so that a file with several
// mistakes lists them all (ScenarioError).
LoadedScenario scenarioFromJson(const Json& doc) {
    Reader rd;
    LoadedScenario out;
    Scenario& sc = out.scenario;
    if (!rd.isObject(doc, "")) throw ScenarioError(rd.errors);
    Vec3 gravity;
    readHeader(rd, doc, sc, gravity);
    std::vector<Joint> joints = readJoints(rd, doc);
    const ToolSpec tool = readTool(rd, doc, joints);
    std::vector<RedundancyFunction> red = readRedundancy(rd, doc, joints);
    readTask(rd, doc, joints, red, sc.task);
    readSolver(rd, doc, sc.solver);
    readChecks(rd, doc, sc.tracking);
    if (sc.solver.lp == LpForm::Condensed && sc.task.points > kMaxCondensedPoints)
        rd.error("/solver/lp",
                 "the condensed form's rows are dense (O(m^2) non-zeros): it is limited to m <= " +
                     std::to_string(kMaxCondensedPoints) + " intervals (got " +
                     std::to_string(sc.task.points) + "); use \"sparse\"");
    if (!rd.errors.empty()) throw ScenarioError(rd.errors);
    sc.model = RobotModel(std::move(joints), tool.parent, tool.point, gravity, std::move(red));
    if (const Json* gj = rd.member(doc, "", "geometry", false); gj && rd.isObject(*gj, "/geometry"))
        readGeometry(rd, *gj, sc);
    if (!rd.errors.empty()) throw ScenarioError(rd.errors);
    out.warnings = std::move(rd.warnings);
    return out;
}

LoadedScenario loadScenarioFile(const std::string& path) {
    return scenarioFromJson(readSceneFile(path));
}

} // namespace maxload
