#include "tools/fem2d/distributed_solve.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/fem2d/boundary_conditions.hpp"
#include "tools/fem2d/sources.hpp"
#include "tools/fem2d/transient.hpp"

#ifdef OFFSETMESH_HAVE_HYPRE
#include <HYPRE_IJ_mv.h>

#include "tools/fem2d/hypre_pcg.hpp"
#endif

namespace offsetmesh::fem2d {

namespace {

long launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const char* value = std::getenv(name)) {
      const long n = std::strtol(value, nullptr, 10);
      if (n > 0) return n;
    }
  }
  return 1;
}

}  // namespace

MpiWorld mpi_world() {
  static bool known = false;
  static MpiWorld world;
  if (known) return world;
  if (launcher_world_size() > 1) {
#ifdef OFFSETMESH_HAVE_HYPRE
    ensure_hypre_initialised();
    MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world.size);
#else
    throw UsageError("this fem2d is built without hypre and MPI: it runs on one rank only (start it without mpirun)");
#endif
  }
  known = true;
  return world;
}

std::vector<long> contiguous_row_split(long unknowns, int ranks) {
  std::vector<long> begin(static_cast<std::size_t>(ranks) + 1);
  for (int r = 0; r <= ranks; ++r) begin[static_cast<std::size_t>(r)] = unknowns * r / ranks;
  return begin;
}

void build_rows_model(const HeatModel& model, const std::vector<char>& owned, RowsModel& out) {
  const Grid& grid = *model.grid;
  out.grid = Grid();
  out.grid.nodes = grid.nodes;
  out.grid.materials = grid.materials;
  out.grid.regions = grid.regions;
  out.grid.groups = grid.groups;
  out.grid.boundary_edges = grid.boundary_edges;  // the boundaries' edge indices stay valid
  out.model = model;
  out.model.grid = &out.grid;
  out.model.triangle_material.clear();
  out.model.triangle_area.clear();
  auto touches = [&](int a) { return owned[static_cast<std::size_t>(a)] != 0; };
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const Triangle& t = grid.triangles[e];
    if (!touches(t[0]) && !touches(t[1]) && !touches(t[2])) continue;
    out.grid.triangles.push_back(t);
    if (e < grid.triangle_material.size()) out.grid.triangle_material.push_back(grid.triangle_material[e]);
    if (e < grid.triangle_region.size()) out.grid.triangle_region.push_back(grid.triangle_region[e]);
    out.model.triangle_material.push_back(model.triangle_material[e]);
    out.model.triangle_area.push_back(model.triangle_area[e]);
  }
  for (BoundaryModel& b : out.model.boundaries) {
    std::vector<int> kept;
    for (int ei : b.edges) {
      const GroupedEdge& edge = grid.boundary_edges[static_cast<std::size_t>(ei)];
      if (touches(edge.a) || touches(edge.b)) kept.push_back(ei);
    }
    b.edges = std::move(kept);
  }
  // Point sources are located on the whole grid (point_source_load): the sub-grid could find one
  // outside it, or in another triangle of a shared edge.
  std::erase_if(out.model.sources, [](const SourceModel& s) { return s.type == SourceType::point; });
}

Vector point_source_load(const HeatModel& model) {
  HeatModel points = model;
  std::erase_if(points.sources, [](const SourceModel& s) { return s.type != SourceType::point; });
  if (points.sources.empty()) return Vector::Zero(static_cast<Eigen::Index>(model.grid->nodes.size()));
  return assemble_source_load(points, 0);
}

#ifdef OFFSETMESH_HAVE_HYPRE

