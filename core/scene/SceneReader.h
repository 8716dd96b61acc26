#pragma once
// What every section reader of the scene loader shares (internal to scene/): the Reader that
// collects errors and warnings by JSON pointer, checks keys and types and reads numbers,
// vectors and expressions; the ranges of plausible values; the helpers that name keys and
// elements for the messages.

#include "scene/SceneLoader.h"

#include "scene/Expression.h"
#include "support/Format.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace maxload::scene {

inline std::string escapeToken(const std::string& key) {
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
inline std::string child(const std::string& ptr, const std::string& key) {
    return ptr + "/" + escapeToken(key);
}
inline std::string child(const std::string& ptr, size_t index) {
    return ptr + "/" + std::to_string(index);
}

inline const char* typeName(const Json& v) {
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
inline size_t keyDistance(const std::string& a, const std::string& b) {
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
inline int nearMiss(const std::string& typed, const std::string& meant) {
    const size_t longer = std::max(typed.size(), meant.size());
    if (longer - std::min(typed.size(), meant.size()) > 2) return -1; // (and a huge key is cheap)
    const size_t d = keyDistance(typed, meant);
    return d <= std::min<size_t>(2, meant.size() / 3) ? static_cast<int>(d) : -1;
}

/// At most this many keys or names are listed in a message (a stranger's file may have millions).
constexpr size_t kMaxListed = 24;

/// The object's keys as a message lists them: "start, goal, duration".
inline std::string keyList(const Json& obj) {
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
inline std::string elementList(const Json& arr, const std::string& key) {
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
            if (!d) // (appended, not "\"" + text: GCC 12's -Wrestrict false positive, bug 105651)
                error(ptr, std::string(1, '"').append(v.get<std::string>()) +
                               "\" is not a number or expression (" + why + ")");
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

inline double limitValue(Reader& rd, const Json& lim, const std::string& ptr, const char* key,
                         double inf) {
    const Json* v = rd.member(lim, ptr, key, false);
    if (!v || v->is_null()) return inf;
    auto d = rd.number(*v, child(ptr, key));
    // a joint without a limit says null; 1e300 is not a limit
    return d && rd.within(child(ptr, key), *d, ranges::kJointValue) ? *d : inf;
}

/// The index of the joint named `name` in `joints`, -1 if none.
inline int jointIndex(const std::vector<Joint>& joints, const std::string& name) {
    for (size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

} // namespace maxload::scene
