// FreeFem++ (scripts/solvers/freefem.sh, called as any solver is: GRID SYSTEM -o SOLUTION) and
// fem2d agree on the same grid to 1e-8 relative in max norm, for steady Dirichlet, Neumann and
// Robin problems with two materials, perfusion, expression data and area, disc and point sources
// on a grid with negative coordinates (freefem_system.py assembles the right-hand side as fem2d
// does, FreeFem++ the operator). A group left without a condition is insulated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "formats/solution_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/fem2d/test_grids.hpp"
#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d::test {
namespace {

constexpr double agreement_tolerance = 1e-8;

// with_vtu: also ask for --vtu. fem2d_system: what fem2d solves when it differs from SYSTEM only in
// spelling out what FreeFem++ is to assume (an insulated group).
void expect_agreement(const std::string& name, const SystemFile& system, bool with_vtu = false,
                      const SystemFile* fem2d_system = nullptr) {
  const std::string dir = offsetmesh::test::scratch_dir("fem2d_freefem_" + name);
  // An unstructured-looking grid: the structured square with its interior nodes displaced.
  Grid grid = square_grid({.n = 20, .material = [](Vec2 c) { return c.x + 0.3 * c.y < 0.6 ? 1 : 2; }});
  for (Vec2& p : grid.nodes)
    if (p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1) {
      p.x += 0.01 * std::sin(17 * p.y);
      p.y += 0.01 * std::cos(13 * p.x);
    }
  for (Vec2& p : grid.nodes) p = p - Vec2{0.5, 0.5};  // negative coordinates
  write_grid_file(dir + "/grid.json", grid);
  write_system_file(dir + "/system.json", system);
  const std::string script = offsetmesh::test::source_dir() + "/scripts/solvers/freefem.sh";
  const std::string args = dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json" +
                           (with_vtu ? " --vtu " + dir + "/solution.vtu -q" : "");
  ASSERT_EQ(offsetmesh::test::run_command(script + " " + args, dir + "/freefem.log"), 0) << read_file_text(dir + "/freefem.log");
  if (with_vtu) {
    EXPECT_NE(read_file_text(dir + "/solution.vtu").find("Name=\"temperature\""), std::string::npos);
  }
  const Solution ff = read_solution_file(dir + "/solution.json");
  ASSERT_EQ(ff.node_count, grid.nodes.size());
  EXPECT_EQ(ff.solver, "freefem");

  const HeatModel model = build_heat_model(grid, fem2d_system ? *fem2d_system : system, ModelOptions{});
  SolveOptions options;
  options.solver.kind = SolverKind::direct;
  const std::vector<double> T = solve_heat(model, options).steps.back().T;
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < T.size(); ++i) {
    diff = std::max(diff, std::fabs(T[i] - ff.steps[0].T[i]));
    scale = std::max(scale, std::fabs(T[i]));
  }
  std::printf("  %s: max |fem2d - FreeFem++| / max |T| = %.2e\n", name.c_str(), diff / scale);
  EXPECT_LT(diff / scale, agreement_tolerance);
}

std::vector<Source> piecewise_constant_sources() { return {area_source("a", constant(8)), area_source("b", constant(-3))}; }

Source disc_source(Vec2 centre, double radius, const ScalarExpr& s) {
  Source d = area_source("", s);
  d.type = SourceType::disc;
  d.center = centre;
  d.radius = radius;
  return d;
}

Source point_source(Vec2 at, const ScalarExpr& s) {
  Source p = area_source("", s);
  p.type = SourceType::point;
  p.center = at;
  return p;
}

// Every kind of source, centres at negative coordinates, constant and expression strengths.
std::vector<Source> sources_of_every_kind() {
  return {area_source("a", expr("3 + x*y")), disc_source({-0.2, -0.15}, 0.13, constant(40)),
          disc_source({0.1, -0.3}, 0.07, expr("20*(1 - x^2)")), point_source({-0.31, 0.12}, constant(2.5))};
}

TEST(Fem2dFreeFem, DirichletTwoMaterials) {
  expect_agreement("dirichlet", system_with({material(1, "a", 1.0), material(2, "b", 15.0)},
                                            {dirichlet(bottom, constant(1)), dirichlet(right, constant(2)),
                                             dirichlet(top, constant(0.5)), dirichlet(left, constant(0))},
                                            piecewise_constant_sources()));
}

TEST(Fem2dFreeFem, NeumannTwoMaterialsAnisotropic) {
  MaterialProps b = material(2, "b", 15.0);
  b.k[0] = 15;
  b.k[1] = b.k[2] = 3;
  b.k[3] = 6;
  expect_agreement("neumann", system_with({material(1, "a", 1.0), b},
                                          {dirichlet(left, constant(0)), neumann(bottom, constant(0.7)),
                                           neumann(right, constant(-1.5)), neumann(top, constant(0))},
                                          piecewise_constant_sources()));
}

TEST(Fem2dFreeFem, RobinTwoMaterialsWithPerfusion) {
  expect_agreement("robin", system_with({material(1, "a", 1.0, 1, 2.0, 37), material(2, "b", 12.0, 1, 0.5, 30)},
                                        {robin(left, constant(3), constant(20)), robin(bottom, constant(1), constant(25)),
                                         robin(right, constant(10), constant(15)), neumann(top, constant(0.2))},
                                        piecewise_constant_sources()),
                   true);
}

TEST(Fem2dFreeFem, SourcesOfEveryKindWithExpressionBoundaryData) {
  expect_agreement("sources", system_with({material(1, "a", 1.0, 1, 0.5, 37), material(2, "b", 4.0)},
                                          {dirichlet(left, expr("1 + x - 2*y^2")), robin(bottom, expr("2 + x"), expr("20 - y")),
                                           neumann(right, expr("0.5*y")), dirichlet(top, constant(3))},
                                          sources_of_every_kind()));
}

TEST(Fem2dFreeFem, GroupWithoutConditionIsInsulated) {
  const SystemFile insulated = system_with({material(1, "a", 1.0), material(2, "b", 3.0)},
                                           {dirichlet(left, constant(0)), robin(right, constant(2), constant(5))},
                                           sources_of_every_kind());
  SystemFile explicit_zero_flux = insulated;
  explicit_zero_flux.boundary_conditions.push_back(neumann(bottom, constant(0)));
  explicit_zero_flux.boundary_conditions.push_back(neumann(top, constant(0)));
  expect_agreement("insulated", insulated, false, &explicit_zero_flux);
}

}  // namespace
}  // namespace offsetmesh::fem2d::test
