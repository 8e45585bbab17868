// fem2d across MPI ranks (mpirun -np N fem2d ...): the steady system's rows split between the
// ranks, assembled by each rank for its own rows, solved with hypre's distributed ParCSR
// BoomerAMG-PCG, the solution gathered on rank 0, which alone recovers gradients, balances the
// heat and writes the files. One rank (no launcher, or -np 1) never enters this path.
//
// Partition: a contiguous split of the free unknowns in the grid's node order, which is
// post_process's reverse Cuthill-McKee order (a level-set order: each cut crosses one RCM level, so
// the interface is a front of the grid, O(sqrt N) nodes on a 2D grid). hypre's ParCSR numbers the
// rows of a rank contiguously, so this split needs no renumbering. See docs/scale.md for the
// measured interface and its cost per iteration.
#pragma once

#include <vector>

#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d {

struct MpiWorld {
  int rank = 0;
  int size = 1;
  bool root() const { return rank == 0; }
};

// The world of this process. Under a launcher with more than one rank (Open MPI's
// OMPI_COMM_WORLD_SIZE, or PMI_SIZE) this starts MPI; otherwise {0, 1} without starting it (a
// one-rank run starts MPI only when it uses hypre, as before). Throws UsageError when started on
// several ranks by a build without hypre.
MpiWorld mpi_world();

// Rows [begin[r], begin[r + 1]) of the free unknowns belong to rank r (size + 1 entries): an even
// contiguous split of `unknowns`.
std::vector<long> contiguous_row_split(long unknowns, int ranks);

// The triangles and boundary edges of `model` that touch a node with owned[node] set, as a model
// of its own on a grid with every node (same numbering) and only those triangles. Its assembled
// rows of the owned nodes equal the full model's (every element of such a row is kept); the other
// rows are partial and not used. Point sources are left out (point_source_load).
struct RowsModel {
  Grid grid;
  HeatModel model;
};
void build_rows_model(const HeatModel& model, const std::vector<char>& owned, RowsModel& out);
// The load of the point sources alone, on the whole grid (as one rank assembles it).
Vector point_source_load(const HeatModel& model);

// The steady solve on world.size ranks. Rank 0's result is the one-rank result's equal (to the
// solver tolerance); the other ranks' results have no steps. A fault on one rank (an exception in
// assembly or the solver) aborts every rank (MPI_Abort), so none writes a file.
SolveResult solve_steady_distributed(const HeatModel& model, const SolveOptions& options, const MpiWorld& world);

}  // namespace offsetmesh::fem2d
