#include "tools/pre_process/segment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace offsetmesh::pre_process {

namespace {
// At most this many cells per segment: keeps memory linear in the number of segments.
constexpr double max_cells_per_segment = 4.0;
}  // namespace

SegmentGrid::SegmentGrid(const std::vector<Vec2>& points, const std::vector<std::pair<int, int>>& segments)
    : points_(points), segments_(segments) {
  BoundingBox box;
  double total_length = 0;
  for (const auto& [a, b] : segments) {
    box.add(points[a]);
    box.add(points[b]);
    total_length += distance(points[a], points[b]);
  }
  if (segments.empty() || box.empty()) {
    origin_ = {0, 0};
    offsets_.assign(2, 0);
    items_.push_back(-1);  // keep cell_begin() dereferenceable
    return;
  }
  boxes_.resize(segments.size());
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) boxes_[i] = segment_box(i);
  origin_ = box.min;
  const double n = static_cast<double>(segments.size());
  const double extent = std::max(box.largest_extent(), 1e-300);
  cell_ = std::max(total_length / n, extent / std::sqrt(max_cells_per_segment * n));
  if (!(cell_ > 0)) cell_ = extent;
  columns_ = std::max(1, static_cast<int>(std::floor(box.width() / cell_)) + 1);
  rows_ = std::max(1, static_cast<int>(std::floor(box.height() / cell_)) + 1);

  // Two passes: count, then fill (CSR).
  std::vector<int> counts(static_cast<std::size_t>(columns_) * rows_ + 1, 0);
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    const BoundingBox& sb = boxes_[i];
    for (int r = row_of(sb.min.y); r <= row_of(sb.max.y); ++r)
      for (int c = column_of(sb.min.x); c <= column_of(sb.max.x); ++c) ++counts[index(c, r) + 1];
  }
  offsets_.assign(counts.size(), 0);
  for (std::size_t c = 1; c < counts.size(); ++c) offsets_[c] = offsets_[c - 1] + counts[c];
  items_.assign(offsets_.back(), 0);
  std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    const BoundingBox& sb = boxes_[i];
    for (int r = row_of(sb.min.y); r <= row_of(sb.max.y); ++r)
      for (int c = column_of(sb.min.x); c <= column_of(sb.max.x); ++c) items_[fill[index(c, r)]++] = i;
  }
  if (items_.empty()) items_.push_back(-1);  // keep cell_begin() dereferenceable
}

int SegmentGrid::column_of(double x) const {
  const double c = std::floor((x - origin_.x) / cell_);
  return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(columns_ - 1)));
}

int SegmentGrid::row_of(double y) const {
  const double r = std::floor((y - origin_.y) / cell_);
  return static_cast<int>(std::clamp(r, 0.0, static_cast<double>(rows_ - 1)));
}

BoundingBox SegmentGrid::segment_box(int i) const {
  BoundingBox b;
  b.add(points_[segments_[i].first]);
  b.add(points_[segments_[i].second]);
  return b;
}

}  // namespace offsetmesh::pre_process
