// The size rules: the paper's gradient criterion with its own numbers, clamping, gradation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "libcommon/error.hpp"
#include "tests/tools/assess/structured_grid.hpp"
#include "tools/assess/assessment.hpp"
#include "tools/assess/grid_fields.hpp"
#include "tools/assess/gradient_size.hpp"
#include "tools/assess/size_gradation.hpp"

namespace offsetmesh::assess {
namespace {

using test::nodal_values;
using test::structured_grid;

// The paper: range 0-100, R = 20 -> dT* = 5; across an element of size 1 the temperature drops by
// 10, so the physics size there is half the current one.
TEST(GradientSize, PaperExampleHalvesTheSizeWhereTenDegreesDropAcrossAnElement) {
  const Grid grid = structured_grid(10, 4, 10.0, 4.0);  // cells 1 x 1
  const auto T = nodal_values(grid, [](double x, double) { return 100.0 - 10.0 * x; });
  EXPECT_DOUBLE_EQ(target_value_change(T, 20), 5.0);

  for (double change : element_value_change(grid, T)) EXPECT_NEAR(change, 10.0, 1e-12);
  const auto grad = recovered_gradients(grid, T);
  for (const Vec2& g : grad) {
    EXPECT_NEAR(g.x, -10.0, 1e-12);
    EXPECT_NEAR(g.y, 0.0, 1e-12);
  }
  SizeLimits limits{0.001, 100.0, 0.0};
  for (double h : gradient_size(grad, 5.0, limits)) EXPECT_NEAR(h, 0.5, 1e-12);

  // The same through the whole stage computation (gradients recovered there, gradation on).
  Solution solution;
  solution.node_count = grid.nodes.size();
  solution.steps.push_back({0.0, T, {}});
  SystemFile system;
  system.physics_resolution = 20;
  const AssessResult result = assess_solution(grid, solution, system, std::nullopt, AssessOptions{});
  EXPECT_FALSE(result.converged);  // first iteration
  EXPECT_FALSE(result.size_change.has_value());
  EXPECT_DOUBLE_EQ(result.target_change, 5.0);
  EXPECT_NEAR(result.dT.mean, 10.0, 1e-12);
  EXPECT_NEAR(result.dT.p95, 10.0, 1e-12);
  EXPECT_NEAR(result.dT.cv, 0.0, 1e-9);
  for (double h : result.density.h) EXPECT_NEAR(h, 0.5, 1e-12);
}

TEST(GradientSize, SizeIsInverselyProportionalToTheGradient) {
  SizeLimits limits{1e-6, 1e6, 0.0};
  const auto h = gradient_size({{1, 0}, {0, 2}, {3, 4}}, 0.1, limits);
  EXPECT_NEAR(h[0], 0.1, 1e-15);
  EXPECT_NEAR(h[1], 0.05, 1e-15);
  EXPECT_NEAR(h[2], 0.02, 1e-15);
}

TEST(GradientSize, ClampsToTheMinimumAndMaximum) {
  SizeLimits limits{0.01, 0.25, 0.0};
  const auto h = gradient_size({{1e6, 0}, {0, 0}, {1e-9, 0}, {1, 0}}, 0.1, limits);
  EXPECT_DOUBLE_EQ(h[0], 0.01);   // singular gradient: the minimum
  EXPECT_DOUBLE_EQ(h[1], 0.25);   // flat: the maximum
  EXPECT_DOUBLE_EQ(h[2], 0.25);
  EXPECT_NEAR(h[3], 0.1, 1e-15);  // inside the bounds: untouched
}

TEST(SizeLimitsDefaults, ScaleWithTheDomainAndRejectNonsense) {
  const SizeLimits d = resolve_size_limits(8.0, std::nullopt, std::nullopt, std::nullopt);
  EXPECT_DOUBLE_EQ(d.min_size, 8.0 * default_min_size_fraction);
  EXPECT_DOUBLE_EQ(d.max_size, 8.0 * default_max_size_fraction);
  EXPECT_DOUBLE_EQ(d.gradation, default_gradation);
  // An explicit minimum above the default maximum carries the maximum along.
  EXPECT_DOUBLE_EQ(resolve_size_limits(8.0, 5.0, std::nullopt, std::nullopt).max_size, 5.0);
  EXPECT_THROW(resolve_size_limits(8.0, 2.0, 1.0, std::nullopt), InputError);
  EXPECT_THROW(resolve_size_limits(8.0, std::nullopt, std::nullopt, -1.0), InputError);
  EXPECT_THROW(target_value_change({0.0, 1.0}, 0), InputError);
}

TEST(Gradation, BoundsTheRatioOfNeighboursAndOnlyShrinks) {
  const Grid grid = structured_grid(40, 40, 1.0, 1.0);
  const double g = 0.3;
  std::vector<double> h(grid.nodes.size(), 0.25);
  h[20 * 41 + 20] = 0.001;  // one tiny size in the middle
  h[0] = 0.002;             // and one in a corner
  const auto before = h;
  limit_gradation(grid.nodes, grid.triangles, h, g);
  for (std::size_t i = 0; i < h.size(); ++i) EXPECT_LE(h[i], before[i] + 1e-15);
  EXPECT_DOUBLE_EQ(h[20 * 41 + 20], 0.001);
  double worst_ratio = 1;
  for (const auto& e : unique_edges(grid)) {
    const double d = distance(grid.nodes[e[0]], grid.nodes[e[1]]);
    EXPECT_LE(std::fabs(h[e[0]] - h[e[1]]), g * d * (1 + 1e-12));
    const double lo = std::min(h[e[0]], h[e[1]]), hi = std::max(h[e[0]], h[e[1]]);
    worst_ratio = std::max(worst_ratio, hi / lo);
  }
  // Next to the tiny size the ratio is at most 1 + g d / h_min; the bound actually bites there.
  EXPECT_LE(worst_ratio, 1 + g * std::sqrt(2.0) / 40 / 0.001 + 1e-9);
  EXPECT_GT(worst_ratio, 2.0);
  // The growth is by distance: one cell away h = 0.001 + g / 40.
  EXPECT_NEAR(h[20 * 41 + 21], 0.001 + g / 40, 1e-12);
  // Far away the field is back at its own value.
  EXPECT_DOUBLE_EQ(h[40 * 41 + 0], 0.25);
}

}  // namespace
}  // namespace offsetmesh::assess
