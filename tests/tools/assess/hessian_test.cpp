// The recovered Hessian and what is built on it: exact on a quadratic at every node of a perturbed
// mesh (boundary nodes included), convergent on a smooth field; the hessian criterion's node count;
// the anisotropic metric of a steep front (short across it, long along it, at the ratio clamp);
// metric intersection and gradation (the scalar rule when isotropic).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "libcommon/error.hpp"
#include "tests/tools/assess/structured_grid.hpp"
#include "tools/assess/grid_fields.hpp"
#include "tools/assess/hessian_recovery.hpp"
#include "tools/assess/hessian_size.hpp"
#include "tools/assess/size_gradation.hpp"
#include "tools/assess/zz_estimator.hpp"

namespace offsetmesh::assess {
namespace {

using test::nodal_values;
using test::structured_grid;

// The structured grid with every interior node moved by up to 0.3 of a cell (a fixed pseudo-random
// sequence): no symmetry of the grid can make a wrong fit look right.
Grid perturbed_grid(int n) {
  Grid grid = structured_grid(n, n, 1.0, 1.0, 0.0, 0.0, true);
  unsigned state = 12345;
  auto next = [&] {
    state = state * 1103515245u + 12345u;
    return ((state >> 8) & 0xffff) / 65535.0 - 0.5;
  };
  const double h = 1.0 / n;
  for (Vec2& p : grid.nodes)
    if (p.x > 1e-12 && p.x < 1 - 1e-12 && p.y > 1e-12 && p.y < 1 - 1e-12) {
      p.x += 0.6 * h * next();
      p.y += 0.6 * h * next();
    }
  return grid;
}

bool on_boundary(const Vec2& p) { return p.x < 1e-12 || p.x > 1 - 1e-12 || p.y < 1e-12 || p.y > 1 - 1e-12; }

TEST(HessianRecovery, QuadraticIsExactAtInteriorAndBoundaryNodes) {
  const Grid grid = perturbed_grid(9);
  const double a = 3.0, b = -1.5, c = 0.75;
  const auto T = nodal_values(grid, [&](double x, double y) { return a * x * x + b * x * y + c * y * y + 2 * x - y + 4; });
  const auto H = recovered_hessians(grid, T);
  ASSERT_EQ(H.size(), grid.nodes.size());
  int boundary = 0;
  for (std::size_t i = 0; i < H.size(); ++i) {
    boundary += on_boundary(grid.nodes[i]);
    EXPECT_NEAR(H[i].xx, 2 * a, 1e-8) << "node " << i;
    EXPECT_NEAR(H[i].xy, b, 1e-8) << "node " << i;
    EXPECT_NEAR(H[i].yy, 2 * c, 1e-8) << "node " << i;
  }
  EXPECT_EQ(boundary, 36);  // the corners and edges were checked too
}

// u = sin(2x) exp(y): the largest error of the recovered Hessian over all nodes (the boundary
// included) falls at least like h on perturbed grids.
TEST(HessianRecovery, ConvergesOnASmoothField) {
  auto u = [](double x, double y) { return std::sin(2 * x) * std::exp(y); };
  double previous = 0;
  for (int n : {8, 16, 32}) {
    const Grid grid = perturbed_grid(n);
    const auto H = recovered_hessians(grid, nodal_values(grid, u));
    double worst = 0;
    for (std::size_t i = 0; i < H.size(); ++i) {
      const double x = grid.nodes[i].x, y = grid.nodes[i].y;
      const double xx = -4 * std::sin(2 * x) * std::exp(y), xy = 2 * std::cos(2 * x) * std::exp(y),
                   yy = std::sin(2 * x) * std::exp(y);
      worst = std::max({worst, std::fabs(H[i].xx - xx), std::fabs(H[i].xy - xy), std::fabs(H[i].yy - yy)});
    }
    if (previous > 0) {
      EXPECT_LT(worst, 0.6 * previous) << "n = " << n;
    }
    previous = worst;
  }
  EXPECT_LT(previous, 1.0);  // at n = 32 (0.81 measured: 2.8, 1.5, 0.81), against |H| up to 4e
}

// Where the gradient jumps (two materials), each side keeps its own Hessian instead of the kink's.
TEST(HessianRecovery, MaterialsAreFittedSeparately) {
  Grid grid = structured_grid(12, 12, 1.0, 1.0, 0.0, 0.0, true);
  grid.materials = {{1, "left"}, {2, "right"}};
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    double cx = 0;
    for (int v : grid.triangles[k]) cx += grid.nodes[v].x / 3;
    grid.triangle_material[k] = cx < 0.5 ? 1 : 2;
  }
  // u = x^2 on the left, 0.25 + 3 (x - 0.5) + 0.5 (x - 0.5)^2 on the right: continuous, kinked at 0.5.
  const auto T = nodal_values(grid, [](double x, double) { return x < 0.5 ? x * x : 0.25 + 3 * (x - 0.5) + 0.5 * (x - 0.5) * (x - 0.5); });
  const auto H = recovered_hessians(grid, T);
  for (std::size_t i = 0; i < H.size(); ++i) {
    const double x = grid.nodes[i].x;
    const double expected = x < 0.5 - 1e-9 ? 2.0 : x > 0.5 + 1e-9 ? 1.0 : 2.0;  // interface: the larger
    EXPECT_NEAR(H[i].xx, expected, 1e-8) << "x = " << x;
  }
}

double implied_nodes(const Grid& grid, const std::vector<Metric>& metric) {
  const auto node_area = lumped_node_areas(grid, triangle_areas(grid));
  double sum = 0;
  for (std::size_t i = 0; i < metric.size(); ++i) sum += node_area[i] * std::sqrt(determinant(metric[i]));
  return 2 / std::sqrt(3.0) * sum;
}

TEST(HessianSize, IsotropicFieldHasTheTargetNodeCountAndFollowsTheHessian) {
  const Grid grid = perturbed_grid(20);
  const auto T = nodal_values(grid, [](double x, double y) { return std::exp(3 * x) + y * y; });
  const auto H = recovered_hessians(grid, T);
  HessianSizing sizing;
  sizing.limits = {1e-4, 10.0, 0.5};
  sizing.max_anisotropy = 1;
  const auto metric = hessian_metric(grid, H, zz_estimate(grid, T), {std::nullopt, 3000}, sizing, "test");
  EXPECT_NEAR(implied_nodes(grid, metric), 3000, 3);
  for (std::size_t i = 0; i < metric.size(); ++i) {
    EXPECT_DOUBLE_EQ(metric[i].m11, metric[i].m22);
    EXPECT_DOUBLE_EQ(metric[i].m12, 0.0);
  }
  // h^2 tr|H| is one constant: the right side (|H| ~ 9 e^3 + 2) is finer than the left (9 + 2).
  auto h_at = [&](double x, double y) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < grid.nodes.size(); ++i)
      if (distance(grid.nodes[i], {x, y}) < distance(grid.nodes[best], {x, y})) best = i;
    return 1 / std::sqrt(metric[best].m11);
  };
  EXPECT_NEAR(h_at(1, 0.5) / h_at(0, 0.5), std::sqrt(11.0 / (9 * std::exp(3.0) + 2)), 0.05);
}

