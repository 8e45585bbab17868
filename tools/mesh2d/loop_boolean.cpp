#include "tools/mesh2d/loop_boolean.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tools/mesh2d/cgal_types.hpp"
#include "libcommon/segment_grid.hpp"
#include "tools/mesh2d/self_intersection.hpp"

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


// Sign of orient2d(a, b, c), exact: the floating-point value where it is certainly right
// (Shewchuk's static bound), CGAL's filtered exact predicate otherwise.
int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double l = (a.x - c.x) * (b.y - c.y), r = (a.y - c.y) * (b.x - c.x);
  const double det = l - r;
  const double bound = 3.3306690738754716e-16 * (std::fabs(l) + std::fabs(r));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  using P = cgal::InexactKernel::Point_2;
  const auto o = CGAL::orientation(P(a.x, a.y), P(b.x, b.y), P(c.x, c.y));
  return o == CGAL::LEFT_TURN ? 1 : o == CGAL::RIGHT_TURN ? -1 : 0;
}

// Crossings closer than this along one segment (in its parameter) are not ordered: decline.
constexpr double min_crossing_gap = 1e-12;

// Insides counted at a point: how many loops around meshed space, and around unmeshed space,
// enclose it.
struct Depth {
  int meshed = 0, unmeshed = 0;
};

// The sets the combination keeps, as functions of the depth (see combine_loops):
// the result (meshed union, or unmeshed union minus meshed union) and the doubly advanced area.
bool in_result(Depth d, bool any_unmeshed) {
  return any_unmeshed ? d.unmeshed >= 1 && d.meshed == 0 : d.meshed >= 1;
}
bool in_doubly(Depth d, bool any_unmeshed) {
  return d.meshed >= 2 || (any_unmeshed && d.meshed >= 1 && d.unmeshed == 0);
}

// The group's loops with consecutive repeats removed, or false when one is not a proper loop.
bool clean_loops(const std::vector<RowLoop>& group, std::vector<std::vector<Vec2>>& out) {
  out.resize(group.size());
  for (std::size_t k = 0; k < group.size(); ++k) {
    auto& p = out[k];
    p = group[k].points;
    p.erase(std::unique(p.begin(), p.end()), p.end());
    while (p.size() > 1 && p.front() == p.back()) p.pop_back();
    if (p.size() < 3) return false;
    const double area = signed_area(p);
    if (group[k].encloses_unmeshed ? !(area < 0) : !(area > 0)) return false;
  }
  return true;
}

// The crossings between the loops' segments (occurrences 2c, 2c + 1 and point c), with for each
// occurrence whether its loop enters the other segment's left side there. False on any contact
// that is not a proper crossing of two loops, or a crossing of a loop with itself.
bool find_group_crossings(const SegmentGrid& grid, const std::vector<std::vector<Vec2>>& loops,
                          std::vector<CrossingOccurrence>& occurrences, std::vector<char>& enters_left,
                          std::vector<Vec2>& points) {
  bool general = true;
  grid.for_each_candidate_pair([&](int i, int j) {
    if (!general) return;
    const GridSegment &s = grid.segments()[i], &u = grid.segments()[j];
    if (s.loop == u.loop) {
      const int n = static_cast<int>(loops[s.loop].size()), d = std::abs(s.index - u.index);
      if (d == 1 || d == n - 1) {
        // Neighbours share a vertex; they must not fold back over each other.
        const bool s_first = (s.index + 1) % n == u.index;
        const Vec2 v = s_first ? s.b : s.a, p = s_first ? s.a : u.a, q = s_first ? u.b : s.b;
        if (orientation(p, v, q) == 0 && dot(p - v, q - v) > 0) general = false;
        return;
      }
    }
    const int d1 = orientation(u.a, u.b, s.a), d2 = orientation(u.a, u.b, s.b);
    if (d1 * d2 > 0) return;
    const int d3 = orientation(s.a, s.b, u.a), d4 = orientation(s.a, s.b, u.b);
    if (d3 * d4 > 0) return;
    if (d1 == 0 && d2 == 0) {  // collinear: any shared point is an overlap
      const bool x_apart = std::max(s.a.x, s.b.x) < std::min(u.a.x, u.b.x) || std::max(u.a.x, u.b.x) < std::min(s.a.x, s.b.x);
      const bool y_apart = std::max(s.a.y, s.b.y) < std::min(u.a.y, u.b.y) || std::max(u.a.y, u.b.y) < std::min(s.a.y, s.b.y);
      if (!x_apart && !y_apart) general = false;
      return;
    }
    if (d1 == 0 || d2 == 0 || d3 == 0 || d4 == 0 || s.loop == u.loop) {  // touching, or a self-crossing
      general = false;
      return;
    }
    const double o1 = orient2d(u.a, u.b, s.a), o2 = orient2d(u.a, u.b, s.b);
    const double o3 = orient2d(s.a, s.b, u.a), o4 = orient2d(s.a, s.b, u.b);
    const double ts = std::clamp(o1 / (o1 - o2), 0.0, 1.0), tu = std::clamp(o3 / (o3 - o4), 0.0, 1.0);
    occurrences.push_back({s.loop, s.index, ts});
    occurrences.push_back({u.loop, u.index, tu});
    enters_left.push_back(d1 < 0);  // s starts right of u
    enters_left.push_back(d3 < 0);
    points.push_back(s.a + (s.b - s.a) * ts);
  });
  return general;
}

