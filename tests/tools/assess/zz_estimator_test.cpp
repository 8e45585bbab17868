// The Zienkiewicz-Zhu criterion: zero error for a linear field (where the gradient rule still
// refines), an estimate that tracks the true energy error of a quadratic field and converges at
// O(h), and sizes that deliver the requested node count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/tools/assess/structured_grid.hpp"
#include "tools/assess/exact_error.hpp"
#include "tools/assess/gradient_size.hpp"
#include "tools/assess/grid_fields.hpp"
#include "tools/assess/zz_estimator.hpp"

namespace offsetmesh::assess {
namespace {

using test::nodal_values;
using test::structured_grid;

// || grad(u - I_h u) || for u = x^2 + y^2: the integrand is quadratic, so the edge-midpoint rule
// is exact.
double true_energy_error_of_paraboloid(const Grid& grid, const std::vector<double>& T) {
  const auto grad = element_gradients(grid, T);
  const auto areas = triangle_areas(grid);
  double sum = 0;
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const auto& t = grid.triangles[k];
    for (int e = 0; e < 3; ++e) {
      const Vec2 m = (grid.nodes[t[e]] + grid.nodes[t[(e + 1) % 3]]) * 0.5;
      const Vec2 d = Vec2{2 * m.x, 2 * m.y} - grad[k];
      sum += areas[k] / 3.0 * dot(d, d);
    }
  }
  return std::sqrt(sum);
}

// Node count a size field asks for: integral of 1 / (area of an equilateral triangle of edge h),
// halved (two triangles per node).
double implied_nodes(const Grid& grid, const std::vector<double>& h) {
  const auto areas = triangle_areas(grid);
  double triangles = 0;
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    double density = 0;
    for (int v : grid.triangles[k]) density += 1.0 / (h[v] * h[v]) / 3.0;
    triangles += areas[k] * density / (std::sqrt(3.0) / 4.0);
  }
  return triangles / triangles_per_node;
}

TEST(ZzEstimator, LinearFieldHasNoErrorAndGetsTheMaximumSize) {
  const Grid grid = structured_grid(12, 9, 3.0, 2.0, -1.0, 0.5, true);
  const auto T = nodal_values(grid, [](double x, double y) { return 40.0 * x - 25.0 * y + 3.0; });
  const ZzEstimate estimate = zz_estimate(grid, T);
  EXPECT_LT(estimate.total, 1e-10 * estimate.gradient_norm);
  const SizeLimits limits{0.003, 0.75, 0.5};
  for (double h : zz_size(grid, estimate, ZzTarget{std::nullopt, 500}, limits)) EXPECT_DOUBLE_EQ(h, 0.75);
  for (double h : zz_size(grid, estimate, ZzTarget{0.01, std::nullopt}, limits)) EXPECT_DOUBLE_EQ(h, 0.75);
  // The gradient rule refines the same field, because it is steep.
  const auto grad = recovered_gradients(grid, T);
  for (double h : gradient_size(grad, target_value_change(T, 20), limits)) EXPECT_LT(h, 0.2);
}

TEST(ZzEstimator, QuadraticFieldEstimateTracksTheTrueErrorAndConvergesAtOrderOne) {
  double previous_eta = 0;
  for (int n : {8, 16, 32}) {
    const Grid grid = structured_grid(n, n, 1.0, 1.0, 0.0, 0.0, true);
    const auto T = nodal_values(grid, [](double x, double y) { return x * x + y * y; });
    const ZzEstimate estimate = zz_estimate(grid, T);
    const double truth = true_energy_error_of_paraboloid(grid, T);
    const double effectivity = estimate.total / truth;
    EXPECT_GT(effectivity, 0.8) << "n = " << n;
    EXPECT_LT(effectivity, 1.3) << "n = " << n;
    // The quadrature-based exact error agrees with the exact midpoint computation.
    const ExactError exact = exact_energy_error(grid, T, "x^2+y^2", 0.0, "test");
    EXPECT_NEAR(exact.energy, truth, 1e-6 * truth);
    if (previous_eta > 0) {
      const double rate = std::log2(previous_eta / estimate.total);
      EXPECT_NEAR(rate, 1.0, 0.1) << "n = " << n;
    }
    previous_eta = estimate.total;
  }
}

TEST(ZzEstimator, SizesDeliverTheTargetNodeCountAndAreEvenForAConstantHessian) {
  const Grid grid = structured_grid(24, 24, 1.0, 1.0, 0.0, 0.0, true);
  const auto T = nodal_values(grid, [](double x, double y) { return x * x + y * y; });
  const ZzEstimate estimate = zz_estimate(grid, T);
  const SizeLimits limits{1e-4, 0.5, 0.0};
  for (long target : {300L, 3000L}) {
    const auto h = zz_size(grid, estimate, ZzTarget{std::nullopt, target}, limits);
    EXPECT_NEAR(implied_nodes(grid, h), static_cast<double>(target), 0.15 * target);
    // Away from the boundary (where the recovery is one-sided) the Hessian is 2 I everywhere:
    // an even size.
    double lo = 1e300, hi = 0;
    for (std::size_t i = 0; i < grid.nodes.size(); ++i) {
      const Vec2 p = grid.nodes[i];
      if (p.x < 0.2 || p.x > 0.8 || p.y < 0.2 || p.y > 0.8) continue;
      lo = std::min(lo, h[i]);
      hi = std::max(hi, h[i]);
    }
    EXPECT_LT(hi / lo, 1.2) << "target " << target;
  }
  // A target error: halving it asks for about 4x the nodes (error ~ 1/sqrt(N) for P1).
  const auto coarse = zz_size(grid, estimate, ZzTarget{0.02, std::nullopt}, limits);
  const auto fine = zz_size(grid, estimate, ZzTarget{0.01, std::nullopt}, limits);
  EXPECT_NEAR(implied_nodes(grid, fine) / implied_nodes(grid, coarse), 4.0, 0.4);
}

TEST(ZzEstimator, InterfacesBetweenMaterialsAreNotErrors) {
  // T piecewise linear with a kink at x = 0.5, where the material changes: P1 on this mesh is
  // exact, and per-material recovery says so.
  Grid grid = structured_grid(10, 6, 1.0, 0.6);
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    double cx = 0;
    for (int v : grid.triangles[k]) cx += grid.nodes[v].x / 3;
    grid.triangle_material[k] = cx < 0.5 ? 1 : 2;
  }
  const auto T = nodal_values(grid, [](double x, double) { return x < 0.5 ? 10 * x : 5 + 1 * (x - 0.5); });
  const ZzEstimate estimate = zz_estimate(grid, T);
  EXPECT_LT(estimate.total, 1e-10 * estimate.gradient_norm);
}

}  // namespace
}  // namespace offsetmesh::assess
