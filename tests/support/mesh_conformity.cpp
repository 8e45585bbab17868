// Mesh conformity checks (see mesh_conformity.hpp). Everything spatial goes through one uniform
// bucket grid over the input segments, so the cost is O(nodes + triangles + segment cells).
#include "tests/support/mesh_conformity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

#include "formats/boundary_file.hpp"
#include "formats/geometry_file.hpp"

namespace offsetmesh::test {

namespace {

// A mesh node lies on an input segment when its distance to the segment is at most this times
// the segment's length (plus the coordinate rounding floor below).
constexpr double on_segment_relative_tolerance = 1e-9;
// A segment crosses a triangle's interior when some point of it lies farther than this times the
// triangle's longest edge inside all three edges.
constexpr double crossing_relative_tolerance = 1e-9;
// Two nodes are duplicates when closer than this times the mesh's bounding-box extent.
constexpr double duplicate_relative_tolerance = 1e-12;
// Absolute floor of every distance tolerance, relative to the coordinates' magnitude: rounding.
constexpr double rounding_relative_floor = 1e-14;
// Average number of grid cells per input segment (and at most this many per node and segment).
constexpr double cells_per_item = 2.0;
constexpr std::size_t max_problems = 12;

// A uniform grid of square cells over a bounding box; cells hold segment indices (CSR layout).
class SegmentGrid {
 public:
  SegmentGrid(const BoundingBox& box, double cell, const std::vector<InputSegment>& segments,
              const std::vector<double>& tolerance)
      : origin_(box.min), cell_(cell) {
    nx_ = std::max<long>(1, long(std::ceil(box.width() / cell)) + 1);
    ny_ = std::max<long>(1, long(std::ceil(box.height() / cell)) + 1);
    start_.assign(std::size_t(nx_ * ny_) + 1, 0);
    for (std::size_t s = 0; s < segments.size(); ++s)
      visit_cells(segments[s], tolerance[s], [&](long c) { ++start_[std::size_t(c) + 1]; });
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(start_.back());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t s = 0; s < segments.size(); ++s)
      visit_cells(segments[s], tolerance[s], [&](long c) { items_[fill[std::size_t(c)]++] = int(s); });
  }

  long cell_x(double x) const { return std::clamp(long(std::floor((x - origin_.x) / cell_)), 0L, nx_ - 1); }
  long cell_y(double y) const { return std::clamp(long(std::floor((y - origin_.y) / cell_)), 0L, ny_ - 1); }

  // Segment indices registered in cell (ix, iy).
  std::pair<const int*, const int*> cell(long ix, long iy) const {
    const std::size_t c = std::size_t(iy * nx_ + ix);
    return {items_.data() + start_[c], items_.data() + start_[c + 1]};
  }

 private:
  // Every cell that the segment, thickened by `tol`, touches: column by column, so a long segment
  // costs its length in cells, not its bounding box.
  template <class F>
  void visit_cells(const InputSegment& s, double tol, F&& f) const {
    const double x0 = std::fmin(s.a.x, s.b.x) - tol, x1 = std::fmax(s.a.x, s.b.x) + tol;
    const long ix0 = cell_x(x0), ix1 = cell_x(x1);
    const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
    for (long ix = ix0; ix <= ix1; ++ix) {
      const double cx0 = std::fmax(x0, origin_.x + double(ix) * cell_), cx1 = std::fmin(x1, origin_.x + double(ix + 1) * cell_);
      double ylo, yhi;
      if (std::fabs(dx) <= tol) {
        ylo = std::fmin(s.a.y, s.b.y);
        yhi = std::fmax(s.a.y, s.b.y);
      } else {
        // y on the segment's line at the column's x limits, clamped to the segment's parameter range.
        auto y_at = [&](double x) {
          const double t = std::clamp((x - s.a.x) / dx, 0.0, 1.0);
          return s.a.y + t * dy;
        };
        const double ya = y_at(cx0), yb = y_at(cx1);
        ylo = std::fmin(ya, yb);
        yhi = std::fmax(ya, yb);
      }
      // Thicken by tol, and by the slope times tol for the x thickening of steep segments.
      const double slope_pad = std::fabs(dx) > tol ? tol * std::fabs(dy / dx) : 0.0;
      const long iy0 = cell_y(ylo - tol - slope_pad), iy1 = cell_y(yhi + tol + slope_pad);
      for (long iy = iy0; iy <= iy1; ++iy) f(iy * nx_ + ix);
    }
  }

