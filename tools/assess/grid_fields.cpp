#include "tools/assess/grid_fields.hpp"

#include <algorithm>
#include <cmath>

namespace offsetmesh::assess {

NodeTriangles node_triangles(const Grid& grid) {
  NodeTriangles adj;
  adj.offset.assign(grid.nodes.size() + 1, 0);
  for (const Triangle& t : grid.triangles)
    for (int v : t) ++adj.offset[v + 1];
  for (std::size_t i = 0; i < grid.nodes.size(); ++i) adj.offset[i + 1] += adj.offset[i];
  adj.triangle.resize(adj.offset.back());
  std::vector<int> fill(adj.offset.begin(), adj.offset.end() - 1);
  for (std::size_t k = 0; k < grid.triangles.size(); ++k)
    for (int v : grid.triangles[k]) adj.triangle[fill[v]++] = static_cast<int>(k);
  return adj;
}

std::vector<std::array<int, 2>> unique_edges(const Grid& grid) {
  // Bucketed by the lower node (a counting sort, linear in the triangles), each bucket's few upper
  // nodes sorted in place: the same sorted list std::sort gave, without sorting 3M pairs.
  const std::size_t n = grid.nodes.size();
  std::vector<int> start(n + 1, 0);
  for (const Triangle& t : grid.triangles)
    for (int e = 0; e < 3; ++e) ++start[std::size_t(std::min(t[e], t[(e + 1) % 3])) + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<int> upper(static_cast<std::size_t>(start[n]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (const Triangle& t : grid.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = std::min(t[e], t[(e + 1) % 3]), b = std::max(t[e], t[(e + 1) % 3]);
      upper[std::size_t(fill[std::size_t(a)]++)] = b;
    }
  std::vector<std::array<int, 2>> edges;
  edges.reserve(upper.size() / 2 + n);
  for (std::size_t a = 0; a < n; ++a) {
    const auto first = upper.begin() + start[a], last = upper.begin() + start[a + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) edges.push_back({int(a), *it});
  }
  return edges;
}

std::vector<double> triangle_areas(const Grid& grid) {
  std::vector<double> areas(grid.triangles.size());
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const Triangle& t = grid.triangles[k];
    areas[k] = 0.5 * orient2d(grid.nodes[t[0]], grid.nodes[t[1]], grid.nodes[t[2]]);
  }
  return areas;
}

std::vector<double> element_value_change(const Grid& grid, const std::vector<double>& T) {
  std::vector<double> change(grid.triangles.size());
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const Triangle& t = grid.triangles[k];
    const auto [lo, hi] = std::minmax({T[t[0]], T[t[1]], T[t[2]]});
    change[k] = hi - lo;
  }
  return change;
}

double equilateral_edge_for_area(double area) { return std::sqrt(4.0 * std::fabs(area) / std::sqrt(3.0)); }

std::vector<double> lumped_node_areas(const Grid& grid, const std::vector<double>& areas) {
  std::vector<double> lumped(grid.nodes.size(), 0.0);
  for (std::size_t k = 0; k < grid.triangles.size(); ++k)
    for (int v : grid.triangles[k]) lumped[v] += std::fabs(areas[k]) / 3.0;
  return lumped;
}

double grid_extent(const Grid& grid) { return bounding_box(grid.nodes).largest_extent(); }

}  // namespace offsetmesh::assess
