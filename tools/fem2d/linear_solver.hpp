// Linear solvers for the symmetric positive definite systems of fem2d:
//   direct: CHOLMOD Cholesky (SuiteSparse, through Eigen's CholmodSupport), simplicial up to 60k
//           unknowns and supernodal above, AMD ordering by default, METIS nested dissection on request;
//   amg:    conjugate gradients preconditioned with hypre's BoomerAMG (serial use of the IJ interface).
// `auto` picks direct up to `direct_max_unknowns` and amg above (see linear_solver.cpp for the
// measurement behind the default).
#pragma once

#include <memory>
#include <string>

#include "tools/fem2d/assembly.hpp"
#include "tools/fem2d/boundary_conditions.hpp"

namespace offsetmesh::fem2d {

enum class SolverKind { automatic, direct, amg };

SolverKind parse_solver_kind(const std::string& text);  // "auto" | "direct" | "amg"; UsageError otherwise

struct SolverSettings {
  SolverKind kind = SolverKind::automatic;
  long direct_max_unknowns = 200000;
  std::string direct_ordering = "auto";  // auto (= amd, see linear_solver.cpp), amd, metis
  // On the residual 2-norm relative to the rhs norm. 1e-10 keeps the algebraic error (3e-11
  // relative against CHOLMOD) far below the tests' 1e-8 and the discretisation error (1e-6 at
  // 1M nodes); see linear_solver.cpp.
  double amg_relative_tolerance = 1e-10;
  int amg_max_iterations = 500;
  int amg_aggressive_levels = 1;         // BoomerAMG levels with aggressive coarsening (cheaper setup, less memory)
  // BoomerAMG knobs (hypre's numbering; see linear_solver.cpp for the measurements behind the defaults).
  double amg_strong_threshold = 0.25;    // strength of connection
  int amg_coarsen_type = 10;             // 10 HMIS, 8 PMIS, 6 Falgout
  int amg_interp_type = 6;               // 6 extended+i
  int amg_max_interp_elements = 4;       // P max elements per row
  int amg_relax_type = 6;                // all levels unless amg_relax_down/up: 6 symmetric hybrid GS
  int amg_relax_down = 3;                // smoother of the down cycle (-1: amg_relax_type): 3 forward hybrid GS
  int amg_relax_up = 4;                  // smoother of the up cycle (-1: amg_relax_type): 4 backward hybrid GS
                                         // (down and up are each other's adjoint: the V-cycle stays SPD)
  int amg_relax_order = 0;               // 0 lexicographic, 1 C/F order
  int amg_num_sweeps = 1;                // smoother sweeps per level, down and up
  int amg_agg_interp_type = 4;           // interpolation on aggressive levels: 4 multipass, 1 2-stage ext+i, ...
  int amg_agg_max_interp_elements = 0;   // P max elements on aggressive levels (0: no limit)
  int amg_num_paths = 1;                 // paths for the strength of aggressive coarsening (2: less aggressive)
  double amg_trunc_factor = 0;           // interpolation truncation factor
  int amg_keep_transpose = 0;            // 1: keep P^T (faster restriction)
  int amg_rap2 = 0;                      // 1: coarse operators as two products
  int amg_cycle_type = 1;                // 1 V, 2 W
  int amg_cheby_order = 2;               // relax type 16: polynomial degree
  int amg_max_coarse_size = 9;           // coarsest level at most this many unknowns
  int amg_print_level = 0;               // hypre's statistics on stdout (1: setup, 3: setup and iterations)
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Factors (direct) or sets up the preconditioner (amg) for A (n by n, SPD, both triangles stored).
  virtual void factor(const SparseMatrix& A) = 0;
  // Factors the free-free block of A (A on all grid nodes, the Dirichlet rows and columns left
  // out, free unknowns numbered as in dirichlet.free_nodes). The default builds the block with
  // eliminate_dirichlet; amg copies it into hypre's matrix directly (no intermediate matrix).
  virtual void factor_free(const SparseMatrix& A, const DirichletNodes& dirichlet);
  // Solves A x = b for the A of the last factor(); throws InputError when it fails.
  virtual Vector solve(const Vector& b) = 0;
  virtual std::string name() const = 0;  // "cholmod" or "hypre-boomeramg-pcg"
  int last_iterations = 0;               // amg: PCG iterations of the last solve
  double last_relative_residual = 0;     // amg: its final relative residual
};

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings, long unknowns);

bool amg_available();  // false when built without hypre

}  // namespace offsetmesh::fem2d
