// Uniform spatial grids for the deployment's geometric queries, stored as flat arrays (CSR cells
// for segments, singly linked cell lists for points): no per-item heap allocation, O(1) expected
// work per query, so every check of a layer is linear in the layer's size.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::mesh2d {

// Cell index of a coordinate already in cell units: clamped to [0, n), 0 for NaN.
inline int clamp_cell(double v, int n) {
  if (!(v >= 0)) return 0;
  if (v >= n) return n - 1;
  return static_cast<int>(v);
}

struct GridSegment {
  Vec2 a, b;
  int loop = 0;    // which loop (or chain) the segment belongs to
  int index = 0;   // segment index inside its loop: joins points[index] and points[index + 1]
};

// A proper crossing of two segments: they cross at one point interior to both.
struct SegmentCrossing {
  int first = 0, second = 0;  // indices into the segment list, first < second
  double t_first = 0, t_second = 0;  // parameters along each segment, in (0, 1)
  Vec2 point;
};

// Proper-crossing test of ab and cd with floating-point orientation predicates. Segments that only
// touch (an endpoint on the other segment, collinear overlap) do not cross. On success fills ta, tb.
bool proper_crossing(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double* ta, double* tb);

// The segments of closed loops in loop order, segment i of loop k joining points[i] and
// points[(i + 1) % n], tagged (k, i). LOOPS: a range of anything with a `points` vector.
template <class Loops>
std::vector<GridSegment> closed_loop_segments(const Loops& loops) {
  std::size_t total = 0;
  for (const auto& l : loops) total += l.points.size();
  std::vector<GridSegment> segs;
  segs.reserve(total);
  int k = 0;
  for (const auto& l : loops) {
    const auto& p = l.points;
    for (std::size_t i = 0; i < p.size(); ++i) segs.push_back({p[i], p[(i + 1) % p.size()], k, static_cast<int>(i)});
    ++k;
  }
  return segs;
}

// Segments bucketed into square cells; cell size chosen from the mean segment length, bounded so
// that the grid has at most a few cells per segment.
class SegmentGrid {
 public:
  explicit SegmentGrid(std::vector<GridSegment> segments, double cell_size = 0);

  const std::vector<GridSegment>& segments() const { return segments_; }

  // Every proper crossing between two segments, each reported once, sorted by (first, second).
  // `skip(i, j)` may veto a pair (e.g. neighbours in one loop, or two segments of one loop).
  std::vector<SegmentCrossing> crossings(const std::function<bool(const GridSegment&, const GridSegment&)>& skip = {}) const;

  // Calls visit(i, j) once for every pair of segments whose cell ranges share a cell (in the
  // first cell they share; i and j in cell order, not sorted): the candidates for any pairwise
  // intersection test.
  template <class Visit>
  void for_each_candidate_pair(Visit&& visit) const {
    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
    for (std::size_t c = 0; c < cells; ++c) {
      const std::uint32_t begin = cell_start_[c], end = cell_start_[c + 1];
      if (end - begin < 2) continue;
      const int cx = static_cast<int>(c % nx_), cy = static_cast<int>(c / nx_);
      for (std::uint32_t p = begin; p < end; ++p) {
        const GridSegment& s = segments_[cell_items_[p]];
        const int sx0 = cell_x(std::min(s.a.x, s.b.x)), sy0 = cell_y(std::min(s.a.y, s.b.y));
        for (std::uint32_t q = p + 1; q < end; ++q) {
          const GridSegment& u = segments_[cell_items_[q]];
          // A pair only in the first cell both bounding boxes share.
          const int ux0 = cell_x(std::min(u.a.x, u.b.x)), uy0 = cell_y(std::min(u.a.y, u.b.y));
          if (std::max(sx0, ux0) != cx || std::max(sy0, uy0) != cy) continue;
          visit(static_cast<int>(cell_items_[p]), static_cast<int>(cell_items_[q]));
        }
      }
    }
  }

  // Calls visit(segment_index) for every segment in the cells of p's row from p's cell rightwards
  // (the candidates a ray from p towards +x can cross); a segment may be visited more than once.
  template <class Visit>
  void for_each_right_of(Vec2 p, Visit&& visit) const {
    if (segments_.empty()) return;
    const int y = cell_y(p.y);
    for (int x = cell_x(p.x); x < nx_; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(static_cast<int>(cell_items_[k]));
    }
  }

