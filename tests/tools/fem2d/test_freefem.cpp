// FreeFem++ and fem2d agree on the same mesh to 1e-8 relative in max norm, for steady Dirichlet,
// Neumann and Robin problems with two materials and piecewise-constant sources (both assemble
// the same terms with quadrature exact for P1 products). scripts/solvers/freefem.sh reads the
// medit mesh.mesh written here with post_process's convention (triangle label = material id,
// edge label = boundary group id, vertices in grid order).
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

void write_medit(const std::string& path, const Grid& g) {
  std::ofstream out(path);
  out.precision(17);
  out << "MeshVersionFormatted 2\nDimension 2\nVertices\n" << g.nodes.size() << "\n";
  for (const Vec2& p : g.nodes) out << p.x << " " << p.y << " 0\n";
  out << "Triangles\n" << g.triangles.size() << "\n";
  for (std::size_t e = 0; e < g.triangles.size(); ++e)
    out << g.triangles[e][0] + 1 << " " << g.triangles[e][1] + 1 << " " << g.triangles[e][2] + 1 << " "
        << g.triangle_material[e] << "\n";
  std::size_t edges = 0;
  for (const GroupedEdge& e : g.boundary_edges) edges += e.group > 0;
  out << "Edges\n" << edges << "\n";
  for (const GroupedEdge& e : g.boundary_edges)
    if (e.group > 0) out << e.a + 1 << " " << e.b + 1 << " " << e.group << "\n";
  out << "End\n";
}

// fem2d_convention: call the script as scripts/adapt calls a solver (GRID.json SYSTEM -o OUT --vtu VTU).
void expect_agreement(const std::string& name, const SystemFile& system, bool fem2d_convention = false) {
  const std::string dir = offsetmesh::test::scratch_dir("fem2d_freefem_" + name);
  // An unstructured-looking grid: the structured square with its interior nodes displaced.
  Grid grid = square_grid({.n = 20, .material = [](Vec2 c) { return c.x + 0.3 * c.y < 0.6 ? 1 : 2; }});
  for (Vec2& p : grid.nodes)
    if (p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1) {
      p.x += 0.01 * std::sin(17 * p.y);
      p.y += 0.01 * std::cos(13 * p.x);
    }
  write_medit(dir + "/mesh.mesh", grid);
  write_system_file(dir + "/system.json", system);
  const std::string script = offsetmesh::test::source_dir() + "/scripts/solvers/freefem.sh";
  const std::string args = fem2d_convention ? dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json --vtu " +
                                                   dir + "/solution.vtu -q"
                                             : dir + " " + dir + "/system.json " + dir + "/solution.json";
  ASSERT_EQ(offsetmesh::test::run_command(script + " " + args, dir + "/freefem.log"), 0) << read_file_text(dir + "/freefem.log");
  if (fem2d_convention) {
    EXPECT_NE(read_file_text(dir + "/solution.vtu").find("Name=\"temperature\""), std::string::npos);
  }
  const Solution ff = read_solution_file(dir + "/solution.json");
  ASSERT_EQ(ff.node_count, grid.nodes.size());
  EXPECT_EQ(ff.solver, "freefem");

  const HeatModel model = build_heat_model(grid, system, ModelOptions{});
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

}  // namespace
}  // namespace offsetmesh::fem2d::test
