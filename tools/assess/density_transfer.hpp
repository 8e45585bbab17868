// Interpolating a P1 field given on one triangulation (the previous iteration's density) at the
// nodes of another (the current grid): barycentric point location through a bucket grid, with the
// nearest triangle's closest point standing in for points outside the old mesh (curved boundaries
// re-discretised, a node a rounding error outside).
#pragma once

#include <vector>

#include "formats/common_types.hpp"
#include "formats/density_file.hpp"
#include "libcommon/geometry.hpp"

namespace offsetmesh::assess {

// Where a point landed: the triangle, the barycentric weights of its three nodes (>= 0, sum 1) and
// the distance from the point to the triangle (0 inside).
struct Location {
  int triangle = -1;
  double weight[3] = {0, 0, 0};
  double distance = 0;
};

// A uniform bucket grid over the triangles' bounding boxes, about one triangle per cell; each
// triangle is listed in every cell its bounding box touches.
class TriangleLocator {
 public:
  // nodes and triangles must outlive the locator. Throws InputError when there are no triangles.
  TriangleLocator(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles);

  // The triangle containing p (barycentric tolerance inside_tolerance), or else the triangle
  // nearest to p with the weights of its closest point. Cost: O(1) inside, O(cells within the
  // distance) outside.
  Location locate(Vec2 p) const;

 private:
  int cell_index(int ix, int iy) const { return iy * nx_ + ix; }
  int clamp_x(double x) const;
  int clamp_y(double y) const;

  const std::vector<Vec2>& nodes_;
  const std::vector<Triangle>& triangles_;
  BoundingBox box_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_offset_;    // nx*ny + 1
  std::vector<int> cell_triangle_;  // triangles per cell
};

// The tolerance under which a point counts as inside a triangle
// (relative to the triangle: weights >= -inside_tolerance).
inline constexpr double inside_tolerance = 1e-10;

// The previous density's h at each of `points` (#points), interpolated linearly.
std::vector<double> transfer_density(const DensityField& previous, const std::vector<Vec2>& points);

}  // namespace offsetmesh::assess