  // Calls visit(segment_index) for every segment whose cell range meets the box [lo, hi]; a segment
  // may be visited more than once.
  template <class Visit>
  void for_each_near(Vec2 lo, Vec2 hi, Visit&& visit) const {
    if (segments_.empty()) return;
    const int x0 = cell_x(lo.x), x1 = cell_x(hi.x), y0 = cell_y(lo.y), y1 = cell_y(hi.y);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(static_cast<int>(cell_items_[k]));
      }
  }

  // Number of segments accepted by use(segment_index) that the ray from p towards +x crosses
  // (half-open in y, so a vertex on the ray counts once), each counted once: walks the cells of
  // p's row to the right. Odd for a point inside a region bounded by the accepted segments.
  template <class Use>
  int ray_crossings(Vec2 p, Use&& use) const {
    if (segments_.empty()) return 0;
    const int y = cell_y(p.y);
    int count = 0;
    for (int x = cell_x(p.x); x < nx_; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const GridSegment& g = segments_[cell_items_[k]];
        if ((g.a.y > p.y) == (g.b.y > p.y)) continue;
        const double xc = g.a.x + (p.y - g.a.y) * (g.b.x - g.a.x) / (g.b.y - g.a.y);
        if (xc <= p.x || cell_x(xc) != x) continue;  // left of p, or counted in its own cell
        if (use(static_cast<int>(cell_items_[k]))) ++count;
      }
    }
    return count;
  }

  // Index of the cell holding p (clamped), and whether a cell holds no segment.
  std::size_t cell_of(Vec2 p) const { return static_cast<std::size_t>(cell_y(p.y)) * nx_ + cell_x(p.x); }
  bool cell_empty(std::size_t c) const { return cell_start_[c] == cell_start_[c + 1]; }
  std::size_t cell_count() const { return static_cast<std::size_t>(nx_) * ny_; }

 private:
  int cell_x(double x) const { return clamp_cell((x - origin_.x) / cell_, nx_); }
  int cell_y(double y) const { return clamp_cell((y - origin_.y) / cell_, ny_); }

  std::vector<GridSegment> segments_;
  Vec2 origin_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // nx*ny + 1
  std::vector<std::uint32_t> cell_items_;
};

// Points in square cells over a fixed box, for "is there a node within r of p" queries. Points
// outside the box are clamped into the border cells (still found, only slower).
// Memory layout for the deployment's one query per new point (at 1M triangles: 2.4M cells, 0.5M
// points): the cell heads are stored in 4 x 4 tiles, so the 3 x 3 to 4 x 4 cells of a query share
// one or two cache lines instead of one line per cell row, and each point is one record (position,
// tag, next), so a candidate costs one memory access, not three.
class PointGrid {
 public:
  PointGrid(BoundingBox box, double cell_size, std::size_t expected_points = 0);

  // Adds p with a tag (e.g. the node's origin) and returns its index.
  int add(Vec2 p, int tag = 0);
  std::size_t size() const { return items_.size(); }
  Vec2 point(int i) const { return items_[i].p; }
  int tag(int i) const { return items_[i].tag; }

  // True when some point q with dist(p, q) < radius(tag(q)) exists; radius_of_tag(tag) gives the
  // rejection radius for points of that tag, max_radius bounds it.
  template <class RadiusOfTag>
  bool any_within(Vec2 p, double max_radius, RadiusOfTag&& radius_of_tag) const {
    const int x0 = cell_x(p.x - max_radius), x1 = cell_x(p.x + max_radius);
    const int y0 = cell_y(p.y - max_radius), y1 = cell_y(p.y + max_radius);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int k = head_[slot(x, y)]; k >= 0;) {
          const Item& q = items_[k];
          const double r = radius_of_tag(q.tag);
          const Vec2 d = q.p - p;
          if (d.x * d.x + d.y * d.y < r * r) return true;
          k = q.next;
        }
    return false;
  }
  bool any_within(Vec2 p, double radius) const {
    return any_within(p, radius, [radius](int) { return radius; });
  }

 private:
  static constexpr int tile_bits = 2;  // 4 x 4 cells of 4-byte heads: one 64-byte cache line
  static constexpr int tile_mask = (1 << tile_bits) - 1;
  struct Item {
    Vec2 p;
    int tag = 0;
    int next = -1;  // next point in the same cell, -1 at the end
  };

  int cell_x(double x) const { return clamp_cell((x - origin_.x) / cell_, nx_); }
  int cell_y(double y) const { return clamp_cell((y - origin_.y) / cell_, ny_); }
  std::size_t slot(int x, int y) const {
    const std::size_t tile = static_cast<std::size_t>(y >> tile_bits) * tiles_x_ + static_cast<std::size_t>(x >> tile_bits);
    return (tile << (2 * tile_bits)) | static_cast<std::size_t>(((y & tile_mask) << tile_bits) | (x & tile_mask));
  }

  Vec2 origin_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::size_t tiles_x_ = 1;
  std::vector<int> head_;  // per cell slot (tiled), first point or -1
  std::vector<Item> items_;
};

}  // namespace offsetmesh::mesh2d
