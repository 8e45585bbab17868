#include "tools/mesh2d/loop_boolean.hpp"

#include <algorithm>
#include <numeric>

#include "tools/mesh2d/cgal_types.hpp"
#include "tools/mesh2d/segment_grid.hpp"

namespace offsetmesh::mesh2d {

namespace {

using cgal::ExactPoint;
using cgal::ExactPolygon;
using cgal::ExactPolygonSet;
using cgal::ExactPolygonWithHoles;

// Counter-clockwise exact polygon of a loop, or false when it is not simple.
bool to_polygon(const RowLoop& loop, ExactPolygon& out) {
  out.clear();
  for (const Vec2& p : loop.points) {
    const ExactPoint q(p.x, p.y);
    if (out.size() == 0 || out.vertex(out.size() - 1) != q) out.push_back(q);
  }
  while (out.size() > 1 && out.vertex(0) == out.vertex(out.size() - 1)) out.erase(out.vertices_end() - 1);
  if (out.size() < 3 || !out.is_simple()) return false;
  if (out.orientation() == CGAL::CLOCKWISE) out.reverse_orientation();
  return out.orientation() == CGAL::COUNTERCLOCKWISE;
}

std::vector<Vec2> to_points(const ExactPolygon& polygon, bool reverse) {
  std::vector<Vec2> out;
  out.reserve(polygon.size());
  for (auto it = polygon.vertices_begin(); it != polygon.vertices_end(); ++it)
    out.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
  if (reverse) std::reverse(out.begin(), out.end());
  // Exact intersection points rounded to doubles can coincide with a neighbour.
  out.erase(std::unique(out.begin(), out.end()), out.end());
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

void append_overlaps(const ExactPolygonSet& set, std::vector<std::vector<Vec2>>& out) {
  std::vector<ExactPolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  for (const ExactPolygonWithHoles& part : parts) {
    if (part.is_unbounded()) continue;
    auto pts = to_points(part.outer_boundary(), false);
    if (pts.size() >= 3) out.push_back(std::move(pts));
  }
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<std::vector<int>> find_colliding_loops(const std::vector<RowLoop>& loops) {
  const SegmentGrid grid(closed_loop_segments(loops));
  std::vector<std::pair<int, int>> pairs;
  for (const SegmentCrossing& c : grid.crossings([](const GridSegment& s, const GridSegment& u) { return s.loop == u.loop; }))
    pairs.emplace_back(grid.segments()[c.first].loop, grid.segments()[c.second].loop);
  return group_colliding_loops(loops.size(), pairs);
}

std::vector<std::vector<int>> group_colliding_loops(std::size_t loop_count, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> parent(loop_count);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [first, second] : pairs) {
    const int a = find_root(parent, first), b = find_root(parent, second);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::vector<int>> groups(loop_count);
  for (std::size_t k = 0; k < loop_count; ++k) groups[find_root(parent, static_cast<int>(k))].push_back(static_cast<int>(k));
  std::vector<std::vector<int>> out;
  for (auto& g : groups)
    if (g.size() >= 2) out.push_back(std::move(g));
  return out;
}

LoopBooleanResult combine_loops(const std::vector<RowLoop>& group) {
  LoopBooleanResult result;
  ExactPolygonSet unmeshed, meshed, doubly;
  bool any_unmeshed = false, any_meshed = false;
  std::vector<ExactPolygon> meshed_polygons, unmeshed_polygons;
  std::vector<BoundingBox> meshed_boxes;
  ExactPolygon polygon;
  for (const RowLoop& loop : group) {
    if (!to_polygon(loop, polygon)) {
      result.ok = false;
      result.loops = group;
      return result;
    }
    if (loop.encloses_unmeshed) {
      unmeshed_polygons.push_back(polygon);
      any_unmeshed = true;
    } else {
      meshed_polygons.push_back(polygon);
      meshed_boxes.push_back(bounding_box(loop.points));
      any_meshed = true;
    }
  }
  // Range joins (divide and conquer inside CGAL), not one join per polygon.
  if (any_unmeshed) unmeshed.join(unmeshed_polygons.begin(), unmeshed_polygons.end());
  if (any_meshed) meshed.join(meshed_polygons.begin(), meshed_polygons.end());
  // Area advanced twice by two meshed loops: pairwise intersections, for pairs whose boxes meet
  // (sweep over boxes sorted by min x), gathered and joined once at the end: a join per pair
  // would copy the growing set each time, quadratic in the number of colliding holes.
  {
    std::vector<ExactPolygonWithHoles> twice_parts;
    std::vector<int> order(meshed_boxes.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return meshed_boxes[a].min.x < meshed_boxes[b].min.x; });
    for (std::size_t i = 0; i < order.size(); ++i)
      for (std::size_t j = i + 1; j < order.size(); ++j) {
        const BoundingBox &a = meshed_boxes[order[i]], &b = meshed_boxes[order[j]];
        if (b.min.x > a.max.x) break;
        if (b.min.y > a.max.y || a.min.y > b.max.y) continue;
        ExactPolygonSet twice(meshed_polygons[order[i]]);
        twice.intersection(meshed_polygons[order[j]]);
        twice.polygons_with_holes(std::back_inserter(twice_parts));
      }
    if (!twice_parts.empty()) doubly.join(twice_parts.begin(), twice_parts.end());
  }
  ExactPolygonSet region;
  if (any_unmeshed) {
    region = unmeshed;
    if (any_meshed) {
      region.difference(meshed);
      ExactPolygonSet outside(meshed);  // meshed bands pushed past the unmeshed loops' fronts
      outside.difference(unmeshed);
      doubly.join(outside);
    }
  } else {
    region = meshed;
  }
  // In CGAL the outer boundaries come counter-clockwise and the holes clockwise. For a region of
  // unmeshed space this row needs the reverse (unmeshed to the right); for meshed space it fits.
  const bool reverse = any_unmeshed;
  std::vector<ExactPolygonWithHoles> parts;
  region.polygons_with_holes(std::back_inserter(parts));
  for (const ExactPolygonWithHoles& part : parts) {
    if (!part.is_unbounded()) {
      RowLoop outer;
      outer.points = to_points(part.outer_boundary(), reverse);
      outer.encloses_unmeshed = any_unmeshed;
      if (outer.size() >= 1) result.loops.push_back(std::move(outer));
    }
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      RowLoop hole;
      hole.points = to_points(*h, reverse);
      hole.encloses_unmeshed = !any_unmeshed;
      if (hole.size() >= 1) result.loops.push_back(std::move(hole));
    }
  }
  append_overlaps(doubly, result.overlaps);
  return result;
}

}  // namespace offsetmesh::mesh2d
