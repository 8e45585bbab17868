// A uniform grid over a set of segments: each cell lists the segments whose bounding box overlaps
// it. Used for the crossing checks and the ray-casting point location, so that neither scans all
// pairs of segments. The cell size is about the mean segment length, capped so that the grid has
// at most ~4 cells per segment.
#pragma once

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
};

template <class Visit>
void SegmentGrid::for_each_candidate_pair(Visit&& visit) const {
  for (int row = 0; row < rows_; ++row)
    for (int column = 0; column < columns_; ++column) {
      const int* b = cell_begin(column, row);
      const int* e = cell_end(column, row);
      for (const int* p = b; p != e; ++p)
        for (const int* q = p + 1; q != e; ++q) {
          const BoundingBox bp = segment_box(*p), bq = segment_box(*q);
          if (bp.max.x < bq.min.x || bq.max.x < bp.min.x || bp.max.y < bq.min.y || bq.max.y < bp.min.y)
            continue;
          const double low_x = bp.min.x > bq.min.x ? bp.min.x : bq.min.x;
          const double low_y = bp.min.y > bq.min.y ? bp.min.y : bq.min.y;
          if (column_of(low_x) != column || row_of(low_y) != row) continue;
          visit(*p < *q ? *p : *q, *p < *q ? *q : *p);
        }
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
