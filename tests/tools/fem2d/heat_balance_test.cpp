// Energy balance: sources = boundary outflow + int omega (T - Ta) [+ storage], with boundary flows
// from the assembled residual, to 1e-10 relative; flows from recovered gradients converge to them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "libcommon/error.hpp"
#include "tests/tools/fem2d/test_grids.hpp"
#include "tools/fem2d/heat_solver.hpp"
#include "tools/fem2d/sources.hpp"

namespace offsetmesh::fem2d::test {
namespace {

constexpr double balance_tolerance = 1e-10;

Grid two_material_grid(int n) {
  return square_grid({.n = n, .material = [](Vec2 c) { return c.x < 0.5 ? 1 : 2; }});
}

SystemFile mixed_system(bool with_point_source) {
  Source disc;
  disc.type = SourceType::disc;
  disc.name = "antenna";
  disc.center = {0.7, 0.4};
  disc.radius = 0.15;
  disc.strength = constant(50);
  std::vector<Source> sources = {area_source("a", constant(10)), disc};
  if (with_point_source) {
    Source point;
    point.type = SourceType::point;
    point.center = {0.3, 0.7};
    point.strength = constant(2);
    sources.push_back(point);
  }
  return system_with({material(1, "a", 1.0, 1.0), material(2, "b", 12.0, 3.0, 1.5, 0.1)},
                     {dirichlet(left, constant(0.5)), neumann(top, constant(0.3)), robin(right, constant(2), constant(0.2)),
                      neumann(bottom, constant(0))},
                     sources);
}

SolveResult solve(const Grid& grid, const SystemFile& system, double scale, const SolveOptions& so) {
  ModelOptions mo;
  mo.source_scale = scale;
  mo.steady = !so.transient;
  const HeatModel model = build_heat_model(grid, system, mo);
  return solve_heat(model, so);
}

SolveResult solve(const Grid& grid, const SystemFile& system, double scale = 1) {
  const SolveOptions steady;
  return solve(grid, system, scale, steady);
}

TEST(Fem2dHeatBalance, SteadyBalanceFromResidualIsExact) {
  const Grid grid = two_material_grid(24);
  const SolveResult r = solve(grid, mixed_system(true), 1.7);
  const HeatBalance& b = r.balance;
  std::printf("  sources %.12g  outflow %.12g  perfusion %.12g  imbalance %.2e\n", b.sources, b.boundary_outflow,
              b.perfusion, b.relative_imbalance());
  EXPECT_LT(b.relative_imbalance(), balance_tolerance);
  // Sources scaled by --source-scale: 1.7 * (10 * 0.5 + 50 * pi 0.15^2 + 2).
  EXPECT_NEAR(b.sources, 1.7 * (10 * 0.5 + 50 * M_PI * 0.15 * 0.15 + 2), 1.7 * 50 * M_PI * 0.15 * 0.15 * 2e-3);
  ASSERT_EQ(b.groups.size(), 4u);
  for (const GroupFlow& g : b.groups) {
    if (g.group == top) {
      EXPECT_NEAR(g.outflow, 0.3, 1e-12);  // Neumann q0 = 0.3 on a unit edge
    }
    if (g.group == bottom) {
      EXPECT_NEAR(g.outflow, 0.0, 1e-12);
    }
  }
  EXPECT_GT(b.perfusion, 0);
}

TEST(Fem2dHeatBalance, TransientBalanceIncludesStorage) {
  const Grid grid = two_material_grid(16);
  SystemFile system = mixed_system(true);
  SolveOptions so;
  so.transient = true;
  so.theta = 0.5;
  so.dt = 0.01;
  so.steps = 5;
  const SolveResult r = solve(grid, system, 1, so);
  EXPECT_GT(r.balance.storage, 0);
  EXPECT_LT(r.balance.relative_imbalance(), balance_tolerance);
}

TEST(Fem2dHeatBalance, RecoveredGradientFlowsConverge) {
  std::vector<double> gaps;
  for (int n : {16, 32, 64}) {
    const SolveResult r = solve(two_material_grid(n), mixed_system(false));
    double gap = 0;
    for (const GroupFlow& g : r.balance.groups) gap += std::fabs(g.outflow_recovered - g.outflow);
    gaps.push_back(gap / r.balance.sources);
    std::printf("  n = %d  sum |recovered - residual flow| / sources = %.3e\n", n, gaps.back());
  }
  EXPECT_LT(gaps[1], 0.7 * gaps[0]);
  EXPECT_LT(gaps[2], 0.7 * gaps[1]);
  EXPECT_LT(gaps[2], 0.05);
}

TEST(Fem2dHeatBalance, DiscSourceIntegratesTheIntersection) {
  // A disc cut by the boundary: only the part inside the grid counts.
  const Grid grid = square_grid({.n = 20, .material = {}});
  Source disc;
  disc.type = SourceType::disc;
  disc.center = {0.0, 0.5};
  disc.radius = 0.2;
  disc.strength = constant(1);
  const SystemFile system = system_with({material(1, "a", 1.0)},
                                        {dirichlet(left, constant(0)), dirichlet(right, constant(0)),
                                         dirichlet(top, constant(0)), dirichlet(bottom, constant(0))},
                                        {disc});
  const HeatModel model = build_heat_model(grid, system, ModelOptions{});
  const double half_disc = 0.5 * M_PI * 0.04;
  EXPECT_NEAR(source_powers(model, 0)[0], half_disc, 1e-3 * half_disc);
}

TEST(Fem2dHeatBalance, PointSourceLoadsTheShapeFunctionsAtItsCentre) {
  // A point source P at x0 loads P phi_i(x0): the loads sum to P and their first moment is P x0
  // (P1 reproduces x and y); a centre outside the grid is an error naming the source.
  const Grid grid = square_grid({.n = 13, .material = {}});
  Source point;
  point.type = SourceType::point;
  point.name = "probe";
  point.center = {0.3141, 0.7182};
  point.strength = constant(2);
  const auto walls = std::vector{dirichlet(left, constant(0)), dirichlet(right, constant(0)),
                                 dirichlet(top, constant(0)), dirichlet(bottom, constant(0))};
  const HeatModel model = build_heat_model(grid, system_with({material(1, "a", 1.0)}, walls, {point}), ModelOptions{});
  const Vector f = assemble_source_load(model, 0);
  Vec2 moment;
  for (Eigen::Index i = 0; i < f.size(); ++i) moment += grid.nodes[static_cast<std::size_t>(i)] * f[i];
  EXPECT_NEAR(f.sum(), 2.0, 1e-14);
  EXPECT_NEAR(moment.x, 2.0 * point.center.x, 1e-13);
  EXPECT_NEAR(moment.y, 2.0 * point.center.y, 1e-13);
  EXPECT_EQ((f.array() != 0).count(), 3);
  point.center = {1.2, 0.5};
  const HeatModel outside = build_heat_model(grid, system_with({material(1, "a", 1.0)}, walls, {point}), ModelOptions{});
  try {
    assemble_source_load(outside, 0);
    FAIL() << "a point source outside the grid was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'probe'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace offsetmesh::fem2d::test
