// Assembly of the P1 system on the grid. The sparsity pattern is built once from the triangles
// (linear time, no triplet sort) and every matrix shares it, so K, M and their combinations are
// sums of value arrays.
//   K_int  (#nodes by #nodes): conduction  int k grad(phi_j) . grad(phi_i)  +  perfusion  int omega phi_j phi_i
//   K_bnd  (#nodes by #nodes): Robin  int_edges h phi_j phi_i
//   M      (#nodes by #nodes): capacity  int c phi_j phi_i  (consistent mass)
// Element integrals are exact for piecewise-constant coefficients.
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "tools/fem2d/heat_model.hpp"

namespace offsetmesh::fem2d {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vector = Eigen::VectorXd;

struct SparsityPattern {
  SparseMatrix matrix;               // the pattern with zero values, columns sorted
  std::vector<int> triangle_slots;   // 9 per triangle: value index of local entry (row a, column b) at [9e+3b+a]
};

// Threads for the element loops (pattern, K, M): one below parallel_assembly_min_triangles
// triangles (a thread start costs more than the loop), else the hardware's threads up to
// max_assembly_threads. Results do not depend on it: see assembly.cpp.
constexpr std::size_t parallel_assembly_min_triangles = 20000;
constexpr int max_assembly_threads = 8;
int assembly_threads(std::size_t triangles);
// Caps the assembly threads (0: the hardware's; 1: serial), e.g. to measure the second core's gain.
void set_assembly_thread_limit(int limit);

SparsityPattern build_sparsity_pattern(const Grid& grid);

// Value index of entry (row, col) of the pattern; the entry must exist.
int pattern_slot(const SparseMatrix& pattern, int row, int col);

SparseMatrix assemble_interior_operator(const HeatModel& model, const SparsityPattern& pattern);
// The same matrix, bitwise, built with its pattern in one pass over the columns (no per-triangle
// slot table: what a steady solve needs, 72 MB and a pass less at 1M nodes).
SparseMatrix assemble_interior_operator(const HeatModel& model);
SparseMatrix assemble_capacity(const HeatModel& model, const SparsityPattern& pattern);
// Robin terms at time t (zero matrix on the same pattern when there is no Robin boundary).
SparseMatrix assemble_robin_operator(const HeatModel& model, const SparsityPattern& pattern, double t);
// Adds the Robin terms at time t into A, a matrix on the grid's sparsity pattern (in place: no
// sparse sum, no second matrix).
void add_robin_operator(const HeatModel& model, double t, SparseMatrix& A);
// K_int plus the Robin terms at time t: the full conduction operator.
SparseMatrix with_robin(const HeatModel& model, const SparseMatrix& K_int, double t);
// y += (Robin operator at time t) T, edge by edge, without a matrix.
void add_robin_product(const HeatModel& model, double t, const Vector& T, Vector& y);
bool has_robin(const HeatModel& model);  // a Robin group with edges on the grid

// Load from perfusion: int omega Ta phi_i.
Vector assemble_perfusion_load(const HeatModel& model);

}  // namespace offsetmesh::fem2d