  Vec2 origin_;
  double cell_;
  long nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_;
  std::vector<int> items_;
};

inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

std::string point_text(Vec2 p) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << p.x << ", " << p.y << ")";
  return os.str();
}

void add_problem(ConformityReport& r, const std::string& message) {
  if (r.problems.size() < max_problems) r.problems.push_back(message);
}

// Parameter of p's projection on segment s and its distance to the segment's line.
struct OnSegment {
  double t;
  double distance;
};

inline OnSegment project(const InputSegment& s, Vec2 p) {
  const Vec2 d = s.b - s.a;
  const double len2 = dot(d, d);
  const double t = len2 > 0 ? dot(p - s.a, d) / len2 : 0.0;
  return {t, len2 > 0 ? std::fabs(cross(d, p - s.a)) / std::sqrt(len2) : distance(p, s.a)};
}

// True when segment s has a point strictly inside the CCW triangle (a, b, c), farther than `tol`
// from all three edge lines (Liang-Barsky clipping of s against the three open half-planes).
bool crosses_interior(const InputSegment& s, Vec2 a, Vec2 b, Vec2 c, double tol) {
  double t_lo = 0.0, t_hi = 1.0;
  const Vec2 corners[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const Vec2 e0 = corners[i], e1 = corners[(i + 1) % 3];
    const double len = distance(e0, e1);
    if (len == 0) return false;
    // Signed distance inside the edge at the two ends of s, minus the tolerance: need f(t) > 0.
    const double f0 = orient2d(e0, e1, s.a) / len - tol;
    const double f1 = orient2d(e0, e1, s.b) / len - tol;
    if (f0 <= 0 && f1 <= 0) return false;
    if (f0 <= 0) t_lo = std::fmax(t_lo, f0 / (f0 - f1));       // enters at the root
    else if (f1 <= 0) t_hi = std::fmin(t_hi, f0 / (f0 - f1));  // leaves at the root
    if (t_lo >= t_hi) return false;
  }
  return t_lo < t_hi;
}

}  // namespace

