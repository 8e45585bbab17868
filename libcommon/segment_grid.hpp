// A uniform grid over a set of segments, stored as flat arrays (CSR cells: no per-item heap
// allocation): each cell lists, in increasing index, the segments whose bounding box overlaps it.
// Used for the crossing checks, nearest-segment and ray-casting queries, so that none of them scans
// all pairs of segments. The cell size follows one of two rules (GridCellRule), both about the mean
// segment length and bounded so that the grid has at most ~4 cells per segment.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh {

// Cell index of a coordinate already in cell units: clamped to [0, n), 0 for NaN.
inline int clamp_cell(double v, int n) {
  if (!(v >= 0)) return 0;
  if (v >= n) return n - 1;
  return static_cast<int>(v);
}

// A segment with two tags that the grid carries along (e.g. which loop it belongs to and its index
// there: it joins points[index] and points[index + 1]).
struct GridSegment {
  Vec2 a, b;
  int loop = 0;
  int index = 0;
};

// A proper crossing of two segments: they cross at one point interior to both.
struct SegmentCrossing {
  int first = 0, second = 0;         // indices into the segment list, first < second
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

// How the grid sizes its square cells, from n segments of total length L in a w x h bounding box
// whose largest extent is e. Both start from the mean length L / n; they bound the cell count
// differently (the cell index of a point does not depend on the rule, only the cell size does).
enum class GridCellRule {
  // max(L / n, e / sqrt(4 n)), L summed with hypot; e when that is not positive. The grid has
  // floor(w / cell) + 1 columns and floor(h / cell) + 1 rows.
  extent_bound,
  // max(L / n, sqrt(w' h' / (4 n)), 1e-9 e) with w' = max(w, 1e-9 e), h' = max(h, 1e-9 e), L summed
  // with sqrt. The grid has ceil(w / cell) + 1 columns and ceil(h / cell) + 1 rows.
  area_bound,
};

class SegmentGrid {
 public:
  explicit SegmentGrid(std::vector<GridSegment> segments, GridCellRule rule = GridCellRule::area_bound);
  // Segment i joins points[segments[i].first] and points[segments[i].second], tagged (0, i).
  SegmentGrid(const std::vector<Vec2>& points, const std::vector<std::pair<int, int>>& segments,
              GridCellRule rule = GridCellRule::extent_bound);

  const std::vector<GridSegment>& segments() const { return segments_; }

  int columns() const { return nx_; }
  int rows() const { return ny_; }
  int column_of(double x) const { return clamp_cell((x - origin_.x) / cell_, nx_); }
  int row_of(double y) const { return clamp_cell((y - origin_.y) / cell_, ny_); }
  double cell_min_x(int column) const { return origin_.x + column * cell_; }
  double cell_size() const { return cell_; }

  // Segment indices overlapping cell (column, row), increasing.
  std::span<const int> cell(int column, int row) const {
    const std::size_t c = static_cast<std::size_t>(row) * nx_ + column;
    return {cell_items_.data() + cell_start_[c], cell_items_.data() + cell_start_[c + 1]};
  }
  // Index of the cell holding p (clamped), and whether a cell holds no segment.
  std::size_t cell_of(Vec2 p) const { return static_cast<std::size_t>(row_of(p.y)) * nx_ + column_of(p.x); }
  bool cell_empty(std::size_t c) const { return cell_start_[c] == cell_start_[c + 1]; }
  std::size_t cell_count() const { return static_cast<std::size_t>(nx_) * ny_; }

  // Every proper crossing between two segments, each reported once, sorted by (first, second).
  // `skip(i, j)` may veto a pair (e.g. neighbours in one loop, or two segments of one loop).
  std::vector<SegmentCrossing> crossings(const std::function<bool(const GridSegment&, const GridSegment&)>& skip = {}) const;

  // Calls visit(i, j), i < j, once for every pair of segments whose cell ranges share a cell: the
  // candidates for any pairwise intersection test. Each pair is reported in the first cell both
  // share (the one holding the low corner of their cell ranges' overlap); the cells are taken row by
  // row, and within a cell the pairs in (i, j) order, as a plain double loop would.
  template <class Visit>
  void for_each_candidate_pair(Visit&& visit) const;

  // The same walk restricted to the pairs whose bounding boxes overlap (closed boxes), in the same
  // order; within a cell the boxes are swept by low x, so that only pairs overlapping in x are
  // looked at (a cell along a dense curve holds hundreds of segments).
  template <class Visit>
  void for_each_overlapping_pair(Visit&& visit) const;

  // Calls visit(segment_index) for every segment whose cells cover the box [lo, hi]; a segment may
  // be visited more than once.
  template <class Visit>
  void for_each_in_box(Vec2 lo, Vec2 hi, Visit&& visit) const;

  // Calls visit(segment_index) for every segment in the cells of p's row from p's cell rightwards
  // (the candidates a ray from p towards +x can cross); a segment may be visited more than once.
  template <class Visit>
  void for_each_right_of(Vec2 p, Visit&& visit) const;

  // Number of segments accepted by use(segment_index) that the ray from p towards +x crosses
  // (half-open in y, so a vertex on the ray counts once), each counted once: walks the cells of
  // p's row to the right. Odd for a point inside a region bounded by the accepted segments.
  template <class Use>
  int ray_crossings(Vec2 p, Use&& use) const;

  // The first crossing of the ray from p towards +x with a segment accepted by use(segment_index)
  // (the same crossings as ray_crossings): its segment (-1: none) and x, and the x of the next
  // crossing in the same cell or the cell after (infinity: none there), so that the caller can
  // tell a clear first crossing from a near tie. Walks the row only up to the first cell holding a
  // crossing, and one more.
  struct RayHit {
    int segment = -1;
    double x = 0, next_x = 0;
  };
  template <class Use>
  RayHit first_ray_crossing(Vec2 p, Use&& use) const;

