#include "libcommon/segment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace offsetmesh {

namespace {
// At most this many cells per segment: keeps memory linear in the number of segments.
constexpr double max_cells_per_segment = 4.0;
// Crossing parameters this close to a segment end count as touching, not crossing.
constexpr double crossing_end_tolerance = 1e-12;

std::vector<GridSegment> indexed_segments(const std::vector<Vec2>& points, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<GridSegment> segs;
  segs.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i)
    segs.push_back({points[pairs[i].first], points[pairs[i].second], 0, static_cast<int>(i)});
  return segs;
}
}  // namespace

bool proper_crossing(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double* ta, double* tb) {
  const double d1 = orient2d(c, d, a), d2 = orient2d(c, d, b);
  if (!((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0))) return false;
  const double d3 = orient2d(a, b, c), d4 = orient2d(a, b, d);
  if (!((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return false;
  const double s = d1 / (d1 - d2);
  const double t = d3 / (d3 - d4);
  if (s <= crossing_end_tolerance || s >= 1 - crossing_end_tolerance) return false;
  if (t <= crossing_end_tolerance || t >= 1 - crossing_end_tolerance) return false;
  if (ta) *ta = s;
  if (tb) *tb = t;
  return true;
}

SegmentGrid::SegmentGrid(std::vector<GridSegment> segments, GridCellRule rule) : segments_(std::move(segments)) {
  build(rule);
}

SegmentGrid::SegmentGrid(const std::vector<Vec2>& points, const std::vector<std::pair<int, int>>& segments,
                         GridCellRule rule)
    : segments_(indexed_segments(points, segments)) {
  build(rule);
}

void SegmentGrid::build(GridCellRule rule) {
  BoundingBox box;
  double total_length = 0;
  for (const GridSegment& s : segments_) {
    box.add(s.a);
    box.add(s.b);
    if (rule == GridCellRule::extent_bound) {
      total_length += distance(s.a, s.b);
    } else {
      const Vec2 d = s.b - s.a;
      total_length += std::sqrt(d.x * d.x + d.y * d.y);  // for the cell size only: no need for hypot's care
    }
  }
  if (segments_.empty() || box.empty()) {
    cell_start_.assign(2, 0);
    return;
  }
  const double n = static_cast<double>(segments_.size());
  const double extent = std::max(box.largest_extent(), 1e-300);
  if (rule == GridCellRule::extent_bound) {
    cell_ = std::max(total_length / n, extent / std::sqrt(max_cells_per_segment * n));
    if (!(cell_ > 0)) cell_ = extent;
    nx_ = std::max(1, static_cast<int>(std::floor(box.width() / cell_)) + 1);
    ny_ = std::max(1, static_cast<int>(std::floor(box.height() / cell_)) + 1);
  } else {
    // Bound the cell count: (w/cell)(h/cell) <= max_cells_per_segment * n.
    const double min_cell = std::sqrt(std::max(box.width(), extent * 1e-9) * std::max(box.height(), extent * 1e-9) /
                                      (max_cells_per_segment * n));
    cell_ = std::max({total_length / n, min_cell, extent * 1e-9});
    nx_ = std::max(1, static_cast<int>(std::ceil(box.width() / cell_)) + 1);
    ny_ = std::max(1, static_cast<int>(std::ceil(box.height() / cell_)) + 1);
  }
  origin_ = box.min;
  const std::size_t cells = cell_count();
  cell_start_.assign(cells + 1, 0);
  // Two passes: count, then fill (counting sort into CSR), so each cell lists its segments in
  // increasing index.
  for (const GridSegment& s : segments_) {
    const int x0 = low_column(s), x1 = column_of(std::max(s.a.x, s.b.x));
    const int y0 = low_row(s), y1 = row_of(std::max(s.a.y, s.b.y));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++cell_start_[static_cast<std::size_t>(y) * nx_ + x + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(cell_start_[cells]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const GridSegment& s = segments_[i];
    const int x0 = low_column(s), x1 = column_of(std::max(s.a.x, s.b.x));
    const int y0 = low_row(s), y1 = row_of(std::max(s.a.y, s.b.y));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cell_items_[fill[static_cast<std::size_t>(y) * nx_ + x]++] = static_cast<int>(i);
  }
}

std::vector<SegmentCrossing> SegmentGrid::crossings(
    const std::function<bool(const GridSegment&, const GridSegment&)>& skip) const {
  std::vector<SegmentCrossing> out;
  for_each_candidate_pair([&](int i, int j) {
    const GridSegment &s = segments_[i], &u = segments_[j];
    if (skip && skip(s, u)) return;
    double ts = 0, tu = 0;
    if (!proper_crossing(s.a, s.b, u.a, u.b, &ts, &tu)) return;
    SegmentCrossing x;
    x.first = i;
    x.second = j;
    x.t_first = ts;
    x.t_second = tu;
    x.point = s.a + (s.b - s.a) * ts;
    out.push_back(x);
  });
  std::sort(out.begin(), out.end(), [](const SegmentCrossing& l, const SegmentCrossing& r) {
    return l.first != r.first ? l.first < r.first : l.second < r.second;
  });
  return out;
}

}  // namespace offsetmesh
