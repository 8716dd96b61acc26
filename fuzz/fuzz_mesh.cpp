// libFuzzer target: any bytes as a URDF's collision mesh (the first byte picks the format the
// file's extension would name: STL, COLLADA, OBJ, OFF or PLY; the rest are the file), read as
// MaxLoad reads one: in a child process (meshHullApart), since assimp itself crashes on some
// (fuzz/regressions/fuzz_mesh/). The reader must answer with a hull or a MeshError; any other
// exception, a crash, a leak or undefined behaviour is a finding. A hull it gives is a body: 4
// to kMaxHullPoints finite corners.

#include "geometry/ConvexHull.h"
#include "model/Scenario.h"
#include "urdf/MeshFile.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {
/// The same bytes as points for the hull in this process (the reader's coverage stays in its
/// child): finite coordinates within a kilometre, as meshHullOfBytes hands them on. Its corners
/// must be points it was given, its volume finite.
void hullOfBytes(const uint8_t* data, size_t size) {
    using namespace maxload;
    HullPoints points;
    for (size_t at = 0; at + 24 <= size && points.size() < 4096; at += 24) {
        double v[3];
        std::memcpy(v, data + at, 24);
        bool finite = true;
        for (double& x : v) finite = finite && std::isfinite(x) && std::fabs(x) < 1e3;
        if (finite) points.emplace_back(v[0], v[1], v[2]);
    }
    const HullFaces h = convexHull(points);
    for (const auto& c : h.vertices)
        if (std::find(points.begin(), points.end(), c) == points.end()) std::abort();
    for (const auto& t : h.triangles)
        for (int k : t)
            if (k < 0 || size_t(k) >= h.vertices.size()) std::abort();
    if (!std::isfinite(convexHullVolume(h))) std::abort();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace maxload;
    if (size < 1) return 0;
    static const char* const formats[] = {"stl", "dae", "obj", "off", "ply"};
    const std::string format = formats[data[0] % 5];
    const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        const HullPoints hull = meshHullApart(bytes, format, Vec3(1, 2, 0.5), "fuzz", 10.0);
        if (hull.size() < kMinHullPoints || hull.size() > kMaxHullPoints) std::abort();
        for (const auto& p : hull)
            if (!p.allFinite()) std::abort();
    } catch (const MeshError&) {
    }
    hullOfBytes(data + 1, size - 1);
    return 0;
}
