#pragma once
// A URDF's collision meshes: where a <mesh filename> is on this machine, and the convex hull
// of the mesh's vertices, read by assimp (STL, OBJ, COLLADA and the other formats it knows).
// The hull is what the clearance rows need of a mesh: GJK sees a convex body only, and a
// link's collision mesh is nearly always drawn convex, or close to it, for that reason.
// (docs/urdf.md)

#include "model/RobotModel.h"
#include "model/Shape.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace maxload {

class MeshError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct MeshLocation {
    std::string path;               ///< the file found ("": none)
    std::vector<std::string> tried; ///< where it was looked for, in order
};

/// Where the file a URDF's <mesh filename> names is, as ROS resolves it:
///  - package://NAME/REST: REST in the package folder NAME, looked for in every folder of
///    ROS_PACKAGE_PATH (FOLDER/NAME, or FOLDER itself when it is named NAME), in every prefix
///    of AMENT_PREFIX_PATH (PREFIX/share/NAME), then beside the URDF and in every folder above
///    it (a package checked out next to the robot's description);
///  - file://PATH and absolute paths as they are; relative paths from the URDF's folder.
MeshLocation findMeshFile(const std::string& filename, const std::string& urdfDirectory);

constexpr size_t kMaxMeshBytes = size_t(64) << 20;
constexpr size_t kMaxMeshVertices = size_t(4) << 20;

/// The corners of the convex hull of a mesh file's vertices (every mesh in it, placed by its
/// nodes' transforms), each scaled by `scale` per axis of the mesh's frame, m. Throws
/// MeshError: a file that is missing, too large or unreadable, that assimp does not read as a
/// mesh, with no vertices or too many, a coordinate that is not finite, or a hull with no
/// volume or more than kMaxHullPoints corners.
HullPoints meshHull(const std::string& path, const Vec3& scale);
/// The same of a file's bytes, read as `format` (its extension: "stl", "dae", "obj", ...; assimp
/// also looks at the bytes), in this process; `label` names it in the errors.
HullPoints meshHullOfBytes(const std::string& bytes, const std::string& format, const Vec3& scale,
                           const std::string& label);
/// meshHullOfBytes in a child process (fork), which meshHull uses: assimp's readers can crash
/// on a malformed file (5.2.5's COLLADA reader reads through a null pointer on a broken
/// <asset>, found by fuzz/fuzz_mesh.cpp), and loop or take long on others. A crash, or more
/// than `seconds`, is a MeshError here, not the end of the program.
HullPoints meshHullApart(const std::string& bytes, const std::string& format, const Vec3& scale,
                         const std::string& label, double seconds = 60.0);

} // namespace maxload