ConformityReport check_conformity(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                                  const std::vector<InputSegment>& segments) {
  ConformityReport r;
  r.nodes = nodes.size();
  r.triangles = triangles.size();

  // 1. Orientation, area, quality; a triangle with an index out of range counts as inverted.
  std::vector<char> used(nodes.size(), 0);
  double min_angle = 180.0, ratio_sum = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    bool valid = true;
    for (int v : tri) valid = valid && v >= 0 && std::size_t(v) < nodes.size();
    if (!valid) {
      ++r.inverted_triangles;
      add_problem(r, "triangle " + std::to_string(t) + " has a node index out of range");
      continue;
    }
    for (int v : tri) used[std::size_t(v)] = 1;
    const Vec2 a = nodes[std::size_t(tri[0])], b = nodes[std::size_t(tri[1])], c = nodes[std::size_t(tri[2])];
    const double o = orient2d(a, b, c);
    r.mesh_area += 0.5 * o;
    if (!(o > 0)) {
      ++r.inverted_triangles;
      add_problem(r, "triangle " + std::to_string(t) + " is " + (o == 0 ? "degenerate" : "clockwise") + " at " + point_text(a));
    }
    min_angle = std::fmin(min_angle, min_angle_deg(a, b, c));
    ratio_sum += radius_ratio(a, b, c);
  }
  r.min_angle_deg = triangles.empty() ? 0.0 : min_angle;
  r.mean_radius_ratio = triangles.empty() ? 0.0 : ratio_sum / double(triangles.size());

  BoundingBox box = bounding_box(nodes);
  for (const auto& s : segments) { box.add(s.a); box.add(s.b); }
  if (box.empty()) return r;
  const double extent = std::fmax(box.largest_extent(), 1e-300);
  const double magnitude = std::fmax(std::fmax(std::fabs(box.min.x), std::fabs(box.max.x)),
                                     std::fmax(std::fabs(box.min.y), std::fabs(box.max.y)));
  const double rounding_floor = rounding_relative_floor * std::fmax(magnitude, extent);

  // 2. Duplicate nodes: snap to cells of the tolerance, sort by cell; a duplicate lies in the same
  // or a neighbouring cell: the same column is adjacent in the sorted order, the next column is
  // found by binary search.
  {
    const double tol = std::fmax(duplicate_relative_tolerance * extent, rounding_floor);
    struct Cell {
      long long ix, iy;
      int node;
      bool operator<(const Cell& o) const { return ix != o.ix ? ix < o.ix : (iy != o.iy ? iy < o.iy : node < o.node); }
    };
    std::vector<Cell> cells(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i)
      cells[i] = {(long long)std::floor((nodes[i].x - box.min.x) / tol), (long long)std::floor((nodes[i].y - box.min.y) / tol), int(i)};
    std::sort(cells.begin(), cells.end());
    std::vector<char> duplicate(nodes.size(), 0);
    auto mark = [&](int i, int j) {
      if (distance(nodes[std::size_t(i)], nodes[std::size_t(j)]) <= tol) duplicate[std::size_t(std::max(i, j))] = 1;
    };
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const Cell& c = cells[k];
      for (std::size_t m = k + 1; m < cells.size() && cells[m].ix == c.ix && cells[m].iy <= c.iy + 1; ++m) mark(c.node, cells[m].node);
      auto it = std::lower_bound(cells.begin() + std::ptrdiff_t(k), cells.end(), Cell{c.ix + 1, c.iy - 1, -1});
      for (; it != cells.end() && it->ix == c.ix + 1 && it->iy <= c.iy + 1; ++it) mark(c.node, it->node);
    }
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (duplicate[i]) {
        ++r.duplicate_nodes;
        add_problem(r, "node " + std::to_string(i) + " duplicates another node at " + point_text(nodes[i]));
      }
  }

  // 3. Edges: one key per triangle side, (undirected edge << 1 | direction), sorted, so the sides
  // of one edge are adjacent. An interior edge has exactly two sides in opposite directions; two
  // sides in the same direction (or three sides) mean overlapping or folded triangles.
  std::vector<std::uint64_t> sides;
  sides.reserve(triangles.size() * 3);
  for (const Triangle& tri : triangles) {
    bool valid = true;
    for (int v : tri) valid = valid && v >= 0 && std::size_t(v) < nodes.size();
    if (!valid) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = tri[std::size_t(k)], b = tri[std::size_t((k + 1) % 3)];
      sides.push_back(edge_key(a, b) << 1 | std::uint64_t(a > b));
    }
  }
  std::sort(sides.begin(), sides.end());
  std::vector<std::uint64_t> single_sides;  // mesh-boundary edges, as (edge key << 1 | direction)
  for (std::size_t k = 0; k < sides.size();) {
    std::size_t end_run = k + 1;
    while (end_run < sides.size() && (sides[end_run] >> 1) == (sides[k] >> 1)) ++end_run;
    const std::size_t count = end_run - k;
    if (count == 1) {
      single_sides.push_back(sides[k]);
    } else if (count > 2 || sides[k] == sides[k + 1]) {
      ++r.overlapping_edges;
      const std::uint64_t e = sides[k] >> 1;
      add_problem(r, "edge " + std::to_string(e >> 32) + "-" + std::to_string(e & 0xffffffffu) + " has " + std::to_string(count) +
                         " triangle sides" + (count == 2 ? " in the same direction" : "") + " (overlapping triangles)");
    }
    k = end_run;
  }
  auto has_edge = [&](int a, int b) {
    const std::uint64_t key = edge_key(a, b) << 1;
    const auto it = std::lower_bound(sides.begin(), sides.end(), key);
    return it != sides.end() && (*it >> 1) == (key >> 1);
  };

  // 4. The segment grid. Cell size: about the mean segment length, but never so small that the
  // grid has more than cells_per_item cells per node and segment.
  std::vector<double> seg_tol(segments.size());
  double total_length = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const double len = distance(segments[s].a, segments[s].b);
    total_length += len;
    seg_tol[s] = std::fmax(on_segment_relative_tolerance * len, rounding_floor);
  }
  const double item_count = double(segments.size() + nodes.size());
  const double min_cell = extent / std::sqrt(cells_per_item * item_count);
  const double mean_length = segments.empty() ? extent : total_length / double(segments.size());
  const double cell = std::fmax(std::fmax(mean_length, min_cell), extent * 1e-9);
  const SegmentGrid grid(box, cell, segments, seg_tol);

  // 5. Coverage: collect the used nodes that lie on each segment, sort them along it, and require
  // a mesh edge between every consecutive pair, from the node at one end to the node at the other.
  struct Hit {
    int segment;
    double t;
    int node;
  };
  std::vector<Hit> hits;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!used[i]) continue;
    const Vec2 p = nodes[i];
    const auto [first, last] = grid.cell(grid.cell_x(p.x), grid.cell_y(p.y));
    for (const int* s = first; s != last; ++s) {
      const InputSegment& seg = segments[std::size_t(*s)];
      const OnSegment on = project(seg, p);
      const double len = distance(seg.a, seg.b);
      const double tol_t = len > 0 ? seg_tol[std::size_t(*s)] / len : 0.0;
      if (on.distance <= seg_tol[std::size_t(*s)] && on.t >= -tol_t && on.t <= 1 + tol_t) hits.push_back({*s, on.t, int(i)});
    }
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.segment != b.segment ? a.segment < b.segment : a.t < b.t; });
  std::size_t h = 0;
  std::vector<std::uint64_t> chain_pairs;  // consecutive on-segment nodes: where open edges may lie
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const std::size_t begin = h;
    while (h < hits.size() && hits[h].segment == int(s)) ++h;
    const InputSegment& seg = segments[s];
    const double len = distance(seg.a, seg.b);
    const double tol_t = len > 0 ? seg_tol[s] / len : 1.0;
    auto name = [&] { return "segment " + std::to_string(s) + " " + point_text(seg.a) + "-" + point_text(seg.b); };
    for (std::size_t k = begin; k + 1 < h; ++k)
      if (hits[k].node != hits[k + 1].node) chain_pairs.push_back(edge_key(hits[k].node, hits[k + 1].node));
    if (begin == h || hits[begin].t > tol_t || hits[h - 1].t < 1 - tol_t) {
      ++r.missing_segments;
      add_problem(r, name() + ": no mesh node at " + (begin == h || hits[begin].t > tol_t ? "its start" : "its end"));
      continue;
    }
    for (std::size_t k = begin; k + 1 < h; ++k) {
      if (hits[k].node == hits[k + 1].node || has_edge(hits[k].node, hits[k + 1].node)) continue;
      ++r.missing_segments;
      add_problem(r, name() + ": no mesh edge between nodes " + std::to_string(hits[k].node) + " and " +
                         std::to_string(hits[k + 1].node) + " on it");
      break;
    }
  }

  // 6. Open edges: a directed edge without its reverse is on the mesh boundary, and the mesh
  // boundary must lie on input segments, between consecutive nodes of a segment's chain.
  std::sort(chain_pairs.begin(), chain_pairs.end());
  for (const std::uint64_t side : single_sides) {
    const std::uint64_t e = side >> 1;
    if (std::binary_search(chain_pairs.begin(), chain_pairs.end(), e)) continue;
    const int a = int(e >> 32), b = int(e & 0xffffffffu);
    ++r.open_edges;
    add_problem(r, "mesh edge " + std::to_string(a) + "-" + std::to_string(b) + " from " + point_text(nodes[std::size_t(a)]) +
                       " has a triangle on one side only and lies on no input segment (crack, T-junction or missing triangle)");
  }

  // 7. Crossings: for each triangle, the segments registered in the cells its bounding box covers.
  std::vector<int> candidates;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    bool valid = true;
    for (int v : tri) valid = valid && v >= 0 && std::size_t(v) < nodes.size();
    if (!valid) continue;
    Vec2 a = nodes[std::size_t(tri[0])], b = nodes[std::size_t(tri[1])], c = nodes[std::size_t(tri[2])];
    if (orient2d(a, b, c) < 0) std::swap(b, c);  // judge a flipped triangle by its own interior
    const double longest = std::fmax(distance(a, b), std::fmax(distance(b, c), distance(c, a)));
    const double tol = std::fmax(crossing_relative_tolerance * longest, rounding_floor);
    const long ix0 = grid.cell_x(std::fmin(a.x, std::fmin(b.x, c.x))), ix1 = grid.cell_x(std::fmax(a.x, std::fmax(b.x, c.x)));
    const long iy0 = grid.cell_y(std::fmin(a.y, std::fmin(b.y, c.y))), iy1 = grid.cell_y(std::fmax(a.y, std::fmax(b.y, c.y)));
    candidates.clear();
    for (long iy = iy0; iy <= iy1; ++iy)
      for (long ix = ix0; ix <= ix1; ++ix) {
        const auto [first, last] = grid.cell(ix, iy);
        candidates.insert(candidates.end(), first, last);
      }
    if (candidates.empty()) continue;
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (int s : candidates)
      if (crosses_interior(segments[std::size_t(s)], a, b, c, tol)) {
        ++r.crossing_triangles;
        add_problem(r, "triangle " + std::to_string(t) + " at " + point_text(a) + " is crossed by segment " + std::to_string(s));
        break;
      }
  }
  return r;
}

