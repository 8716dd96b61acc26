#include "urdf/MeshFile.h"

#include "geometry/ConvexHull.h"
#include "io/InputFile.h"
#include "model/Scenario.h"
#include "support/Format.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <poll.h>
#include <sys/wait.h>
#include <system_error>
#include <unistd.h>

namespace maxload {

namespace fs = std::filesystem;

namespace {
bool startsWith(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

std::vector<std::string> pathList(const char* variable) {
    std::vector<std::string> out;
    const char* v = std::getenv(variable);
    if (!v) return out;
    std::string s(v);
    for (size_t at = 0; at <= s.size();) {
        const size_t colon = std::min(s.find(':', at), s.size());
        if (colon > at) out.push_back(s.substr(at, colon - at));
        at = colon + 1;
    }
    return out;
}

bool isFile(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

/// The package folders NAME may be in, in ROS's order, then the URDF's folder and those above.
std::vector<fs::path> packageCandidates(const std::string& name, const std::string& urdfDirectory) {
    std::vector<fs::path> folders;
    for (const auto& d : pathList("ROS_PACKAGE_PATH")) {
        const fs::path p(d);
        folders.push_back(p / name);
        if (p.filename() == name) folders.push_back(p);
    }
    for (const auto& prefix : pathList("AMENT_PREFIX_PATH"))
        folders.push_back(fs::path(prefix) / "share" / name);
    std::error_code ec;
    fs::path at = fs::absolute(urdfDirectory.empty() ? fs::path(".") : fs::path(urdfDirectory), ec)
                      .lexically_normal();
    for (int up = 0; !ec && up < 64; ++up) { // (64: deeper than any real tree; no endless walk)
        folders.push_back(at / name);
        if (at.filename() == name) folders.push_back(at);
        if (!at.has_parent_path() || at.parent_path() == at) break;
        at = at.parent_path();
    }
    return folders;
}
} // namespace

MeshLocation findMeshFile(const std::string& filename, const std::string& urdfDirectory) {
    MeshLocation out;
    auto tryPath = [&](const fs::path& p) {
        out.tried.push_back(p.lexically_normal().string());
        if (isFile(p)) out.path = out.tried.back();
        return !out.path.empty();
    };
    const std::string package = "package://", file = "file://";
    if (startsWith(filename, package)) {
        const std::string rest = filename.substr(package.size());
        const size_t slash = rest.find('/');
        if (slash == std::string::npos || slash == 0) return out; // no package name or no file
        const std::string name = rest.substr(0, slash), inside = rest.substr(slash + 1);
        for (const auto& folder : packageCandidates(name, urdfDirectory))
            if (tryPath(folder / inside)) break;
    } else if (startsWith(filename, file)) {
        tryPath(filename.substr(file.size()));
    } else if (!filename.empty()) {
        const fs::path p(filename);
        tryPath(p.is_absolute() || urdfDirectory.empty() ? p : fs::path(urdfDirectory) / p);
    }
    return out;
}

namespace {
/// The scene's vertices, every mesh placed by its nodes' transforms (a COLLADA file's unit
/// among them), scaled per axis.
HullPoints sceneVertices(const aiScene& scene, const Vec3& scale, const std::string& label) {
    HullPoints points;
    struct Item {
        const aiNode* node;
        aiMatrix4x4 toFile;
    };
    std::vector<Item> stack{{scene.mRootNode, scene.mRootNode->mTransformation}};
    size_t visited = 0;
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        if (++visited > 100000) throw MeshError(label + ": more than 100000 nodes");
        for (unsigned k = 0; k < it.node->mNumMeshes; ++k) {
            const unsigned m = it.node->mMeshes[k];
            if (m >= scene.mNumMeshes || !scene.mMeshes[m]) continue;
            const aiMesh& mesh = *scene.mMeshes[m];
            if (points.size() + mesh.mNumVertices > kMaxMeshVertices)
                throw MeshError(label + ": more than " + std::to_string(kMaxMeshVertices) +
                                " vertices");
            for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
                const aiVector3D p = it.toFile * mesh.mVertices[v];
                points.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
                if (!points.back().allFinite()) throw MeshError(label + ": a vertex is not finite");
            }
        }
        for (unsigned c = 0; c < it.node->mNumChildren; ++c)
            if (it.node->mChildren[c])
                stack.push_back(
                    {it.node->mChildren[c], it.toFile * it.node->mChildren[c]->mTransformation});
    }
    return points;
}
} // namespace

HullPoints meshHull(const std::string& path, const Vec3& scale) {
    const std::string label = "mesh '" + path + "'";
    const BoundedRead read = readBoundedFile(path, kMaxMeshBytes);
    switch (read.problem) {
    case BoundedRead::Problem::None:
        break;
    case BoundedRead::Problem::Missing:
        throw MeshError(label + ": no such file");
    case BoundedRead::Problem::Directory:
    case BoundedRead::Problem::NotRegular:
        throw MeshError(label + ": not a regular file");
    case BoundedRead::Problem::TooLarge:
        throw MeshError(label + ": larger than " + std::to_string(kMaxMeshBytes >> 20) + " MiB");
    case BoundedRead::Problem::Unreadable:
        throw MeshError(label + ": cannot be read");
    }
    const std::string extension = fs::path(path).extension().string();
    return meshHullApart(read.text, extension.empty() ? "" : extension.substr(1), scale, label);
}

namespace {
/// Write all of `n` bytes to a pipe (the child's side of meshHullApart).
bool writeAll(int fd, const void* data, size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
        const ssize_t k = ::write(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return false;
        p += k, n -= size_t(k);
    }
    return true;
}

/// The child of meshHullApart: the hull, or the error, down the pipe; then _exit (no atexit
/// handlers, no destructors of the parent's objects).
[[noreturn]] void readInChild(int fd, const std::string& bytes, const std::string& format,
                              const Vec3& scale, const std::string& label) {
    char status = 0;
    std::string message;
    HullPoints hull;
    try {
        hull = meshHullOfBytes(bytes, format, scale, label);
    } catch (const MeshError& e) {
        status = 1, message = e.what();
    } catch (const std::exception& e) {
        status = 1, message = label + ": " + e.what();
    }
    bool ok = writeAll(fd, &status, 1);
    if (status == 0) {
        const uint32_t count = uint32_t(hull.size());
        ok = ok && writeAll(fd, &count, sizeof count) &&
             writeAll(fd, hull.data(), hull.size() * sizeof(Vec3));
    } else {
        ok = ok && writeAll(fd, message.data(), std::min<size_t>(message.size(), 4096));
    }
    ::_exit(ok ? 0 : 1);
}

/// All the child writes, until it closes the pipe or the deadline passes (then false).
bool readUntilClosed(int fd, std::string& out, std::chrono::steady_clock::time_point deadline) {
    char buffer[65536];
    const size_t most = kMaxHullPoints * sizeof(Vec3) + 4096 + 8;
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) return false;
        pollfd p{fd, POLLIN, 0};
        const int r = ::poll(&p, 1, int(std::min<long long>(left.count(), 1000)));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) return false;
        if (r == 0) continue;
        const ssize_t k = ::read(fd, buffer, sizeof buffer);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return true; // closed (or broken: the status says what came)
        out.append(buffer, size_t(k));
        if (out.size() > most) return true; // (more than a hull: the parse below refuses it)
    }
}
} // namespace

