#include "tools/fem2d/gradient_recovery.hpp"

namespace offsetmesh::fem2d {

std::vector<Vec2> element_gradients(const Grid& grid, const Vector& T) {
  std::vector<Vec2> g(grid.triangles.size());
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const Triangle& t = grid.triangles[e];
    const Vec2 p0 = grid.nodes[t[0]], p1 = grid.nodes[t[1]], p2 = grid.nodes[t[2]];
    const double a2 = orient2d(p0, p1, p2);
    const double gx = (p1.y - p2.y) * T[t[0]] + (p2.y - p0.y) * T[t[1]] + (p0.y - p1.y) * T[t[2]];
    const double gy = (p2.x - p1.x) * T[t[0]] + (p0.x - p2.x) * T[t[1]] + (p1.x - p0.x) * T[t[2]];
    g[e] = {gx / a2, gy / a2};
  }
  return g;
}

std::vector<Vec2> recover_gradients(const Grid& grid, const Vector& T) {
  // Area-weighted: a triangle adds (its gradient) * area = (2A gradient) / 2 to each corner, so
  // the element gradients are not divided by their areas first; one pass over the triangles.
  std::vector<Vec2> sum(grid.nodes.size());
  std::vector<double> weight(grid.nodes.size(), 0.0);
  for (const Triangle& t : grid.triangles) {
    const Vec2 p0 = grid.nodes[t[0]], p1 = grid.nodes[t[1]], p2 = grid.nodes[t[2]];
    const double area = 0.5 * orient2d(p0, p1, p2);
    const double gx = 0.5 * ((p1.y - p2.y) * T[t[0]] + (p2.y - p0.y) * T[t[1]] + (p0.y - p1.y) * T[t[2]]);
    const double gy = 0.5 * ((p2.x - p1.x) * T[t[0]] + (p0.x - p2.x) * T[t[1]] + (p1.x - p0.x) * T[t[2]]);
    for (int v : t) {
      sum[v].x += gx;
      sum[v].y += gy;
      weight[v] += area;
    }
  }
  for (std::size_t i = 0; i < sum.size(); ++i)
    if (weight[i] > 0) sum[i] = sum[i] / weight[i];
  return sum;
}

}  // namespace offsetmesh::fem2d
