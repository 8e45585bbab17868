#include "tools/mesh2d/point_grid.hpp"

#include <algorithm>
#include <cmath>

namespace offsetmesh::mesh2d {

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
