// Small structured grids and fields for the assess tests: an nx x ny rectangle of cells, each cut
// into two counter-clockwise triangles.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::assess::test {

// Rectangle [x0, x0 + width] x [y0, y0 + height]; `alternate` flips the diagonal in a checkerboard.
inline Grid structured_grid(int nx, int ny, double width = 1.0, double height = 1.0, double x0 = 0.0,
                            double y0 = 0.0, bool alternate = false) {
  Grid grid;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) grid.nodes.push_back({x0 + width * i / nx, y0 + height * j / ny});
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (alternate && (i + j) % 2 == 1) {
        grid.triangles.push_back({a, b, d});
        grid.triangles.push_back({b, c, d});
      } else {
        grid.triangles.push_back({a, b, c});
        grid.triangles.push_back({a, c, d});
      }
    }
  grid.triangle_material.assign(grid.triangles.size(), 1);
  grid.triangle_region.assign(grid.triangles.size(), 1);
  grid.materials = {{1, "solid"}};
  grid.regions = {{1, "solid"}};
  for (int i = 0; i < nx; ++i) {
    grid.boundary_edges.push_back({id(i, 0), id(i + 1, 0), 1});
    grid.boundary_edges.push_back({id(i + 1, ny), id(i, ny), 1});
  }
  for (int j = 0; j < ny; ++j) {
    grid.boundary_edges.push_back({id(nx, j), id(nx, j + 1), 1});
    grid.boundary_edges.push_back({id(0, j + 1), id(0, j), 1});
  }
  grid.groups = {{1, "outer"}};
  return grid;
}

inline std::vector<double> nodal_values(const Grid& grid, const std::function<double(double, double)>& f) {
  std::vector<double> values;
  for (const Vec2& p : grid.nodes) values.push_back(f(p.x, p.y));
  return values;
}

}  // namespace offsetmesh::assess::test
