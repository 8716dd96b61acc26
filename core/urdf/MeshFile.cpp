#include "urdf/MeshFile.h"

#include "geometry/ConvexHull.h"
#include "io/InputFile.h"
#include "model/Scenario.h"
#include "support/Format.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cstdlib>
#include <filesystem>
#include <system_error>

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
    if (read.text.empty()) throw MeshError(label + ": the file is empty");
    Assimp::Importer importer;
    // ROS reads a COLLADA file's vertices in its own axes (rviz does the same): its up_axis
    // would turn a Z_UP mesh over
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
    const std::string hint = fs::path(path).extension().string();
    const aiScene* scene = importer.ReadFileFromMemory(read.text.data(), read.text.size(),
                                                       aiProcess_ValidateDataStructure,
                                                       hint.size() > 1 ? hint.c_str() + 1 : "");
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
