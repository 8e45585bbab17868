// Transient: from a sine-mode initial field with T = 0 on the boundary, the theta-method is compared
// with the exact-in-time solution of the same semi-discrete system M T' + K T = 0 on the same mesh
// (generalised eigen-decomposition K v = lambda M v). Crank-Nicolson must show order 2 in dt,
// implicit Euler order 1.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "tests/tools/fem2d/test_grids.hpp"
#include "tools/fem2d/boundary_conditions.hpp"
#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d::test {
namespace {

constexpr double order_tolerance = 0.1;
constexpr double end_time = 0.05;
// From 20 steps on, the undamped stiff modes of Crank-Nicolson no longer pollute the error.
const int step_counts[] = {20, 40, 80, 160};

SystemFile sine_system() {
  const auto zero = constant(0);
  SystemFile s = system_with({material(1, "a", 1.0, 2.0)},
                             {dirichlet(bottom, zero), dirichlet(right, zero), dirichlet(top, zero), dirichlet(left, zero)}, {});
  s.time.transient = true;
  s.time.initial = expr("sin(_pi*x)*sin(_pi*y) + 0.5*sin(2*_pi*x)*sin(_pi*y)");
  return s;
}

// The exact solution of the semi-discrete system at end_time, at every node.
Eigen::VectorXd semi_discrete_exact(const HeatModel& model) {
  const Grid& grid = *model.grid;
  const SparsityPattern pattern = build_sparsity_pattern(grid);
  const DirichletNodes d = find_dirichlet_nodes(model);
  const Eigen::MatrixXd K = Eigen::MatrixXd(eliminate_dirichlet(assemble_interior_operator(model, pattern), d));
  const Eigen::MatrixXd M = Eigen::MatrixXd(eliminate_dirichlet(assemble_capacity(model, pattern), d));
  Eigen::VectorXd T0(static_cast<Eigen::Index>(d.free_nodes.size()));
  for (std::size_t k = 0; k < d.free_nodes.size(); ++k) {
    const Vec2 p = grid.nodes[d.free_nodes[k]];
    T0[k] = std::sin(M_PI * p.x) * std::sin(M_PI * p.y) + 0.5 * std::sin(2 * M_PI * p.x) * std::sin(M_PI * p.y);
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);  // V^T M V = I
  const Eigen::MatrixXd& V = eig.eigenvectors();
  const Eigen::VectorXd decay = (-eig.eigenvalues().array() * end_time).exp();
  const Eigen::VectorXd Tf = V * (decay.asDiagonal() * (V.transpose() * (M * T0)));
  Eigen::VectorXd full = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(grid.nodes.size()));
  scatter_free(Tf, d, full);
  return full;
}

std::vector<double> time_errors(double theta) {
  const Grid grid = square_grid({.n = 12, .material = {}});
  const SystemFile system = sine_system();
  ModelOptions mo;
  mo.steady = false;
  const HeatModel model = build_heat_model(grid, system, mo);
  const Eigen::VectorXd exact = semi_discrete_exact(model);
  std::vector<double> errors;
  for (int steps : step_counts) {
    TimeOverrides o;
    o.theta = theta;
    o.end_time = end_time;
    o.steps = steps;
    o.output_every = steps;
    SolveOptions options;
    options.solver.kind = SolverKind::direct;
    resolve_time_settings(model, system.time, o, "system", options);
    const SolveResult r = solve_heat(model, options);
    EXPECT_EQ(r.factorizations, 1) << "constant dt: one factorisation per run";
    EXPECT_EQ(r.steps.size(), 2u);
    EXPECT_NEAR(r.steps.back().time, end_time, 1e-14);
    const Eigen::Map<const Eigen::VectorXd> T(r.steps.back().T.data(), static_cast<Eigen::Index>(r.steps.back().T.size()));
    errors.push_back((T - exact).lpNorm<Eigen::Infinity>() / exact.lpNorm<Eigen::Infinity>());
  }
  return errors;
}

void expect_order(double theta, double order) {
  const std::vector<double> e = time_errors(theta);
  const std::vector<double> rates = observed_rates(e);
  for (std::size_t i = 0; i < e.size(); ++i)
    std::printf("  theta %.1f  steps %3d  relative max error %.3e%s\n", theta, step_counts[i], e[i],
                i ? ("  order " + std::to_string(rates[i - 1])).c_str() : "");
  for (double r : rates) EXPECT_NEAR(r, order, order_tolerance);
}

TEST(Fem2dTransient, CrankNicolsonIsSecondOrder) { expect_order(0.5, 2.0); }

TEST(Fem2dTransient, ImplicitEulerIsFirstOrder) { expect_order(1.0, 1.0); }

TEST(Fem2dTransient, TimeDependentBoundaryDataAreExactForALinearSolution) {
  // u = t + x with c = 2, k = 1: c u_t = 2 = div(k grad u) + S gives S = 2. P1 and every theta
  // reproduce u exactly, so this checks the time levels of Dirichlet (T0 = t + x), of the source,
  // insulated top (u_y = 0) and a Robin h that depends on t (refactored each step):
  // on the right -k u_x = -1 = h (u - Tamb) with h = 1 + t, Tamb = u + 1 / h.
  const Grid grid = square_grid({.n = 6, .material = {}});
  SystemFile system = system_with({material(1, "a", 1.0, 2.0)},
                                  {dirichlet(left, expr("t + x")), dirichlet(bottom, expr("t + x")),
                                   neumann(top, constant(0)), robin(right, expr("1 + t"), expr("t + x + 1/(1 + t)"))},
                                  {area_source("", constant(2))});
  system.time.transient = true;
  system.time.initial = expr("x");
  ModelOptions mo;
  mo.steady = false;
  const HeatModel model = build_heat_model(grid, system, mo);
  for (double theta : {0.0, 0.5, 1.0}) {
    TimeOverrides o;
    o.theta = theta;
    // Explicit: within the stable bound (about 0.0032 on this grid); the others: 10x larger.
    const int steps = theta < 0.5 ? 70 : 7;
    o.dt = 0.07 / steps;
    o.steps = steps;
    SolveOptions options;
    resolve_time_settings(model, system.time, o, "system", options);
    const SolveResult r = solve_heat(model, options);
    EXPECT_EQ(r.factorizations, steps) << "h depends on t: one factorisation per step";
    ASSERT_EQ(r.steps.size(), std::size_t(steps) + 1);
    double err = 0;
    for (std::size_t i = 0; i < grid.nodes.size(); ++i)
      err = std::max(err, std::fabs(r.steps.back().T[i] - (0.07 + grid.nodes[i].x)));
    EXPECT_LT(err, 1e-10) << "theta " << theta;  // round-off only
    EXPECT_LT(r.balance.relative_imbalance(), 1e-10);
  }
}

TEST(Fem2dTransient, FourierNumberGivesTheStep) {
  const Grid grid = square_grid({.n = 10, .material = {}});
  SystemFile system = sine_system();
  system.time.fourier = 0.5;
  system.time.steps = 3;
  ModelOptions mo;
  mo.steady = false;
  const HeatModel model = build_heat_model(grid, system, mo);
  SolveOptions options;
  resolve_time_settings(model, system.time, TimeOverrides{}, "system", options);
  // Fo = k dt / (c h^2) with k = 1, c = 2, h = 0.1.
  EXPECT_NEAR(options.dt, 0.5 * 2 * 0.01 / 1, 1e-15);
  EXPECT_EQ(options.steps, 3);
}

}  // namespace
}  // namespace offsetmesh::fem2d::test
