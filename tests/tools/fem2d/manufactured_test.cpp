// Manufactured solutions: boundary data and sources by expression, P1 errors against the exact
// function (degree-5 quadrature). Over four refinements the L2 rate must be 2 and the H1-seminorm
// rate 1, each within 0.1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/tools/fem2d/test_grids.hpp"
#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d::test {
namespace {

constexpr double rate_tolerance = 0.1;
const int refinements[] = {8, 16, 32, 64};

struct Exact {
  std::function<double(Vec2, int)> u;
  std::function<Vec2(Vec2, int)> grad;
};

std::vector<double> solve(const Grid& grid, const SystemFile& system) {
  const HeatModel model = build_heat_model(grid, system, ModelOptions{});
  SolveOptions options;
  options.solver.kind = SolverKind::direct;
  return solve_heat(model, options).steps.back().T;
}

void expect_rates(const std::function<Grid(int)>& make_grid, const std::function<SystemFile()>& make_system,
                  const Exact& exact) {
  std::vector<double> l2, h1;
  for (int n : refinements) {
    const Grid grid = make_grid(n);
    const ErrorNorms e = error_norms(grid, solve(grid, make_system()), exact.u, exact.grad);
    l2.push_back(e.l2);
    h1.push_back(e.h1);
  }
  const auto rl2 = observed_rates(l2), rh1 = observed_rates(h1);
  for (std::size_t i = 0; i < l2.size(); ++i)
    std::printf("  n = %3d  L2 %.3e  H1 %.3e%s\n", refinements[i], l2[i], h1[i],
                i ? ("  rates " + std::to_string(rl2[i - 1]) + " " + std::to_string(rh1[i - 1])).c_str() : "");
  for (std::size_t i = 0; i < rl2.size(); ++i) {
    SCOPED_TRACE("refinement " + std::to_string(refinements[i]) + " -> " + std::to_string(refinements[i + 1]) +
                 ": L2 error " + std::to_string(l2[i + 1]) + ", H1 error " + std::to_string(h1[i + 1]));
    EXPECT_NEAR(rl2[i], 2.0, rate_tolerance);
    EXPECT_NEAR(rh1[i], 1.0, rate_tolerance);
  }
}

TEST(Fem2dManufactured, UnitSquareDirichlet) {
  // u = sin(pi x) sin(pi y) + x^2 y, k = 1: S = 2 pi^2 sin sin - 2 y.
  const Exact exact{[](Vec2 p, int) { return std::sin(M_PI * p.x) * std::sin(M_PI * p.y) + p.x * p.x * p.y; },
                    [](Vec2 p, int) {
                      return Vec2{M_PI * std::cos(M_PI * p.x) * std::sin(M_PI * p.y) + 2 * p.x * p.y,
                                  M_PI * std::sin(M_PI * p.x) * std::cos(M_PI * p.y) + p.x * p.x};
                    }};
  const auto u = expr("sin(_pi*x)*sin(_pi*y) + x^2*y");
  expect_rates([](int n) { return square_grid({.n = n, .material = {}}); },
               [&] {
                 return system_with({material(1, "a", 1.0)},
                                    {dirichlet(bottom, u), dirichlet(right, u), dirichlet(top, u), dirichlet(left, u)},
                                    {area_source("", expr("2*_pi^2*sin(_pi*x)*sin(_pi*y) - 2*y"))});
               },
               exact);
}

TEST(Fem2dManufactured, AnisotropicPerfusedDirichletNeumannRobin) {
  // u = exp(x) cos(2y) + x y^2 with k = [[2, 0.5], [0.5, 1]], omega = 3, Ta = 0.5:
  //   S = -(kxx uxx + 2 kxy uxy + kyy uyy) + omega (u - Ta);
  // Dirichlet left and bottom, Neumann top (q0 = -(K grad u)_y), Robin right with h = 5 and
  // Tamb = u + (K grad u)_x / h, so that -(K grad u)_x = h (u - Tamb).
  const double kxx = 2, kxy = 0.5, kyy = 1;
  const Exact exact{[](Vec2 p, int) { return std::exp(p.x) * std::cos(2 * p.y) + p.x * p.y * p.y; },
                    [](Vec2 p, int) {
                      return Vec2{std::exp(p.x) * std::cos(2 * p.y) + p.y * p.y,
                                  -2 * std::exp(p.x) * std::sin(2 * p.y) + 2 * p.x * p.y};
                    }};
  const std::string u = "(exp(x)*cos(2*y) + x*y^2)", ux = "(exp(x)*cos(2*y) + y^2)", uy = "(-2*exp(x)*sin(2*y) + 2*x*y)";
  const std::string uxx = "(exp(x)*cos(2*y))", uyy = "(-4*exp(x)*cos(2*y) + 2*x)", uxy = "(-2*exp(x)*sin(2*y) + 2*y)";
  const std::string source = "-(2*" + uxx + " + 2*0.5*" + uxy + " + 1*" + uyy + ") + 3*(" + u + " - 0.5)";
  const std::string q_top = "-(0.5*" + ux + " + 1*" + uy + ")";
  const std::string t_amb = u + " + (2*" + ux + " + 0.5*" + uy + ")/5";
  expect_rates([](int n) { return square_grid({.n = n, .material = {}}); },
               [&] {
                 MaterialProps m = material(1, "a", 1.0, 1, 3.0, 0.5);
                 m.k[0] = kxx;
                 m.k[1] = m.k[2] = kxy;
                 m.k[3] = kyy;
                 return system_with({m},
                                    {dirichlet(bottom, expr(u)), dirichlet(left, expr(u)), neumann(top, expr(q_top)),
                                     robin(right, constant(5), expr(t_amb))},
                                    {area_source("", expr(source))});
               },
               exact);
}

TEST(Fem2dManufactured, SquareWithPolygonalHole) {
  // u = cos(pi x) cos(pi y) + x on [0,1]^2 minus [0.375, 0.625]^2, k = 1.5; Dirichlet outside,
  // Neumann on the hole with q0 = -k grad u . n (n points into the hole).
  const double k = 1.5;
  const Exact exact{[](Vec2 p, int) { return std::cos(M_PI * p.x) * std::cos(M_PI * p.y) + p.x; },
                    [](Vec2 p, int) {
                      return Vec2{-M_PI * std::sin(M_PI * p.x) * std::cos(M_PI * p.y) + 1,
                                  -M_PI * std::cos(M_PI * p.x) * std::sin(M_PI * p.y)};
                    }};
  const auto u = expr("cos(_pi*x)*cos(_pi*y) + x");
  const std::string ux = "(-_pi*sin(_pi*x)*cos(_pi*y) + 1)", uy = "(-_pi*cos(_pi*x)*sin(_pi*y))";
  const std::string q_hole = "abs(x-0.375)<1e-9 ? -1.5*" + ux + " : (abs(x-0.625)<1e-9 ? 1.5*" + ux +
                             " : (abs(y-0.375)<1e-9 ? -1.5*" + uy + " : 1.5*" + uy + "))";
  expect_rates([](int n) { return square_grid({.n = n, .material = {}, .hole_lo = 0.375, .hole_hi = 0.625}); },
               [&] {
                 return system_with({material(1, "a", k)},
                                    {dirichlet(bottom, u), dirichlet(right, u), dirichlet(top, u), dirichlet(left, u),
                                     neumann(hole, expr(q_hole))},
                                    {area_source("", expr("1.5*2*_pi^2*cos(_pi*x)*cos(_pi*y)"))});
               },
               exact);
}

TEST(Fem2dManufactured, TwoMaterialsConductivityRatio20) {
  // k = 1 for x < 1/2 (material a), 20 for x > 1/2 (material b); u = sin(2 pi x) sin(pi y) / k + y^2
  // is continuous (sin(2 pi x) = 0 at x = 1/2) with continuous flux k du/dx = 2 pi cos(2 pi x) sin(pi y).
  // S = -k lap u = 5 pi^2 sin(2 pi x) sin(pi y) - 2 k.
  auto kof = [](int m) { return m == 1 ? 1.0 : 20.0; };
  const Exact exact{[&](Vec2 p, int m) { return std::sin(2 * M_PI * p.x) * std::sin(M_PI * p.y) / kof(m) + p.y * p.y; },
                    [&](Vec2 p, int m) {
                      return Vec2{2 * M_PI * std::cos(2 * M_PI * p.x) * std::sin(M_PI * p.y) / kof(m),
                                  M_PI * std::sin(2 * M_PI * p.x) * std::cos(M_PI * p.y) / kof(m) + 2 * p.y};
                    }};
  const auto boundary = expr("y^2");
  expect_rates([](int n) { return square_grid({.n = n, .material = [](Vec2 c) { return c.x < 0.5 ? 1 : 2; }}); },
               [&] {
                 return system_with({material(1, "a", 1.0), material(2, "b", 20.0)},
                                    {dirichlet(bottom, boundary), dirichlet(right, boundary), dirichlet(top, boundary),
                                     dirichlet(left, boundary)},
                                    {area_source("a", expr("5*_pi^2*sin(2*_pi*x)*sin(_pi*y) - 2")),
                                     area_source("b", expr("5*_pi^2*sin(2*_pi*x)*sin(_pi*y) - 40"))});
               },
               exact);
}

}  // namespace
}  // namespace offsetmesh::fem2d::test