HullPoints meshHullApart(const std::string& bytes, const std::string& format, const Vec3& scale,
                         const std::string& label, double seconds) {
    int fds[2];
    if (::pipe(fds) != 0)
        throw MeshError(label + ": no pipe for the mesh reader (" + std::strerror(errno) + ")");
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]), ::close(fds[1]);
        throw MeshError(label + ": no process for the mesh reader (" + std::strerror(errno) + ")");
    }
    if (pid == 0) {
        ::close(fds[0]);
        readInChild(fds[1], bytes, format, scale, label);
    }
    ::close(fds[1]);
    std::string got;
    const bool inTime =
        readUntilClosed(fds[0], got,
                        std::chrono::steady_clock::now() +
                            std::chrono::milliseconds(static_cast<long long>(1000 * seconds)));
    ::close(fds[0]);
    if (!inTime) ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!inTime)
        throw MeshError(label + ": the mesh reader took more than " + numberText(seconds, 3) +
                        " s on it (stopped)");
    if (WIFSIGNALED(status))
        throw MeshError(label + ": the mesh reader (assimp) crashed on it (signal " +
                        std::to_string(WTERMSIG(status)) + ": " + strsignal(WTERMSIG(status)) +
                        ")");
    if (got.empty() || (got[0] != 0 && got[0] != 1) || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0)
        throw MeshError(label + ": the mesh reader (assimp) stopped on it (exit status " +
                        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
    if (got[0] == 1) throw MeshError(got.substr(1));
    uint32_t count = 0;
    if (got.size() < 1 + sizeof count) throw MeshError(label + ": the mesh reader's answer is cut");
    std::memcpy(&count, got.data() + 1, sizeof count);
    if (count > kMaxHullPoints || got.size() != 1 + sizeof count + count * sizeof(Vec3))
        throw MeshError(label + ": the mesh reader's answer is cut");
    HullPoints hull(count);
    std::memcpy(static_cast<void*>(hull.data()), got.data() + 1 + sizeof count,
                count * sizeof(Vec3));
    return hull;
}

HullPoints meshHullOfBytes(const std::string& bytes, const std::string& format, const Vec3& scale,
                           const std::string& label) {
    if (bytes.empty()) throw MeshError(label + ": the file is empty");
    Assimp::Importer importer;
    // ROS reads a COLLADA file's vertices in its own axes (rviz does the same): its up_axis
    // would turn a Z_UP mesh over
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    const aiScene* scene = importer.ReadFileFromMemory(
        bytes.data(), bytes.size(), aiProcess_ValidateDataStructure, format.c_str());
    if (!scene || !scene->mRootNode)
        throw MeshError(label + ": not a mesh assimp reads (" + importer.GetErrorString() + ")");
    const HullPoints points = sceneVertices(*scene, scale, label);
    if (points.size() < kMinHullPoints) throw MeshError(label + ": fewer than 4 vertices");
    const HullFaces hull = convexHull(points);
    if (hull.vertices.size() < kMinHullPoints || !(convexHullVolume(hull) > 0))
        throw MeshError(label + ": its vertices span no volume (scale " + numberText(scale.x(), 6) +
                        " " + numberText(scale.y(), 6) + " " + numberText(scale.z(), 6) + ")");
    if (hull.vertices.size() > kMaxHullPoints)
        throw MeshError(label + ": its convex hull has " + std::to_string(hull.vertices.size()) +
                        " corners, more than " + std::to_string(kMaxHullPoints));
    return hull.vertices;
}

} // namespace maxload
