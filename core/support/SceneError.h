#pragma once
// Errors in a scenario, each naming the field it concerns by JSON pointer (RFC 6901).

#include <stdexcept>
#include <string>
#include <vector>

namespace maxload {

struct SceneIssue {
    std::string pointer; ///< e.g. "/joints/1/motor/K1"; "" for the whole document
    std::string message; ///< what is wrong, in plain words
    /// "POINTER: message"; the whole document is written "the scene" (docs/scene-format.md)
    std::string text() const {
        return (pointer.empty() ? std::string("the scene") : pointer) + ": " + message;
    }
};

/// Thrown for a scenario that cannot be used; carries every error found, not only the first.
class ScenarioError : public std::runtime_error {
public:
    explicit ScenarioError(std::vector<SceneIssue> issues)
        : std::runtime_error(join(issues)), issues_(std::move(issues)) {}
    ScenarioError(std::string pointer, std::string message)
        : ScenarioError(std::vector<SceneIssue>{{std::move(pointer), std::move(message)}}) {}
    const std::vector<SceneIssue>& issues() const { return issues_; }

private:
    static std::string join(const std::vector<SceneIssue>& issues) {
        std::string s;
        for (const auto& i : issues) {
            if (!s.empty()) s += '\n';
            s += i.text();
        }
        return s;
    }
    std::vector<SceneIssue> issues_;
};

} // namespace maxload
