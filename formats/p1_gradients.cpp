#include "formats/p1_gradients.hpp"

namespace offsetmesh {

std::vector<Vec2> element_gradients(const Grid& grid, std::span<const double> T) {
  std::vector<Vec2> grad(grid.triangles.size());
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const Triangle& t = grid.triangles[k];
    const Vec2 a = grid.nodes[t[0]], b = grid.nodes[t[1]], c = grid.nodes[t[2]];
    const double twice_area = orient2d(a, b, c);
    if (twice_area == 0) continue;  // degenerate: no gradient defined, contributes nothing
    // grad T = sum_i T_i grad(phi_i), grad(phi_i) = the opposite edge, taken counter-clockwise
    // and turned +90 degrees (towards vertex i), over 2 |K|.
    const Vec2 g = perp_left(c - b) * T[t[0]] + perp_left(a - c) * T[t[1]] + perp_left(b - a) * T[t[2]];
    grad[k] = g / twice_area;
  }
  return grad;
}

std::vector<Vec2> recovered_gradients(const Grid& grid, std::span<const double> T) {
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

}  // namespace offsetmesh