std::vector<InputSegment> segments_of(const BoundaryFile& boundary) {
  std::vector<InputSegment> out;
  for (const auto& loop : boundary.loops)
    for (std::size_t i = 0; i < loop.points.size(); ++i) out.push_back({loop.points[i], loop.points[(i + 1) % loop.points.size()]});
  for (const auto& slit : boundary.slits)
    for (std::size_t i = 0; i + 1 < slit.points.size(); ++i) out.push_back({slit.points[i], slit.points[i + 1]});
  return out;
}

std::vector<InputSegment> segments_of(const GeometryFile& geometry) {
  std::vector<InputSegment> out;
  out.reserve(geometry.segments.size());
  for (const auto& s : geometry.segments) out.push_back({geometry.points[std::size_t(s.a)], geometry.points[std::size_t(s.b)]});
  return out;
}

std::string summary(const ConformityReport& r) {
  std::ostringstream os;
  os << r.triangles << " triangles, " << r.nodes << " nodes: " << r.inverted_triangles << " inverted, " << r.missing_segments
     << " missing segments, " << r.crossing_triangles << " crossing triangles, " << r.duplicate_nodes
     << " duplicate nodes; area " << r.mesh_area << ", min angle " << r.min_angle_deg << " deg, mean radius ratio "
     << r.mean_radius_ratio;
  for (const auto& p : r.problems) os << "\n  " << p;
  return os.str();
}

}  // namespace offsetmesh::test
