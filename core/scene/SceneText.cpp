// Scene text: JSON parsed with a nesting limit, scene files read by size.

#include "scene/SceneReader.h"

#include "io/InputFile.h"

namespace maxload {

using namespace scene;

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
    using P = BoundedRead::Problem;
    const BoundedRead r = readBoundedFile(path, kMaxSceneBytes);
    switch (r.problem) {
    case P::None:
        break;
    case P::Missing:
        throw ScenarioError("", "cannot open scene file '" + path + "': no such file");
    case P::Directory:
        throw ScenarioError("", "'" + path + "' is a directory, not a scene file");
    case P::NotRegular:
        throw ScenarioError("", "'" + path +
                                    "' is not a regular file (a FIFO, a socket or a device): "
                                    "a scene must be a JSON file");
    case P::TooLarge:
        throw ScenarioError("", "scene file '" + path + "' is larger than " +
                                    std::to_string(kMaxSceneBytes >> 20) + " MiB");
    case P::Unreadable:
        throw ScenarioError("", "cannot open scene file '" + path + "'");
    }
    return parseSceneText(r.text);
}

} // namespace maxload
