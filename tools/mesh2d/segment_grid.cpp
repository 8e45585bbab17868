#include "tools/mesh2d/segment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace offsetmesh::mesh2d {

namespace {
// A grid never has more than this many cells per item (memory bound for very long segments).
constexpr double max_cells_per_item = 4.0;
// Crossing parameters this close to a segment end count as touching, not crossing.
constexpr double crossing_end_tolerance = 1e-12;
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

SegmentGrid::SegmentGrid(std::vector<GridSegment> segments, double cell_size) : segments_(std::move(segments)) {
  if (segments_.empty()) {
    cell_start_.assign(2, 0);
    return;
  }
  BoundingBox box;
  double total_length = 0;
  for (const GridSegment& s : segments_) {
    box.add(s.a);
    box.add(s.b);
    const Vec2 d = s.b - s.a;
    total_length += std::sqrt(d.x * d.x + d.y * d.y);  // for the cell size only: no need for hypot's care
  }
  const double n = static_cast<double>(segments_.size());
  double cell = cell_size > 0 ? cell_size : total_length / n;
  const double extent = std::max(box.largest_extent(), 1e-300);
  // Bound the cell count: (w/cell)(h/cell) <= max_cells_per_item * n.
  const double min_cell = std::sqrt(std::max(box.width(), extent * 1e-9) * std::max(box.height(), extent * 1e-9) /
                                    (max_cells_per_item * n));
  cell = std::max({cell, min_cell, extent * 1e-9});
  cell_ = cell;
  origin_ = box.min;
  nx_ = std::max(1, static_cast<int>(std::ceil(box.width() / cell)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil(box.height() / cell)) + 1);
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  cell_start_.assign(cells + 1, 0);
  // Two passes: count, then fill (counting sort into CSR).
  for (const GridSegment& s : segments_) {
    const int x0 = cell_x(std::min(s.a.x, s.b.x)), x1 = cell_x(std::max(s.a.x, s.b.x));
    const int y0 = cell_y(std::min(s.a.y, s.b.y)), y1 = cell_y(std::max(s.a.y, s.b.y));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++cell_start_[static_cast<std::size_t>(y) * nx_ + x + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(cell_start_[cells]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const GridSegment& s = segments_[i];
    const int x0 = cell_x(std::min(s.a.x, s.b.x)), x1 = cell_x(std::max(s.a.x, s.b.x));
    const int y0 = cell_y(std::min(s.a.y, s.b.y)), y1 = cell_y(std::max(s.a.y, s.b.y));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cell_items_[fill[static_cast<std::size_t>(y) * nx_ + x]++] = static_cast<std::uint32_t>(i);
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
    if (i > j) {
      std::swap(i, j);
      std::swap(ts, tu);
    }
    SegmentCrossing x;
    x.first = i;
    x.second = j;
    x.t_first = ts;
    x.t_second = tu;
    const GridSegment& f = segments_[i];
    x.point = f.a + (f.b - f.a) * ts;
    out.push_back(x);
  });
  std::sort(out.begin(), out.end(), [](const SegmentCrossing& l, const SegmentCrossing& r) {
    return l.first != r.first ? l.first < r.first : l.second < r.second;
  });
  return out;
}

PointGrid::PointGrid(BoundingBox box, double cell_size, std::size_t expected_points) {
  if (box.empty()) box.add({0, 0});
  const double extent = std::max(box.largest_extent(), 1e-300);
  // At most ~4M cells whatever the requested size (16 MiB of heads).
  constexpr double max_cells = 4.0e6;
  double cell = std::max(cell_size, extent * 1e-9);
  const double w = std::max(box.width(), extent * 1e-9), h = std::max(box.height(), extent * 1e-9);
  cell = std::max(cell, std::sqrt(w * h / max_cells));
  cell_ = cell;
  origin_ = box.min;
  nx_ = std::max(1, static_cast<int>(std::ceil(w / cell)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil(h / cell)) + 1);
  tiles_x_ = (static_cast<std::size_t>(nx_) + tile_mask) >> tile_bits;
  const std::size_t tiles_y = (static_cast<std::size_t>(ny_) + tile_mask) >> tile_bits;
  head_.assign((tiles_x_ * tiles_y) << (2 * tile_bits), -1);
  items_.reserve(expected_points);
}


int PointGrid::add(Vec2 p, int tag) {
  const int i = static_cast<int>(items_.size());
  const std::size_t c = slot(cell_x(p.x), cell_y(p.y));
  items_.push_back({p, tag, head_[c]});
  head_[c] = i;
  return i;
}

}  // namespace offsetmesh::mesh2d
