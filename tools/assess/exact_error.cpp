#include "tools/assess/exact_error.hpp"

#include <cmath>

#include "libcommon/error.hpp"
#include "libcommon/expression.hpp"
#include "tools/assess/grid_fields.hpp"

namespace offsetmesh::assess {

namespace {

// Dunavant's degree-4 rule: barycentric points (a, b, b) with weights summing to 1.
struct QuadPoint {
  double l0, l1, l2, w;
};
constexpr double a1 = 0.108103018168070, b1 = 0.445948490915965, w1 = 0.223381589678011;
constexpr double a2 = 0.816847572980459, b2 = 0.091576213509771, w2 = 0.109951743655322;
constexpr QuadPoint dunavant4[6] = {{a1, b1, b1, w1}, {b1, a1, b1, w1}, {b1, b1, a1, w1},
                                    {a2, b2, b2, w2}, {b2, a2, b2, w2}, {b2, b2, a2, w2}};

}  // namespace

ExactError exact_energy_error(const Grid& grid, const std::vector<double>& T, const std::string& expression,
                              double time, const std::string& where) {
  const Expression exact(expression, where + ": exact solution");
  auto eval = [&](Vec2 p) { return exact(p.x, p.y, time); };
  const double step = exact_gradient_step_fraction * std::max(grid_extent(grid), 1e-300);
  const auto grad_h = element_gradients(grid, T);
  const auto areas = triangle_areas(grid);

  ExactError result;
  double err_sq = 0, exact_sq = 0;
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const Triangle& tri = grid.triangles[k];
    const Vec2 A = grid.nodes[tri[0]], B = grid.nodes[tri[1]], C = grid.nodes[tri[2]];
    for (const QuadPoint& q : dunavant4) {
      const Vec2 p = A * q.l0 + B * q.l1 + C * q.l2;
      const Vec2 g{(eval({p.x + step, p.y}) - eval({p.x - step, p.y})) / (2 * step),
                   (eval({p.x, p.y + step}) - eval({p.x, p.y - step})) / (2 * step)};
      const Vec2 e = g - grad_h[k];
      const double w = q.w * std::fabs(areas[k]);
      err_sq += w * dot(e, e);
      exact_sq += w * dot(g, g);
    }
  }
  result.energy = std::sqrt(err_sq);
  result.exact_energy = std::sqrt(exact_sq);
  return result;
}

}  // namespace offsetmesh::assess