// P1 is exact for a linear field: the recovered Hessian is rounding noise, and both targets give
// the maximum size everywhere (as zz does), isotropic and anisotropic.
TEST(HessianSize, LinearFieldGetsTheMaximumSize) {
  const Grid grid = perturbed_grid(10);
  const auto T = nodal_values(grid, [](double x, double y) { return 40.0 * x - 25.0 * y + 3.0; });
  const auto H = recovered_hessians(grid, T);
  for (bool anisotropic : {false, true}) {
    HessianSizing sizing;
    sizing.limits = {0.003, 0.75, 0.5};
    sizing.anisotropic = anisotropic;
    for (const HessianTarget& target : {HessianTarget{std::nullopt, 500}, HessianTarget{0.01, std::nullopt}})
      for (const Metric& m : hessian_metric(grid, H, zz_estimate(grid, T), target, sizing, "t")) {
        EXPECT_NEAR(shortest_spacing(m), 0.75, 1e-12);
        EXPECT_NEAR(longest_spacing(m), 0.75, 1e-12);
      }
  }
}

TEST(HessianSize, UnreachableNodeTargetAndBadErrorTargetAreErrors) {
  const Grid grid = perturbed_grid(8);
  const auto T = nodal_values(grid, [](double x, double y) { return x * x + y * y; });
  const auto H = recovered_hessians(grid, T);
  HessianSizing sizing;
  sizing.limits = {1e-3, 0.25, 0.5};
  sizing.anisotropic = true;
  try {
    hessian_metric(grid, H, zz_estimate(grid, T), {std::nullopt, 1000000000000L}, sizing, "solution.json");
    FAIL() << "1e12 nodes on the unit square at min size 1e-3 cannot be met";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--target-nodes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("solution.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hessian_metric(grid, H, zz_estimate(grid, T), {0.0, std::nullopt}, sizing, "s"), InputError);
  EXPECT_THROW(hessian_metric(grid, H, zz_estimate(grid, T), {-0.1, std::nullopt}, sizing, "s"), InputError);
}

// u = tanh((x - 0.5) / 0.02): at the front the metric is short across it (along x), long along it
// (along y), stretched to the anisotropy clamp; far from it the maximum size.
TEST(HessianMetric, SteepFrontIsStretchedAlongItAtTheClamp) {
  const Grid grid = structured_grid(80, 40, 1.0, 1.0, 0.0, 0.0, true);
  const auto T = nodal_values(grid, [](double x, double) { return std::tanh((x - 0.5) / 0.02); });
  HessianSizing sizing;
  sizing.limits = {1e-4, 0.25, 0.5};
  sizing.anisotropic = true;
  sizing.max_anisotropy = 20;
  auto metric = hessian_metric(grid, recovered_hessians(grid, T), zz_estimate(grid, T), {std::nullopt, 4000}, sizing, "t");
  limit_metric_gradation(grid, metric, sizing.limits.gradation);
  int front = 0;
  for (std::size_t i = 0; i < metric.size(); ++i) {
    const Vec2 p = grid.nodes[i];
    if (std::fabs(p.x - 0.5) < 0.02 && std::fabs(p.x - 0.5) > 0.005 && p.y > 0.2 && p.y < 0.8) {
      ++front;
      const double h_short = shortest_spacing(metric[i]), h_long = longest_spacing(metric[i]);
      EXPECT_GT(h_long / h_short, 15.0) << "x = " << p.x;
      EXPECT_LE(h_long / h_short, 20.0 * (1 + 1e-9));
      // Short across the front: the metric length of a unit step in x is the larger.
      EXPECT_GT(metric_length(metric[i], {1, 0}), 10 * metric_length(metric[i], {0, 1}));
    }
  }
  EXPECT_GT(front, 20);
  // Far from the front, at the corner: the coarsest the limits and the gradation allow.
  EXPECT_GT(shortest_spacing(metric[0]), 0.1);
}

TEST(HessianMetric, IntersectionKeepsTheSmallerSizeOnEachAxis) {
  const Metric m = intersect_metrics({1, 0, 4}, {4, 0, 1});
  EXPECT_NEAR(m.m11, 4, 1e-12);
  EXPECT_NEAR(m.m12, 0, 1e-12);
  EXPECT_NEAR(m.m22, 4, 1e-12);
  const Metric same = intersect_metrics(isotropic_metric(0.5), isotropic_metric(0.25));
  EXPECT_NEAR(same.m11, 16, 1e-9);
  EXPECT_NEAR(same.m22, 16, 1e-9);
  // A metric inside the other: the intersection is the inner one, whatever its axes.
  const Metric inner = {50, 20, 30};
  const Metric r = intersect_metrics({1, 0.2, 1}, inner);
  EXPECT_NEAR(r.m11, inner.m11, 1e-9);
  EXPECT_NEAR(r.m12, inner.m12, 1e-9);
  EXPECT_NEAR(r.m22, inner.m22, 1e-9);
}

TEST(HessianMetric, IsotropicGradationIsTheScalarRule) {
  const Grid grid = perturbed_grid(12);
  std::vector<double> h(grid.nodes.size(), 0.3);
  h[40] = 0.002;
  h[100] = 0.01;
  std::vector<Metric> metric;
  for (double s : h) metric.push_back(isotropic_metric(s));
  limit_gradation(grid.nodes, grid.triangles, h, 0.5);
  limit_metric_gradation(grid, metric, 0.5);
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_NEAR(shortest_spacing(metric[i]), h[i], 1e-9 * h[i]) << "node " << i;
    EXPECT_NEAR(longest_spacing(metric[i]), h[i], 1e-9 * h[i]) << "node " << i;
  }
}

}  // namespace
}  // namespace offsetmesh::assess
