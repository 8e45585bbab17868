// The hypre pieces shared by the one-rank AMG solver (linear_solver.cpp) and the distributed
// solve (distributed_solve.cpp); only in a build with hypre (OFFSETMESH_HAVE_HYPRE).
#pragma once

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include "tools/fem2d/linear_solver.hpp"

namespace offsetmesh::fem2d {

// Starts MPI (when no one has) and hypre, once per process.
void ensure_hypre_initialised();

// PCG on the residual 2-norm, preconditioned with one BoomerAMG V-cycle per iteration, both
// configured from the settings. The caller destroys both (HYPRE_ParCSRPCGDestroy, HYPRE_BoomerAMGDestroy).
void create_pcg_boomeramg(const SolverSettings& s, MPI_Comm comm, HYPRE_Solver& pcg, HYPRE_Solver& amg);

}  // namespace offsetmesh::fem2d
