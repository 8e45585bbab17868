// Linear solvers for the symmetric positive definite systems of fem2d:
//   direct: CHOLMOD supernodal Cholesky (SuiteSparse, through Eigen's CholmodSupport), AMD
//           ordering by default, METIS nested dissection on request;
//   amg:    conjugate gradients preconditioned with hypre's BoomerAMG (serial use of the IJ interface).
// `auto` picks direct up to `direct_max_unknowns` and amg above (see linear_solver.cpp for the
// measurement behind the default).
#pragma once

#include <memory>
#include <string>

#include "tools/fem2d/assembly.hpp"

namespace offsetmesh::fem2d {

enum class SolverKind { automatic, direct, amg };

SolverKind parse_solver_kind(const std::string& text);  // "auto" | "direct" | "amg"; UsageError otherwise

struct SolverSettings {
  SolverKind kind = SolverKind::automatic;
  long direct_max_unknowns = 200000;
  std::string direct_ordering = "auto";  // auto (= amd, see linear_solver.cpp), amd, metis
  double amg_relative_tolerance = 1e-12;  // on the residual norm relative to the rhs norm
  int amg_max_iterations = 500;
  int amg_aggressive_levels = 1;         // BoomerAMG levels with aggressive coarsening (cheaper setup, less memory)
  // BoomerAMG knobs (hypre's numbering; see linear_solver.cpp for the measurements behind the defaults).
  double amg_strong_threshold = 0.25;    // strength of connection
  int amg_coarsen_type = 10;             // 10 HMIS, 8 PMIS, 6 Falgout
  int amg_interp_type = 6;               // 6 extended+i
  int amg_max_interp_elements = 4;       // P max elements per row
  int amg_relax_type = 6;                // 6 symmetric hybrid Gauss-Seidel (keeps PCG's preconditioner SPD)
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Factors (direct) or sets up the preconditioner (amg) for A (n by n, SPD, both triangles stored).
  virtual void factor(const SparseMatrix& A) = 0;
  // Solves A x = b for the A of the last factor(); throws InputError when it fails.
  virtual Vector solve(const Vector& b) = 0;
  virtual std::string name() const = 0;  // "cholmod" or "hypre-boomeramg-pcg"
  int last_iterations = 0;               // amg: PCG iterations of the last solve
};

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings, long unknowns);

bool amg_available();  // false when built without hypre

}  // namespace offsetmesh::fem2d