 private:
  void build(GridCellRule rule);
  int low_column(const GridSegment& s) const { return column_of(std::min(s.a.x, s.b.x)); }
  int low_row(const GridSegment& s) const { return row_of(std::min(s.a.y, s.b.y)); }

  std::vector<GridSegment> segments_;
  Vec2 origin_{0, 0};
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // nx*ny + 1: cell c holds cell_items_[start[c], start[c+1])
  std::vector<int> cell_items_;
};

template <class Visit>
void SegmentGrid::for_each_candidate_pair(Visit&& visit) const {
  const std::size_t cells = cell_count();
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint32_t begin = cell_start_[c], end = cell_start_[c + 1];
    if (end - begin < 2) continue;
    const int cx = static_cast<int>(c % nx_), cy = static_cast<int>(c / nx_);
    for (std::uint32_t p = begin; p < end; ++p) {
      const GridSegment& s = segments_[cell_items_[p]];
      const int sx0 = low_column(s), sy0 = low_row(s);
      for (std::uint32_t q = p + 1; q < end; ++q) {
        const GridSegment& u = segments_[cell_items_[q]];
        if (std::max(sx0, low_column(u)) != cx || std::max(sy0, low_row(u)) != cy) continue;
        visit(cell_items_[p], cell_items_[q]);
      }
    }
  }
}

template <class Visit>
void SegmentGrid::for_each_overlapping_pair(Visit&& visit) const {
  std::vector<BoundingBox> boxes(segments_.size());
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    boxes[i].add(segments_[i].a);
    boxes[i].add(segments_[i].b);
  }
  std::vector<int> order;
  std::vector<std::pair<int, int>> found;
  const std::size_t cells = cell_count();
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint32_t begin = cell_start_[c], end = cell_start_[c + 1];
    if (end - begin < 2) continue;
    const int cx = static_cast<int>(c % nx_), cy = static_cast<int>(c / nx_);
    order.assign(cell_items_.begin() + begin, cell_items_.begin() + end);
    std::sort(order.begin(), order.end(), [&](int p, int q) {
      return boxes[p].min.x < boxes[q].min.x || (boxes[p].min.x == boxes[q].min.x && p < q);
    });
    found.clear();
    for (std::size_t a = 0; a < order.size(); ++a) {
      const BoundingBox& bp = boxes[order[a]];
      for (std::size_t k = a + 1; k < order.size(); ++k) {
        const BoundingBox& bq = boxes[order[k]];
        if (bq.min.x > bp.max.x) break;
        if (bp.max.y < bq.min.y || bq.max.y < bp.min.y) continue;
        const double low_x = bp.min.x > bq.min.x ? bp.min.x : bq.min.x;
        const double low_y = bp.min.y > bq.min.y ? bp.min.y : bq.min.y;
        if (column_of(low_x) != cx || row_of(low_y) != cy) continue;
        found.emplace_back(std::min(order[a], order[k]), std::max(order[a], order[k]));
      }
    }
    std::sort(found.begin(), found.end());
    for (const auto& [i, j] : found) visit(i, j);
  }
}

template <class Visit>
void SegmentGrid::for_each_in_box(Vec2 lo, Vec2 hi, Visit&& visit) const {
  const int x0 = column_of(lo.x), x1 = column_of(hi.x), y0 = row_of(lo.y), y1 = row_of(hi.y);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      for (const int s : cell(x, y)) visit(s);
}

template <class Visit>
void SegmentGrid::for_each_right_of(Vec2 p, Visit&& visit) const {
  const int y = row_of(p.y);
  for (int x = column_of(p.x); x < nx_; ++x)
    for (const int s : cell(x, y)) visit(s);
}

template <class Use>
int SegmentGrid::ray_crossings(Vec2 p, Use&& use) const {
  const int y = row_of(p.y);
  int count = 0;
  for (int x = column_of(p.x); x < nx_; ++x)
    for (const int s : cell(x, y)) {
      const GridSegment& g = segments_[s];
      if ((g.a.y > p.y) == (g.b.y > p.y)) continue;
      const double xc = g.a.x + (p.y - g.a.y) * (g.b.x - g.a.x) / (g.b.y - g.a.y);
      if (xc <= p.x || column_of(xc) != x) continue;  // left of p, or counted in its own cell
      if (use(s)) ++count;
    }
  return count;
}

template <class Use>
SegmentGrid::RayHit SegmentGrid::first_ray_crossing(Vec2 p, Use&& use) const {
  RayHit hit;
  hit.x = hit.next_x = std::numeric_limits<double>::infinity();
  const int y = row_of(p.y);
  for (int x = column_of(p.x), last = nx_ - 1; x <= last; ++x) {
    for (const int s : cell(x, y)) {
      const GridSegment& g = segments_[s];
      if ((g.a.y > p.y) == (g.b.y > p.y)) continue;
      const double xc = g.a.x + (p.y - g.a.y) * (g.b.x - g.a.x) / (g.b.y - g.a.y);
      if (xc <= p.x || column_of(xc) != x || !use(s)) continue;  // left of p, or found in its own cell
      if (xc < hit.x) {
        hit.next_x = hit.x;
        hit.x = xc;
        hit.segment = s;
      } else {
        hit.next_x = std::min(hit.next_x, xc);
      }
    }
    if (hit.segment >= 0 && last == nx_ - 1) last = std::min(x + 1, nx_ - 1);  // one cell more, for the next crossing
  }
  return hit;
}

}  // namespace offsetmesh