namespace {

// What one rank did, gathered on rank 0 for the log.
struct RankFigures {
  double rows = 0, nonzeros = 0, halo = 0, triangles = 0;
  double assemble_s = 0, setup_s = 0, solve_s = 0;           // wall
  double assemble_cpu = 0, setup_cpu = 0, solve_cpu = 0;     // the rank's process CPU (MPI's polling included)
};
constexpr int rank_figure_count = 10;

// The rank's rows of the free-free block, its part of the right-hand side, BoomerAMG-PCG on all
// ranks, and the rank's part of the solution.
struct RankSolve {
  RankFigures figures;
  std::vector<double> x;  // the rank's free unknowns
  int iterations = 0;
  double relative_residual = 0;
  double rhs_norm = 0;
};

// This rank's rows of the free-free block in hypre's numbering of the free unknowns (global,
// contiguous per rank), as HYPRE_IJMatrixSetValues takes them, and its part of the right-hand side.
struct RankRows {
  std::vector<HYPRE_Int> ncols, diag_sizes, offd_sizes;
  std::vector<HYPRE_BigInt> row_ids, cols;
  std::vector<double> vals, b;
};

// Assembly of this rank's rows only (the triangles and edges touching its nodes).
RankRows assemble_rank_rows(const HeatModel& model, const DirichletNodes& dirichlet, const Vector& point_loads,
                            HYPRE_BigInt lo, HYPRE_BigInt hi, RankFigures& figures) {
  const Stopwatch watch;
  const Grid& grid = *model.grid;
  const HYPRE_Int local = static_cast<HYPRE_Int>(hi - lo);
  std::vector<char> owned(grid.nodes.size(), 0);
  for (HYPRE_BigInt f = lo; f < hi; ++f) owned[static_cast<std::size_t>(dirichlet.free_nodes[static_cast<std::size_t>(f)])] = 1;
  RowsModel rows;
  SparseMatrix A;
  Vector F;
  {
    PhaseTimer timer("assemble the rank's rows", PhaseTimer::Report::wall_and_cpu);
    build_rows_model(model, owned, rows);
    A = assemble_interior_operator(rows.model);
    if (has_robin(rows.model)) add_robin_operator(rows.model, 0, A);
    F = assemble_source_load(rows.model, 0) + point_loads + assemble_boundary_load(rows.model, 0) +
        assemble_perfusion_load(rows.model);
  }
  Vector T = Vector::Zero(static_cast<Eigen::Index>(grid.nodes.size()));
  apply_dirichlet_values(model, dirichlet, 0, T);
  const Vector b_all = reduced_rhs(A, F, T, dirichlet);  // correct on this rank's rows
  figures.triangles = static_cast<double>(rows.grid.triangles.size());

  // A is symmetric, so the column of an owned node is its row.
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  RankRows r;
  r.ncols.resize(static_cast<std::size_t>(local));
  r.diag_sizes.resize(static_cast<std::size_t>(local));
  r.offd_sizes.resize(static_cast<std::size_t>(local));
  r.row_ids.resize(static_cast<std::size_t>(local));
  r.b.resize(static_cast<std::size_t>(local));
  std::vector<HYPRE_BigInt> halo;
  for (HYPRE_Int i = 0; i < local; ++i) {
    const HYPRE_BigInt f = lo + i;
    const int node = dirichlet.free_nodes[static_cast<std::size_t>(f)];
    r.row_ids[static_cast<std::size_t>(i)] = f;
    r.b[static_cast<std::size_t>(i)] = b_all[f];
    HYPRE_Int count = 0, in_diag = 0;
    for (int q = outer[node]; q < outer[node + 1]; ++q) {
      const int c = dirichlet.free_index[static_cast<std::size_t>(inner[q])];
      if (c < 0) continue;
      r.cols.push_back(c);
      r.vals.push_back(values[q]);
      ++count;
      if (c >= lo && c < hi) ++in_diag;
      else halo.push_back(c);
    }
    r.ncols[static_cast<std::size_t>(i)] = count;
    r.diag_sizes[static_cast<std::size_t>(i)] = in_diag;
    r.offd_sizes[static_cast<std::size_t>(i)] = count - in_diag;
  }
  std::sort(halo.begin(), halo.end());
  figures.halo = static_cast<double>(std::unique(halo.begin(), halo.end()) - halo.begin());
  figures.rows = local;
  figures.nonzeros = static_cast<double>(r.cols.size());
  figures.assemble_s = watch.wall_s();
  figures.assemble_cpu = watch.cpu_s();
  return r;
}

// Fault injection for the tests (tests/tools/fem2d/mpi_ranks_test.py): the rank named by
// OFFSETMESH_FEM2D_KILL_RANK dies here, between assembly and the first collective of the solve.
void kill_this_rank_if_asked() {
  if (const char* kill = std::getenv("OFFSETMESH_FEM2D_KILL_RANK")) {
    int me = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    if (std::atoi(kill) == me) std::raise(SIGKILL);
  }
}

// A hypre IJ vector over this rank's rows [lo, hi), set to `values`.
HYPRE_IJVector make_ij_vector(HYPRE_BigInt lo, HYPRE_BigInt hi, const std::vector<HYPRE_BigInt>& row_ids,
                              const std::vector<double>& values) {
  HYPRE_IJVector v = nullptr;
  HYPRE_IJVectorCreate(MPI_COMM_WORLD, lo, hi - 1, &v);
  HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
  HYPRE_IJVectorInitialize(v);
  HYPRE_IJVectorSetValues(v, static_cast<HYPRE_Int>(hi - lo), row_ids.data(), values.data());
  HYPRE_IJVectorAssemble(v);
  return v;
}

// BoomerAMG-PCG on all ranks over the rows; fills the rank's part of the solution and the figures.
void solve_rows_with_hypre(RankRows& rows, const SolveOptions& options, HYPRE_BigInt lo, HYPRE_BigInt hi, RankSolve& out) {
  const HYPRE_Int local = static_cast<HYPRE_Int>(hi - lo);
  Stopwatch watch;
  HYPRE_IJMatrix ij_A = nullptr;
  HYPRE_IJVector ij_b = nullptr, ij_x = nullptr;
  HYPRE_Solver pcg = nullptr, amg = nullptr;
  {
    std::optional<PhaseTimer> timer(std::in_place, "hypre matrix and BoomerAMG setup", PhaseTimer::Report::wall_and_cpu);
    HYPRE_IJMatrixCreate(MPI_COMM_WORLD, lo, hi - 1, lo, hi - 1, &ij_A);
    HYPRE_IJMatrixSetObjectType(ij_A, HYPRE_PARCSR);
    HYPRE_IJMatrixSetDiagOffdSizes(ij_A, rows.diag_sizes.data(), rows.offd_sizes.data());
    HYPRE_IJMatrixInitialize(ij_A);
    HYPRE_IJMatrixSetValues(ij_A, local, rows.ncols.data(), rows.row_ids.data(), rows.cols.data(), rows.vals.data());
    HYPRE_IJMatrixAssemble(ij_A);
    std::vector<HYPRE_BigInt>().swap(rows.cols);
    std::vector<double>().swap(rows.vals);
    ij_b = make_ij_vector(lo, hi, rows.row_ids, rows.b);
    ij_x = make_ij_vector(lo, hi, rows.row_ids, std::vector<double>(static_cast<std::size_t>(local), 0.0));
    HYPRE_ParCSRMatrix par_A = nullptr;
    HYPRE_ParVector par_b = nullptr, par_x = nullptr;
    HYPRE_IJMatrixGetObject(ij_A, reinterpret_cast<void**>(&par_A));
    HYPRE_IJVectorGetObject(ij_b, reinterpret_cast<void**>(&par_b));
    HYPRE_IJVectorGetObject(ij_x, reinterpret_cast<void**>(&par_x));
    create_pcg_boomeramg(options.solver, MPI_COMM_WORLD, pcg, amg);
    HYPRE_ParCSRPCGSetup(pcg, par_A, par_b, par_x);
    out.figures.setup_s = watch.wall_s();
    out.figures.setup_cpu = watch.cpu_s();

    timer.emplace("PCG solve", PhaseTimer::Report::wall_and_cpu);
    watch.restart();
    HYPRE_ParCSRPCGSolve(pcg, par_A, par_b, par_x);
  }
  HYPRE_Int iterations = 0;
  HYPRE_PCGGetNumIterations(pcg, &iterations);
  HYPRE_PCGGetFinalRelativeResidualNorm(pcg, &out.relative_residual);
  out.iterations = iterations;
  out.x.resize(static_cast<std::size_t>(local));
  HYPRE_IJVectorGetValues(ij_x, local, rows.row_ids.data(), out.x.data());
  out.figures.solve_s = watch.wall_s();
  out.figures.solve_cpu = watch.cpu_s();
  HYPRE_ParCSRPCGDestroy(pcg);
  HYPRE_BoomerAMGDestroy(amg);
  HYPRE_IJMatrixDestroy(ij_A);
  HYPRE_IJVectorDestroy(ij_b);
  HYPRE_IJVectorDestroy(ij_x);
}

RankSolve solve_rank_rows(const HeatModel& model, const SolveOptions& options, const DirichletNodes& dirichlet,
                          const Vector& point_loads, HYPRE_BigInt lo, HYPRE_BigInt hi) {
  RankSolve out;
  RankRows rows = assemble_rank_rows(model, dirichlet, point_loads, lo, hi, out.figures);
  kill_this_rank_if_asked();
  solve_rows_with_hypre(rows, options, lo, hi, out);
  double local_norm2 = 0;
  for (double v : rows.b) local_norm2 += v * v;
  MPI_Allreduce(&local_norm2, &out.rhs_norm, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

// Rank 0's part once T is known on every node: gradients and the heat balance (rank 0 holds the
// whole grid; the balance needs the conduction operator on every node).
void finish_on_root(const HeatModel& model, const Vector& T, SolveResult& r) {
  const SparseMatrix K_int = assemble_interior_operator(model);
  r.steps.push_back(make_step(*model.grid, 0, T));
  StepState state;
  state.T1 = &T;
  r.balance = compute_heat_balance(model, SparsityPattern(), K_int, nullptr, state, &r.steps.back().grad);
}

// Every rank's figures on rank 0, one log line per rank; the phase times are the slowest rank's
// (a phase ends when it does).
void log_rank_figures(const MpiWorld& world, const RankSolve& rank, double gather_s, SolveResult& r) {
  const RankFigures& f = rank.figures;
  const double mine[rank_figure_count] = {f.rows,       f.nonzeros, f.halo,         f.triangles, f.assemble_s,
                                          f.setup_s,    f.solve_s,  f.assemble_cpu, f.setup_cpu, f.solve_cpu};
  std::vector<double> all(world.root() ? static_cast<std::size_t>(rank_figure_count * world.size) : 0);
  MPI_Gather(mine, rank_figure_count, MPI_DOUBLE, all.data(), rank_figure_count, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (!world.root()) return;
  double assemble_s = 0, setup_s = 0, solve_s = 0;
  for (int q = 0; q < world.size; ++q) {
    const double* g = all.data() + rank_figure_count * q;
    char line[256];
    std::snprintf(line, sizeof line,
                  "rank %d of %d: %.0f rows, %.0f nonzeros, %.0f interface unknowns of other ranks, %.0f triangles; "
                  "assemble %.3f s (CPU %.3f s), setup %.3f s (CPU %.3f s), solve %.3f s (CPU %.3f s)",
                  q, world.size, g[0], g[1], g[2], g[3], g[4], g[7], g[5], g[8], g[6], g[9]);
    log_verbose(line);
    assemble_s = std::max(assemble_s, g[4]);
    setup_s = std::max(setup_s, g[5]);
    solve_s = std::max(solve_s, g[6]);
  }
  log_verbose("CG: " + std::to_string(rank.iterations) + " iterations on " + std::to_string(world.size) +
              " ranks, relative residual " + std::to_string(rank.relative_residual) + "; gather " +
              std::to_string(gather_s) + " s");
  r.assemble_s = assemble_s;
  r.factor_s = setup_s;
  r.solve_s = solve_s + gather_s;
}

// The solution's free unknowns on rank 0 (empty elsewhere); `gather_s` the wall time it took.
std::vector<double> gather_free_unknowns(const MpiWorld& world, const std::vector<long>& split, const RankSolve& rank,
                                         long unknowns, double& gather_s) {
  std::vector<int> counts(static_cast<std::size_t>(world.size)), displs(static_cast<std::size_t>(world.size));
  for (int q = 0; q < world.size; ++q) {
    counts[static_cast<std::size_t>(q)] = static_cast<int>(split[static_cast<std::size_t>(q) + 1] - split[static_cast<std::size_t>(q)]);
    displs[static_cast<std::size_t>(q)] = static_cast<int>(split[static_cast<std::size_t>(q)]);
  }
  const Stopwatch gather_watch;
  std::vector<double> x_free(world.root() ? static_cast<std::size_t>(unknowns) : 0);
  MPI_Gatherv(rank.x.data(), static_cast<int>(rank.x.size()), MPI_DOUBLE, x_free.data(), counts.data(), displs.data(),
              MPI_DOUBLE, 0, MPI_COMM_WORLD);
  gather_s = gather_watch.wall_s();
  return x_free;
}

// solve_rank_rows, or every rank stopped: the other ranks wait in hypre's collectives, so an
// error on one rank aborts them all, before anyone writes.
RankSolve solve_rank_rows_or_abort(const HeatModel& model, const SolveOptions& options, const DirichletNodes& dirichlet,
                                   const Vector& point_loads, long lo, long hi, const MpiWorld& world) {
  try {
    return solve_rank_rows(model, options, dirichlet, point_loads, lo, hi);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[fem2d] error: rank %d of %d: %s; stopping every rank, no solution written\n", world.rank,
                 world.size, e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return {};
}

}  // namespace

SolveResult solve_steady_distributed(const HeatModel& model, const SolveOptions& options, const MpiWorld& world) {
  if (options.solver.kind == SolverKind::direct)
    throw UsageError("--solver direct runs on one rank; on " + std::to_string(world.size) +
                     " ranks fem2d solves with --solver amg (or auto)");
  const Grid& grid = *model.grid;
  SolveResult r;
  const DirichletNodes dirichlet = find_dirichlet_nodes(model);
  r.unknowns = static_cast<long>(dirichlet.free_nodes.size());
  r.solver_name = "hypre-boomeramg-pcg";
  const std::vector<long> split = contiguous_row_split(r.unknowns, world.size);
  const long lo = split[static_cast<std::size_t>(world.rank)], hi = split[static_cast<std::size_t>(world.rank) + 1];
  Vector T = Vector::Zero(static_cast<Eigen::Index>(grid.nodes.size()));
  apply_dirichlet_values(model, dirichlet, 0, T);

  if (r.unknowns == 0) {  // every node fixed: nothing to solve, rank 0 writes the Dirichlet values
    if (world.root()) finish_on_root(model, T, r);
    return r;
  }
  // Before any collective: an error here (a point outside the grid) is the same on every rank.
  const Vector point_loads = point_source_load(model);
  const RankSolve rank = solve_rank_rows_or_abort(model, options, dirichlet, point_loads, lo, hi, world);
  r.iterations = rank.iterations;
  double gather_s = 0;
  const std::vector<double> x_free = gather_free_unknowns(world, split, rank, r.unknowns, gather_s);
  log_rank_figures(world, rank, gather_s, r);
  if (!(rank.relative_residual <= options.solver.amg_relative_tolerance * 10) && rank.rhs_norm > 0) {
    std::ostringstream m;  // the same on every rank: the residual is global
    m << "AMG-preconditioned CG on " << world.size << " ranks did not converge: relative residual "
      << rank.relative_residual << " after " << rank.iterations << " iterations";
    throw InputError(m.str());
  }
  if (!world.root()) return r;

  scatter_free(Eigen::Map<const Vector>(x_free.data(), static_cast<Eigen::Index>(x_free.size())), dirichlet, T);
  PhaseTimer timer("gradient recovery and heat balance (rank 0)", PhaseTimer::Report::wall_and_cpu);
  finish_on_root(model, T, r);
  return r;
}

#else

SolveResult solve_steady_distributed(const HeatModel&, const SolveOptions&, const MpiWorld&) {
  throw UsageError("this fem2d is built without hypre and MPI: it runs on one rank only (start it without mpirun)");
}

#endif

}  // namespace offsetmesh::fem2d
