#include "tools/data_input/region_seeds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "libcommon/error.hpp"

namespace offsetmesh::data_input {

namespace {
// Scan lines across the loop's height; the offset keeps them off the vertices of grid-aligned input.
constexpr int seed_scan_lines = 24;
constexpr double seed_scan_offset = 0.5 + 0.0137;

void for_each_edge(const std::vector<Vec2>& polygon, auto&& f) {
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) f(polygon[j], polygon[i]);
}
}  // namespace

std::optional<Vec2> interior_point(const std::vector<Vec2>& outer, const std::vector<const std::vector<Vec2>*>& excluded) {
  if (outer.size() < 3) return std::nullopt;
  std::vector<const std::vector<Vec2>*> all{&outer};
  all.insert(all.end(), excluded.begin(), excluded.end());
  const BoundingBox box = bounding_box(outer);
  std::optional<Vec2> best;
  double best_clearance = 0;
  std::vector<double> xs;
  for (int k = 0; k < seed_scan_lines; ++k) {
    const double y = box.min.y + box.height() * (k + seed_scan_offset) / seed_scan_lines;
    xs.clear();
    for (const auto* polygon : all)
      for_each_edge(*polygon, [&](Vec2 a, Vec2 b) {
        if ((a.y > y) != (b.y > y)) xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
      });
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const double half_width = 0.5 * (xs[i + 1] - xs[i]);
      if (!(half_width > best_clearance)) continue;
      const Vec2 m{0.5 * (xs[i] + xs[i + 1]), y};
      if (!point_in_polygon(m, outer)) continue;
      bool in_excluded = false;
      for (const auto* polygon : excluded) in_excluded = in_excluded || point_in_polygon(m, *polygon);
      if (in_excluded) continue;
      double clearance = half_width;
      for (const auto* polygon : all)
        for_each_edge(*polygon, [&](Vec2 a, Vec2 b) { clearance = std::min(clearance, point_segment_distance(m, a, b)); });
      if (clearance > best_clearance) {
        best_clearance = clearance;
        best = m;
      }
    }
  }
  return best;
}

std::vector<Vec2> loop_polygon(const BoundaryModel& model, const LoopRef& loop,
                               const std::vector<std::vector<int>>& piece_points, const std::vector<Vec2>& points) {
  std::vector<Vec2> polygon;
  for (std::size_t k = 0; k < loop.pieces.size(); ++k) {
    std::vector<int> ids = piece_points[loop.pieces[k]];
    if (loop.reversed[k]) std::reverse(ids.begin(), ids.end());
    for (std::size_t i = 0; i + 1 < ids.size(); ++i) polygon.push_back(points[ids[i]]);
  }
  (void)model;
  return polygon;
}

void resolve_loop_seeds(const BoundaryModel& model, const std::vector<std::vector<int>>& piece_points,
                        GeometryFile& geometry) {
  if (model.seed_requests.empty()) return;
  const std::size_t n = model.loops.size();
  std::vector<std::vector<Vec2>> polygons(n);
  std::vector<double> areas(n);
  std::vector<std::optional<Vec2>> inside(n);
  for (std::size_t i = 0; i < n; ++i) {
    polygons[i] = loop_polygon(model, model.loops[i], piece_points, geometry.points);
    areas[i] = std::fabs(signed_area(polygons[i]));
    inside[i] = interior_point(polygons[i], {});
  }
  // The loops' interior points sorted by x: a loop's candidates for nesting are those in the
  // x-range of its box (not every loop: 10^4 holes made 10^8 tests).
  std::vector<std::pair<double, std::size_t>> by_x;
  for (std::size_t b = 0; b < n; ++b)
    if (inside[b]) by_x.push_back({inside[b]->x, b});
  std::sort(by_x.begin(), by_x.end());
  std::vector<std::size_t> candidates;
  for (const LoopSeedRequest& request : model.seed_requests) {
    const std::size_t a = std::size_t(request.loop);
    const BoundingBox box = bounding_box(polygons[a]);
    candidates.clear();
    for (auto it = std::lower_bound(by_x.begin(), by_x.end(), std::pair<double, std::size_t>{box.min.x, 0});
         it != by_x.end() && it->first <= box.max.x; ++it)
      if (inside[it->second]->y >= box.min.y && inside[it->second]->y <= box.max.y) candidates.push_back(it->second);
    std::sort(candidates.begin(), candidates.end());
    // Loops nested in loop a: smaller, with an interior point inside a.
    std::vector<const std::vector<Vec2>*> nested;
    for (const std::size_t b : candidates)
      if (b != a && areas[b] < areas[a] && point_in_polygon(*inside[b], polygons[a])) nested.push_back(&polygons[b]);
    const std::optional<Vec2> seed = interior_point(polygons[a], nested);
    const std::string what = request.region >= 0 ? "region '" + geometry.regions[request.region].name + "'" : "hole";
    require(seed.has_value(), model.source + ": " + what + " on loop '" + model.loops[a].name +
                                  "': no point lies inside the loop and outside the loops nested in it");
    if (request.region >= 0) geometry.regions[request.region].seed = *seed;
    else geometry.holes.push_back(*seed);
  }
}

}  // namespace offsetmesh::data_input
