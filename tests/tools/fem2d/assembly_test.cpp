// Parallel assembly: the sparsity pattern, the conduction + perfusion operator and the capacity
// matrix are bitwise the same on one thread and on several (each entry is summed in triangle
// order whatever the thread count), and equal to a plain triplet assembly of the same element
// matrices; a grid above the parallel threshold so that the threaded path runs.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cstring>
#include <vector>

#include "tests/tools/fem2d/test_grids.hpp"
#include "tools/fem2d/assembly.hpp"

namespace offsetmesh::fem2d::test {
namespace {

SystemFile problem() {
  return system_with({material(1, "a", 1.0, 2.0), material(2, "b", 30.0, 1.5, 0.8, 37)}, {dirichlet(left, constant(20)), neumann(bottom, constant(0)), neumann(top, constant(0)), neumann(right, constant(1))}, {});
}

Grid big_grid() {
  // 120 x 120 cells: 28,800 triangles (above parallel_assembly_min_triangles), two materials.
  return square_grid({.n = 120, .material = [](Vec2 c) { return c.x + 0.3 * c.y < 0.6 ? 1 : 2; }});
}

bool bitwise_equal(const SparseMatrix& a, const SparseMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  return std::memcmp(a.outerIndexPtr(), b.outerIndexPtr(), sizeof(int) * std::size_t(a.cols() + 1)) == 0 &&
         std::memcmp(a.innerIndexPtr(), b.innerIndexPtr(), sizeof(int) * std::size_t(a.nonZeros())) == 0 &&
         std::memcmp(a.valuePtr(), b.valuePtr(), sizeof(double) * std::size_t(a.nonZeros())) == 0;
}

TEST(Fem2dAssembly, ThreadCountDoesNotChangeABit) {
  const Grid grid = big_grid();
  ASSERT_GE(grid.triangles.size(), parallel_assembly_min_triangles);
  const HeatModel model = build_heat_model(grid, problem(), ModelOptions{});

  set_assembly_thread_limit(1);
  ASSERT_EQ(assembly_threads(grid.triangles.size()), 1);
  const SparsityPattern p1 = build_sparsity_pattern(grid);
  const SparseMatrix K1 = assemble_interior_operator(model, p1), M1 = assemble_capacity(model, p1);

  for (int threads : {2, 3}) {
    set_assembly_thread_limit(threads);
    const SparsityPattern pn = build_sparsity_pattern(grid);
    EXPECT_EQ(pn.triangle_slots, p1.triangle_slots) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(pn.matrix, p1.matrix)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(assemble_interior_operator(model, pn), K1)) << threads << " threads";
    EXPECT_TRUE(bitwise_equal(assemble_capacity(model, pn), M1)) << threads << " threads";
    // The one-pass operator of the steady solve (pattern and values per column, no slot table).
    EXPECT_TRUE(bitwise_equal(assemble_interior_operator(model), K1)) << threads << " threads";
  }
  set_assembly_thread_limit(1);
  EXPECT_TRUE(bitwise_equal(assemble_interior_operator(model), K1)) << "1 thread";
  set_assembly_thread_limit(0);

  // Against triplets of the same element matrices (summed by Eigen in its own order: equal to
  // round-off), and symmetric.
  std::vector<Eigen::Triplet<double>> triplets;
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const Triangle& t = grid.triangles[e];
    const MaterialModel& mat = model.materials[model.triangle_material[e]];
    const double area = model.triangle_area[e];
    const Vec2 p0 = grid.nodes[t[0]], p1n = grid.nodes[t[1]], p2 = grid.nodes[t[2]];
    const double gx[3] = {p1n.y - p2.y, p2.y - p0.y, p0.y - p1n.y};
    const double gy[3] = {p2.x - p1n.x, p0.x - p2.x, p1n.x - p0.x};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const double k = (gx[a] * (mat.k[0] * gx[b] + mat.k[1] * gy[b]) + gy[a] * (mat.k[2] * gx[b] + mat.k[3] * gy[b])) / (4 * area);
        triplets.emplace_back(t[a], t[b], k + mat.omega * area * (a == b ? 1.0 / 6 : 1.0 / 12));
      }
  }
  SparseMatrix K_ref(K1.rows(), K1.cols());
  K_ref.setFromTriplets(triplets.begin(), triplets.end());
  EXPECT_LT((K_ref - K1).norm(), 1e-13 * K_ref.norm());
  EXPECT_LT((SparseMatrix(K1.transpose()) - K1).norm(), 1e-14 * K1.norm());
}

}  // namespace
}  // namespace offsetmesh::fem2d::test
