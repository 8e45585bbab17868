// Boundary conditions: Neumann and Robin loads, Dirichlet values, and Dirichlet elimination that
// keeps the system symmetric: A_ff T_f = b_f - A_fd T_d.
#pragma once

#include <vector>

#include "tools/fem2d/assembly.hpp"

namespace offsetmesh::fem2d {

// Load from the boundary at time t: -int q0 phi_i on Neumann edges, int h Tamb phi_i on Robin edges.
Vector assemble_boundary_load(const HeatModel& model, double t);

// Nodes on Dirichlet edges. A node on two Dirichlet groups takes the value of the first group in
// model.boundaries (the lower group id); a node on a Dirichlet and a Neumann/Robin group is Dirichlet.
struct DirichletNodes {
  std::vector<int> nodes;          // sorted
  std::vector<int> boundary;       // per entry of `nodes`: index into model.boundaries giving its value
  std::vector<int> free_index;     // per grid node: index among free nodes, -1 when fixed
  std::vector<int> free_nodes;     // free index -> grid node
};

DirichletNodes find_dirichlet_nodes(const HeatModel& model);

// Sets T at the Dirichlet nodes to T0(x, y, t).
void apply_dirichlet_values(const HeatModel& model, const DirichletNodes& dirichlet, double t, Vector& T);

// The free-free block of A (same ordering as dirichlet.free_nodes).
SparseMatrix eliminate_dirichlet(const SparseMatrix& A, const DirichletNodes& dirichlet);

// b_f - A_fd T_d for the full right-hand side b and a full vector T holding the Dirichlet values.
Vector reduced_rhs(const SparseMatrix& A, const Vector& b, const Vector& T, const DirichletNodes& dirichlet);

// The full vector from the free unknowns, keeping T's Dirichlet values.
void scatter_free(const Vector& x_free, const DirichletNodes& dirichlet, Vector& T);

}  // namespace offsetmesh::fem2d
