// The two linear solvers give the same temperatures: CHOLMOD (direct) and CG + hypre BoomerAMG,
// steady and transient; --solver auto picks by size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/tools/fem2d/test_grids.hpp"
#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d::test {
namespace {

SystemFile problem() {
  return system_with({material(1, "a", 1.0, 2.0), material(2, "b", 30.0, 1.0, 0.8, 37)},
                     {dirichlet(left, constant(20)), robin(right, constant(4), constant(25)), neumann(top, constant(0.5)),
                      neumann(bottom, constant(0))},
                     {area_source("a", constant(100)), area_source("b", expr("10*sin(3*x)*y"))});
}

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d = std::max(d, std::fabs(a[i] - b[i]));
    s = std::max(s, std::fabs(a[i]));
  }
  return d / s;
}

SolveResult run(const HeatModel& model, SolverKind kind, bool transient) {
  SolveOptions o;
  o.solver.kind = kind;
  if (transient) {
    o.transient = true;
    o.theta = 0.5;
    o.dt = 0.02;
    o.steps = 5;
    o.initial = Expression(20.0);
  }
  return solve_heat(model, o);
}

TEST(Fem2dLinearSolver, DirectAndAmgAgree) {
  const Grid grid = square_grid({.n = 48, .material = [](Vec2 c) { return c.x * c.x + c.y < 0.7 ? 1 : 2; }});
  ModelOptions mo;
  mo.steady = false;
  const HeatModel model = build_heat_model(grid, problem(), mo);
  for (bool transient : {false, true}) {
    const SolveResult direct = run(model, SolverKind::direct, transient);
    const SolveResult amg = run(model, SolverKind::amg, transient);
    EXPECT_EQ(direct.solver_name, "cholmod");
    EXPECT_NE(amg.solver_name, "cholmod");
    EXPECT_GT(amg.iterations, 0);
    EXPECT_LT(max_relative_difference(direct.steps.back().T, amg.steps.back().T), 1e-9);
    EXPECT_LT(amg.balance.relative_imbalance(), 1e-9);
  }
}

TEST(Fem2dLinearSolver, AutoPicksBySize) {
  SolverSettings s;
  EXPECT_EQ(make_linear_solver(s, 1000)->name(), "cholmod");
  EXPECT_NE(make_linear_solver(s, s.direct_max_unknowns + 1)->name(), "cholmod");
  s.kind = SolverKind::direct;
  EXPECT_EQ(make_linear_solver(s, 10 * s.direct_max_unknowns)->name(), "cholmod");
}

}  // namespace
}  // namespace offsetmesh::fem2d::test
