// The "stability" section: the tip-over constraint's support polygon and margin
// (docs/scene-format.md). Read after the model, whose base says what the polygon rides on.

#include "scene/SceneSections.h"

namespace maxload::scene {

namespace {
/// /stability/polygon: three or more [x, y] vertices in the base frame, m; their convex hull
/// must have an area.
std::vector<Eigen::Vector2d> readPolygon(Reader& rd, const Json& pj, const std::string& pp) {
    std::vector<Eigen::Vector2d> out;
    if (!pj.is_array() || pj.size() < 3) {
        rd.error(pp, "must be three or more [x, y] vertices in the base frame (m)");
        return out;
    }
    const auto points = readPlanarPoints(rd, pj, pp, "the base frame");
    if (!points) return out;
    out = *points;
    out = convexHull(out);
    const double area = polygonArea(out);
    if (!(area > 1e-6)) {
        rd.error(pp, "its vertices span no polygon (area " + numberText(area, 4) +
                         " m^2: they lie on one line)");
        return {};
    }
    return out;
}
} // namespace

void readStability(Reader& rd, const Json& doc, Scenario& sc) {
    const Json* sj = rd.member(doc, "", "stability", false);
    const std::string p = "/stability";
    if (!sj || !rd.isObject(*sj, p)) return;
    rd.checkKeys(*sj, p, {"enabled", "margin", "polygon", "floor_height"});
    StabilitySettings& s = sc.stability;
    s.enabled = rd.boolean(*sj, p, "enabled", true).value_or(false);
    if (const auto m = rd.number(*sj, p, "margin", 0.0)) {
        if (*m < 0)
            rd.error(child(p, "margin"), "must be >= 0 m (got " + numberText(*m, 10) + ")");
        else if (rd.within(child(p, "margin"), *m, ranges::kSize))
            s.margin = *m;
    }
    s.floorHeight = rd.number(*sj, p, "floor_height", 0.0).value_or(0.0);
    rd.within(child(p, "floor_height"), s.floorHeight, ranges::kFloor);
    const bool wheeled = sc.model.base().kind == BaseKind::DifferentialDrive;
    if (const Json* pj = rd.member(*sj, p, "polygon", !wheeled))
        s.polygon = readPolygon(rd, *pj, child(p, "polygon"));
}

} // namespace maxload::scene
