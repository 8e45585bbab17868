// A uniform grid over a set of segments: each cell lists the segments whose bounding box overlaps
// it. Used for the crossing checks and the ray-casting point location, so that neither scans all
// pairs of segments. The cell size is about the mean segment length, capped so that the grid has
// at most ~4 cells per segment.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::pre_process {

class SegmentGrid {
 public:
  // segments[i] = (index of a, index of b) into points. Both vectors must outlive the grid.
  SegmentGrid(const std::vector<Vec2>& points, const std::vector<std::pair<int, int>>& segments);

  int columns() const { return columns_; }
  int rows() const { return rows_; }
  int column_of(double x) const;  // clamped to [0, columns)
  int row_of(double y) const;     // clamped to [0, rows)
  double cell_min_x(int column) const { return origin_.x + column * cell_; }
  double cell_size() const { return cell_; }

  // Segment indices overlapping cell (column, row).
  const int* cell_begin(int column, int row) const { return &items_[offsets_[index(column, row)]]; }
  const int* cell_end(int column, int row) const { return &items_[offsets_[index(column, row) + 1]]; }

  // Calls visit(i, j), i < j, once for every pair of segments whose bounding boxes overlap (each
  // pair is reported in exactly one cell: the one holding the low corner of the boxes' overlap).
  template <class Visit>
  void for_each_candidate_pair(Visit&& visit) const;

  // Segment indices whose cells cover the box [lo, hi] (may repeat).
  template <class Visit>
  void for_each_in_box(Vec2 lo, Vec2 hi, Visit&& visit) const;

 private:
  int index(int column, int row) const { return row * columns_ + column; }
  BoundingBox segment_box(int i) const;

  const std::vector<Vec2>& points_;
  const std::vector<std::pair<int, int>>& segments_;
  Vec2 origin_;
  double cell_ = 1;
  int columns_ = 1, rows_ = 1;
  std::vector<int> offsets_;  // CSR: cell -> [offsets_[c], offsets_[c+1]) in items_
  std::vector<int> items_;
  std::vector<BoundingBox> boxes_;  // segment_box(i), computed once
};

template <class Visit>
void SegmentGrid::for_each_candidate_pair(Visit&& visit) const {
  // Within a cell: sweep the boxes in order of their low x, so that only pairs overlapping in x are
  // looked at (a cell along a dense curve holds hundreds of segments, and all its pairs would be
  // quadratic). The pairs found are then visited in (i, j) order, as a plain double loop would.
  std::vector<int> order;
  std::vector<std::pair<int, int>> found;
  for (int row = 0; row < rows_; ++row)
    for (int column = 0; column < columns_; ++column) {
      const int* b = cell_begin(column, row);
      const int* e = cell_end(column, row);
      if (e - b < 2) continue;
      order.assign(b, e);
      std::sort(order.begin(), order.end(), [&](int p, int q) {
        return boxes_[p].min.x < boxes_[q].min.x || (boxes_[p].min.x == boxes_[q].min.x && p < q);
      });
      found.clear();
      for (std::size_t a = 0; a < order.size(); ++a) {
        const BoundingBox& bp = boxes_[order[a]];
        for (std::size_t c = a + 1; c < order.size(); ++c) {
          const BoundingBox& bq = boxes_[order[c]];
          if (bq.min.x > bp.max.x) break;
          if (bp.max.y < bq.min.y || bq.max.y < bp.min.y) continue;
          const double low_x = bp.min.x > bq.min.x ? bp.min.x : bq.min.x;
          const double low_y = bp.min.y > bq.min.y ? bp.min.y : bq.min.y;
          if (column_of(low_x) != column || row_of(low_y) != row) continue;
          found.emplace_back(std::min(order[a], order[c]), std::max(order[a], order[c]));
        }
      }
      std::sort(found.begin(), found.end());
      for (const auto& [i, j] : found) visit(i, j);
    }
}

template <class Visit>
void SegmentGrid::for_each_in_box(Vec2 lo, Vec2 hi, Visit&& visit) const {
  const int c0 = column_of(lo.x), c1 = column_of(hi.x), r0 = row_of(lo.y), r1 = row_of(hi.y);
  for (int row = r0; row <= r1; ++row)
    for (int column = c0; column <= c1; ++column)
      for (const int* p = cell_begin(column, row); p != cell_end(column, row); ++p) visit(*p);
}

}  // namespace offsetmesh::pre_process