// Depth of the other loops of the group at loop k's first vertex: a ray towards +x through the
// grid, each segment counted once with its winding sign. False when the vertex lies on a segment.
bool depth_at_first_vertex(const SegmentGrid& grid, const std::vector<RowLoop>& group, int k, Vec2 p,
                           std::vector<int>& stamp, Depth& out) {
  int meshed = 0, unmeshed = 0;
  bool general = true;
  grid.for_each_right_of(p, [&](int i) {
    const GridSegment& g = grid.segments()[i];
    if (g.loop == k || stamp[i] == k) return;
    stamp[i] = k;
    int w = 0;
    if (g.a.y <= p.y && g.b.y > p.y) {
      const int o = orientation(g.a, g.b, p);
      w = o > 0 ? 1 : 0;
      if (o == 0) general = false;
    } else if (g.b.y <= p.y && g.a.y > p.y) {
      const int o = orientation(g.a, g.b, p);
      w = o < 0 ? -1 : 0;
      if (o == 0) general = false;
    }
    // Counter-clockwise loops around meshed space wind +1 around their inside, the others -1.
    if (group[g.loop].encloses_unmeshed)
      unmeshed -= w;
    else
      meshed += w;
  });
  out = {meshed, unmeshed};
  return general;
}

// The cycles of the pieces selected by `keep` (piece e runs from element e to next[e]), joined at
// each crossing to the selected piece leaving it: the other loop's when that one is selected.
// False when the selection does not close into cycles.
bool join_pieces(const ThreadedLoops& t, const std::vector<char>& keep, std::vector<std::vector<Vec2>>& cycles) {
  std::vector<char> used(keep.size(), 0);
  for (std::size_t start = 0; start < keep.size(); ++start) {
    if (!keep[start] || used[start]) continue;
    std::vector<Vec2> cycle;
    int e = static_cast<int>(start);
    do {
      if (!keep[e] || used[e]) return false;
      used[e] = 1;
      if (cycle.empty() || !(cycle.back() == t.pos[e])) cycle.push_back(t.pos[e]);
      const int f = t.next[e];
      e = t.partner[f] >= 0 && keep[t.partner[f]] ? t.partner[f] : f;
    } while (e != static_cast<int>(start));
    while (cycle.size() > 1 && cycle.back() == cycle.front()) cycle.pop_back();
    cycles.push_back(std::move(cycle));
  }
  return true;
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

LoopBooleanResult combine_loops_exact(const std::vector<RowLoop>& group) {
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

namespace offsetmesh::mesh2d {

namespace {

// Crossings must be ordered along their segments, at least min_crossing_gap apart.
bool crossings_apart_along_segments(const ThreadedLoops& t, const std::vector<CrossingOccurrence>& occurrences) {
  std::vector<double> t_of(t.pos.size(), 0);
  for (std::size_t o = 0; o < occurrences.size(); ++o) t_of[t.occurrence_element[o]] = occurrences[o].t;
  for (int e = t.vertex_count; e < static_cast<int>(t.pos.size()); ++e) {
    const int f = t.next[e];
    if (f >= t.vertex_count && t_of[f] - t_of[e] < min_crossing_gap) return false;
  }
  return true;
}

// The joined pieces as the Boolean's result: the boundaries as loops (clockwise ones enclose
// unmeshed area), the twice-advanced areas (counter-clockwise, 3+ points) as overlaps.
LoopBooleanResult arrangement_result(std::vector<std::vector<Vec2>>& boundaries, std::vector<std::vector<Vec2>>& doubly) {
  LoopBooleanResult result;
  for (auto& b : boundaries) {
    if (b.empty()) continue;
    RowLoop loop;
    loop.encloses_unmeshed = signed_area(b) < 0;
    loop.points = std::move(b);
    result.loops.push_back(std::move(loop));
  }
  for (auto& d : doubly)
    if (d.size() >= 3 && signed_area(d) > 0) result.overlaps.push_back(std::move(d));
  return result;
}

}  // namespace

bool combine_loops_by_arrangement(const std::vector<RowLoop>& group, LoopBooleanResult& result) {
  std::vector<std::vector<Vec2>> loops;
  if (!clean_loops(group, loops)) return false;
  bool any_unmeshed = false;
  for (const RowLoop& l : group) any_unmeshed = any_unmeshed || l.encloses_unmeshed;
  std::vector<GridSegment> segments;
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const auto& p = loops[k];
    for (std::size_t i = 0; i < p.size(); ++i) segments.push_back({p[i], p[(i + 1) % p.size()], static_cast<int>(k), static_cast<int>(i)});
  }
  const SegmentGrid grid(std::move(segments));
  std::vector<CrossingOccurrence> occurrences;
  std::vector<char> enters_left;
  std::vector<Vec2> points;
  if (!find_group_crossings(grid, loops, occurrences, enters_left, points)) return false;
  std::vector<const std::vector<Vec2>*> loop_points;
  for (const auto& l : loops) loop_points.push_back(&l);
  const ThreadedLoops t = thread_loops(loop_points, occurrences, points);
  const std::size_t elements = t.pos.size();
  std::vector<char> occurrence_enters_left(elements, 0);
  for (std::size_t o = 0; o < occurrences.size(); ++o) occurrence_enters_left[t.occurrence_element[o]] = enters_left[o];
  if (!crossings_apart_along_segments(t, occurrences)) return false;

  // Depths on both sides of every piece, loop by loop from its first vertex.
  std::vector<char> result_piece(elements, 0), doubly_piece(elements, 0);
  std::vector<int> stamp(grid.segments().size(), -1);
  for (std::size_t k = 0; k < loops.size(); ++k) {
    Depth others;
    if (!depth_at_first_vertex(grid, group, static_cast<int>(k), loops[k][0], stamp, others)) return false;
    const bool unmeshed_loop = group[k].encloses_unmeshed;
    int e = t.first[k];
    do {
      if (t.partner[e] >= 0) {
        // Crossing the other loop's segment: into its left side or out of it.
        const bool other_unmeshed = group[t.loop[t.partner[e]]].encloses_unmeshed;
        const int step = occurrence_enters_left[e] ? 1 : -1;
        if (other_unmeshed)
          others.unmeshed -= step;  // a clockwise loop has its inside on the right
        else
          others.meshed += step;
        if (others.meshed < 0 || others.unmeshed < 0) return false;
      }
      Depth left = others, right = others;
      if (unmeshed_loop)
        ++right.unmeshed;
      else
        ++left.meshed;
      const bool r_left = in_result(left, any_unmeshed), r_right = in_result(right, any_unmeshed);
      if (r_left != r_right) {
        // The result keeps the loops' direction: meshed on the left, unmeshed on the right.
        if (any_unmeshed ? r_left : r_right) return false;
        result_piece[e] = 1;
      }
      const bool d_left = in_doubly(left, any_unmeshed), d_right = in_doubly(right, any_unmeshed);
      if (d_left != d_right) {
        if (d_right) return false;  // the doubly advanced area lies left of its boundary
        doubly_piece[e] = 1;
      }
      e = t.next[e];
    } while (e != t.first[k]);
  }

  std::vector<std::vector<Vec2>> boundaries, doubly;
  if (!join_pieces(t, result_piece, boundaries) || !join_pieces(t, doubly_piece, doubly)) return false;
  result = arrangement_result(boundaries, doubly);
  return true;
}

LoopBooleanResult combine_loops(const std::vector<RowLoop>& group) {
  LoopBooleanResult result;
  if (combine_loops_by_arrangement(group, result)) return result;
  return combine_loops_exact(group);
}

}  // namespace offsetmesh::mesh2d
