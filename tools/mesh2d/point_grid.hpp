// A uniform grid over points for the deployment's spacing queries, stored as singly linked cell
// lists in flat arrays: no per-item heap allocation, O(1) expected work per query. (The segment
// grid is libcommon/segment_grid.hpp.)
#pragma once

#include <vector>

#include "libcommon/geometry.hpp"
#include "libcommon/segment_grid.hpp"

namespace offsetmesh::mesh2d {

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
