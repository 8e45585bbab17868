#include "tools/fem2d/linear_solver.hpp"

#include <Eigen/CholmodSupport>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"

#ifdef OFFSETMESH_HAVE_HYPRE
#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <HYPRE_utilities.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include "tools/fem2d/hypre_pcg.hpp"
#else
#include <Eigen/IterativeLinearSolvers>
#endif

namespace offsetmesh::fem2d {

SolverKind parse_solver_kind(const std::string& text) {
  if (text == "auto") return SolverKind::automatic;
  if (text == "direct") return SolverKind::direct;
  if (text == "amg") return SolverKind::amg;
  throw UsageError("--solver must be auto, direct or amg, not '" + text + "'");
}

void LinearSolver::factor_free(const SparseMatrix& A, const DirichletNodes& dirichlet) {
  factor(eliminate_dirichlet(A, dirichlet));
}

namespace {

// Ordering for direct_ordering = "auto": AMD. Measured on the bench problem (structured P1 square,
// shared 2-core machine): 250k unknowns AMD 0.4 s ordering + 3.1 s numeric vs METIS 4.3 s + 2.2 s;
// 1M unknowns AMD 1.9 s + 21 s vs METIS 18.8 s + 9.3 s (CHOLMOD's METIS path spends most of its
// time in the ordering). METIS stays available as "metis".

// Factorisation: CHOLMOD's simplicial LL^T up to simplicial_max_unknowns, its supernodal LL^T
// (BLAS-3 on dense blocks) above. Measured on the blade loop's grids (AMD, one BLAS thread, CPU s,
// analysis + numeric): 12,884 nodes supernodal 0.047-0.056, simplicial 0.024-0.025 (whole fem2d
// 0.09-0.10 -> 0.06); 45,857 nodes 0.21-0.27 against 0.13; 90,656 nodes 0.42 against 0.36, about
// even (the simplicial flops grow faster). At these sizes the supernodes are small and the BLAS
// calls on them cost more than they save. The two agree to 1.1e-14 relative in T and 2.3e-14 in its
// gradient (12,884 nodes; 2.5e-14 and 9.3e-14 at 45,857), and the simplicial factorisation calls
// no BLAS, so its bits do not depend on OPENBLAS_NUM_THREADS (the supernodal one's do).
constexpr long simplicial_max_unknowns = 60000;

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(const SolverSettings& s) : settings_(s) {
    if (s.direct_ordering != "auto" && s.direct_ordering != "amd" && s.direct_ordering != "metis")
      throw UsageError("direct ordering must be auto, amd or metis, not '" + s.direct_ordering + "'");
  }
  void factor(const SparseMatrix& A) override {
    simplicial_ = A.rows() <= simplicial_max_unknowns;
    if (simplicial_)
      run(simplicial_chol_, A, "simplicial");
    else
      run(chol_, A, "supernodal");
  }
  Vector solve(const Vector& b) override {
    Vector x = simplicial_ ? Vector(simplicial_chol_.solve(b)) : Vector(chol_.solve(b));
    if ((simplicial_ ? simplicial_chol_.info() : chol_.info()) != Eigen::Success) throw InputError("CHOLMOD solve failed");
    return x;
  }
  std::string name() const override { return "cholmod"; }

 private:
  template <class Factorisation>
  void run(Factorisation& chol, const SparseMatrix& A, const char* kind) {
    const bool metis = settings_.direct_ordering == "metis";
    chol.cholmod().nmethods = 1;
    chol.cholmod().method[0].ordering = metis ? CHOLMOD_METIS : CHOLMOD_AMD;
    chol.cholmod().postorder = 1;
    {
      PhaseTimer timer(std::string("cholmod ordering and symbolic analysis (") + (metis ? "metis" : "amd") + ", " +
                           kind + ")",
                       PhaseTimer::Report::wall_and_cpu);
      chol.analyzePattern(A);
    }
    {
      PhaseTimer timer("cholmod numeric factorisation", PhaseTimer::Report::wall_and_cpu);
      chol.factorize(A);
    }
    if (chol.info() != Eigen::Success)
      throw InputError("the system matrix is not positive definite (CHOLMOD factorisation failed); check that k > 0 "
                       "and that the problem has a Dirichlet or Robin boundary or perfusion");
  }

  SolverSettings settings_;
  bool simplicial_ = false;
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> chol_;
  Eigen::CholmodSimplicialLLT<SparseMatrix, Eigen::Lower> simplicial_chol_;
};

#ifdef OFFSETMESH_HAVE_HYPRE

}  // namespace

// hypre is built with MPI; fem2d runs it on one process (MPI_COMM_WORLD of a singleton) unless
// started by a launcher on several ranks (distributed_solve.hpp).
void ensure_hypre_initialised() {
  static bool done = false;
  if (done) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    // Open MPI's singleton start (no mpirun) forks a supporting daemon (orted) and opens every
    // transport: 0.6 s wall at 1M nodes, the fork copying the page tables of the assembled
    // system. One process needs neither: no daemon, only the self transport (MPI_Init 0.6 -> 0.1
    // s wall). Only outside a launcher, and a value the user set is kept (setenv without overwrite).
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_RANK") && !std::getenv("PMIX_RANK")) {
      setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
      setenv("OMPI_MCA_pml", "ob1", 0);
      setenv("OMPI_MCA_btl", "self", 0);
    }
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SINGLE, &provided);
    std::atexit([] {
      int finalised = 0;
      MPI_Finalized(&finalised);
      if (!finalised) MPI_Finalize();
    });
  }
  HYPRE_Init();
  done = true;
}

// BoomerAMG defaults (SolverSettings), measured on two 1M-unknown problems: the structured
// square of bench/fem2d_bench --cells 999 (two materials k = 1 / 10) and the 1M-node blade grid
// of the pipeline (unstructured, --grid/--system); CPU seconds setup + PCG on the shared 2-core
// machine (load 7-11; the PCG times vary by +-15% between identical runs):
//                                                              square            blade
//   HMIS + ext+i, P max 4, theta 0.25, hybrid sym. GS, 1e-12:  1.37 + 10 its 2.47
//   + one level of aggressive coarsening (multipass):          0.87 + 19 its 2.45  0.92 + 21 its 2.43
//   + forward GS down / backward GS up (3 / 4, relax 6 does both each way: half the smoothing),
//     relative residual 1e-10 (the defaults):                  0.62 + 18 its 1.80  0.70 + 19 its 1.57-1.81
//   same with two paths for the aggressive strength:           0.71 + 10 its 1.17  0.74 + 21 its 1.84-1.94
// Two paths coarsen the square 4:1 instead of 9:1 but the blade 9:1 either way, so they help only
// on structured grids; the pipeline's grids are unstructured, so one path (hypre's default).
// Measured and not taken (square unless named; tol 1e-12 before the relax change): PMIS 11 its
// 2.20 (setup 1.68); theta 0.5 15 its 4.05; P max 3 14 its 3.07; two aggressive levels 29 its
// 3.9; l1-GS (relax 8) as GS; C/F relaxation order no gain; Chebyshev (16) 19 its 2.76; 2-stage
// ext+i on the aggressive level (agg interp 1, 5, 6): blade 23-24 its at setup 1.65; keep P^T,
// RAP2: no gain. Blade, tol 1e-10: no aggressive level 9 its 1.37 but setup 1.43 (2.80 in all;
// with interp 3 / 0 / 8 / 14 / 17 / 18: 2.8-3.0); 3 or 4 paths 12 its, setup 1.15 (2.73); two
// sweeps 17 its 1.94; W-cycle 18 its 1.84; theta 0.5 20 its; 1 or 2 F-cycles as CG's initial
// guess save 2-3 iterations for the price of 2-3.
// Accuracy against CHOLMOD on the same system (--compare-direct 1), max relative difference: the
// square at 250k 1.9e-10 at 1e-10 (17 its; 8.5e-12 at 1e-12, 5.6e-10 at 1e-9); the 1M blade
// 8.3e-10 at 1e-10. The tests ask 1e-8; the discretisation error at these h is of order 1e-6.
void create_pcg_boomeramg(const SolverSettings& s, MPI_Comm comm, HYPRE_Solver& pcg, HYPRE_Solver& amg) {
  HYPRE_ParCSRPCGCreate(comm, &pcg);
  HYPRE_PCGSetTol(pcg, s.amg_relative_tolerance);
  HYPRE_PCGSetMaxIter(pcg, s.amg_max_iterations);
  HYPRE_PCGSetTwoNorm(pcg, 1);
  HYPRE_PCGSetPrintLevel(pcg, 0);
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetPrintLevel(amg, s.amg_print_level);
  HYPRE_BoomerAMGSetCoarsenType(amg, s.amg_coarsen_type);
  HYPRE_BoomerAMGSetInterpType(amg, s.amg_interp_type);
  HYPRE_BoomerAMGSetPMaxElmts(amg, s.amg_max_interp_elements);
  HYPRE_BoomerAMGSetAggNumLevels(amg, s.amg_aggressive_levels);
  HYPRE_BoomerAMGSetStrongThreshold(amg, s.amg_strong_threshold);
  HYPRE_BoomerAMGSetRelaxType(amg, s.amg_relax_type);
  if (s.amg_relax_down >= 0) HYPRE_BoomerAMGSetCycleRelaxType(amg, s.amg_relax_down, 1);
  if (s.amg_relax_up >= 0) HYPRE_BoomerAMGSetCycleRelaxType(amg, s.amg_relax_up, 2);
  HYPRE_BoomerAMGSetRelaxOrder(amg, s.amg_relax_order);
  HYPRE_BoomerAMGSetCycleNumSweeps(amg, s.amg_num_sweeps, 1);
  HYPRE_BoomerAMGSetCycleNumSweeps(amg, s.amg_num_sweeps, 2);
  HYPRE_BoomerAMGSetAggInterpType(amg, s.amg_agg_interp_type);
  HYPRE_BoomerAMGSetAggPMaxElmts(amg, s.amg_agg_max_interp_elements);
  HYPRE_BoomerAMGSetNumPaths(amg, s.amg_num_paths);
  HYPRE_BoomerAMGSetTruncFactor(amg, s.amg_trunc_factor);
  HYPRE_BoomerAMGSetKeepTranspose(amg, s.amg_keep_transpose);
  HYPRE_BoomerAMGSetRAP2(amg, s.amg_rap2);
  HYPRE_BoomerAMGSetCycleType(amg, s.amg_cycle_type);
  HYPRE_BoomerAMGSetChebyOrder(amg, s.amg_cheby_order);
  HYPRE_BoomerAMGSetMaxCoarseSize(amg, s.amg_max_coarse_size);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
  HYPRE_PCGSetPrecond(pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                      reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), amg);
}

namespace {

class HypreAmgSolver final : public LinearSolver {
 public:
  explicit HypreAmgSolver(const SolverSettings& s) : settings_(s) { ensure_hypre_initialised(); }
  ~HypreAmgSolver() override { release(); }

  void factor(const SparseMatrix& A) override {
    release();
    setup(A, nullptr, static_cast<HYPRE_Int>(A.rows()));
  }

  void factor_free(const SparseMatrix& A, const DirichletNodes& dirichlet) override {
    if (dirichlet.nodes.empty()) return factor(A);
    release();
    setup(A, &dirichlet, static_cast<HYPRE_Int>(dirichlet.free_nodes.size()));
  }

  // The ParCSR matrix is filled directly (one process: all of the matrix is the diagonal block,
  // no off-process columns). A is symmetric, so its CSC columns are the CSR rows; each row is
  // written with its diagonal entry first, as hypre's smoothers expect. With `dirichlet`, only
  // the free rows and columns, renumbered. The IJ interface cost 0.3 CPU s at 1M unknowns for the
  // same copy (per-row searches and an auxiliary matrix), the separate elimination 0.1 s more.
  void setup(const SparseMatrix& A, const DirichletNodes* dirichlet, HYPRE_Int n) {
    std::optional<PhaseTimer> phase(std::in_place, "hypre matrix", PhaseTimer::Report::wall_and_cpu);
    n_ = n;
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const double* values = A.valuePtr();
    auto column_of = [&](HYPRE_Int i) { return dirichlet ? dirichlet->free_nodes[static_cast<std::size_t>(i)] : i; };
    auto index_of = [&](int node) { return dirichlet ? dirichlet->free_index[static_cast<std::size_t>(node)] : node; };
    std::vector<HYPRE_Int> row_ptr(static_cast<std::size_t>(n_) + 1, 0);
    for (HYPRE_Int i = 0; i < n_; ++i) {
      const int j = column_of(i);
      HYPRE_Int count = 0;
      for (int q = outer[j]; q < outer[j + 1]; ++q) count += index_of(inner[q]) >= 0;
      row_ptr[static_cast<std::size_t>(i) + 1] = row_ptr[static_cast<std::size_t>(i)] + count;
    }
    HYPRE_BigInt starts[2] = {0, n_};
    par_matrix_ = hypre_ParCSRMatrixCreate(MPI_COMM_WORLD, n_, n_, starts, starts, 0, row_ptr[static_cast<std::size_t>(n_)], 0);
    hypre_ParCSRMatrixInitialize(par_matrix_);
    hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(par_matrix_);
    HYPRE_Int* I = hypre_CSRMatrixI(diag);
    HYPRE_Int* col = hypre_CSRMatrixJ(diag);
    HYPRE_Real* val = hypre_CSRMatrixData(diag);
    std::copy(row_ptr.begin(), row_ptr.end(), I);
    for (HYPRE_Int i = 0; i < n_; ++i) {
      const int j = column_of(i);
      HYPRE_Int k = I[i] + 1;  // I[i] is the diagonal's place
      bool has_diagonal = false;
      for (int q = outer[j]; q < outer[j + 1]; ++q) {
        const int r = index_of(inner[q]);
        if (r < 0) continue;
        if (r == i) {
          col[I[i]] = i;
          val[I[i]] = values[q];
          has_diagonal = true;
        } else {
          col[k] = r;
          val[k++] = values[q];
        }
      }
      if (!has_diagonal) throw std::logic_error("fem2d: the system matrix lacks a diagonal entry");
    }
    hypre_CSRMatrix* offd = hypre_ParCSRMatrixOffd(par_matrix_);
    std::fill(hypre_CSRMatrixI(offd), hypre_CSRMatrixI(offd) + n_ + 1, 0);
    hypre_ParCSRMatrixSetNumNonzeros(par_matrix_);
    hypre_MatvecCommPkgCreate(par_matrix_);

    HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, n_ - 1, &ij_b_);
    HYPRE_IJVectorSetObjectType(ij_b_, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(ij_b_);
    HYPRE_IJVectorAssemble(ij_b_);
    HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, n_ - 1, &ij_x_);
    HYPRE_IJVectorSetObjectType(ij_x_, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(ij_x_);
    HYPRE_IJVectorAssemble(ij_x_);
    HYPRE_IJVectorGetObject(ij_b_, reinterpret_cast<void**>(&par_b_));
    HYPRE_IJVectorGetObject(ij_x_, reinterpret_cast<void**>(&par_x_));

    phase.emplace("BoomerAMG setup", PhaseTimer::Report::wall_and_cpu);
    create_pcg_boomeramg(settings_, MPI_COMM_WORLD, pcg_, amg_);
    HYPRE_ParCSRPCGSetup(pcg_, par_matrix_, par_b_, par_x_);
  }

  Vector solve(const Vector& b) override {
    std::vector<HYPRE_BigInt> idx(n_);
    for (HYPRE_Int i = 0; i < n_; ++i) idx[i] = i;
    std::vector<double> zero(n_, 0.0);
    HYPRE_IJVectorSetValues(ij_b_, n_, idx.data(), b.data());
    HYPRE_IJVectorSetValues(ij_x_, n_, idx.data(), zero.data());
    HYPRE_ParCSRPCGSolve(pcg_, par_matrix_, par_b_, par_x_);
    HYPRE_Int iterations = 0;
    double residual = 0;
    HYPRE_PCGGetNumIterations(pcg_, &iterations);
    HYPRE_PCGGetFinalRelativeResidualNorm(pcg_, &residual);
    last_iterations = iterations;
    last_relative_residual = residual;
    if (!(residual <= settings_.amg_relative_tolerance * 10) && b.norm() > 0) {
      std::ostringstream m;
      m << "AMG-preconditioned CG did not converge: relative residual " << residual << " after " << iterations
        << " iterations; try --solver direct";
      throw InputError(m.str());
    }
    Vector x(n_);
    HYPRE_IJVectorGetValues(ij_x_, n_, idx.data(), x.data());
    return x;
  }
  std::string name() const override { return "hypre-boomeramg-pcg"; }

 private:
  void release() {
    if (pcg_) HYPRE_ParCSRPCGDestroy(pcg_);
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    if (par_matrix_) hypre_ParCSRMatrixDestroy(par_matrix_);
    if (ij_b_) HYPRE_IJVectorDestroy(ij_b_);
    if (ij_x_) HYPRE_IJVectorDestroy(ij_x_);
    pcg_ = amg_ = nullptr;
    par_matrix_ = nullptr;
    ij_b_ = ij_x_ = nullptr;
  }
  SolverSettings settings_;
  HYPRE_Int n_ = 0;
  HYPRE_ParCSRMatrix par_matrix_ = nullptr;
  HYPRE_IJVector ij_b_ = nullptr, ij_x_ = nullptr;
  HYPRE_ParVector par_b_ = nullptr, par_x_ = nullptr;
  HYPRE_Solver pcg_ = nullptr, amg_ = nullptr;
};

#else

// Fallback when hypre is missing at build time: CG with incomplete Cholesky (much slower on big grids).
class EigenIcSolver final : public LinearSolver {
 public:
  explicit EigenIcSolver(const SolverSettings& s) : settings_(s) {}
  void factor(const SparseMatrix& A) override {
    cg_.setTolerance(settings_.amg_relative_tolerance);
    cg_.setMaxIterations(settings_.amg_max_iterations * 20);
    cg_.compute(A);
  }
  Vector solve(const Vector& b) override {
    Vector x = cg_.solve(b);
    last_iterations = static_cast<int>(cg_.iterations());
    if (cg_.info() != Eigen::Success) throw InputError("CG with incomplete Cholesky did not converge; try --solver direct");
    return x;
  }
  std::string name() const override { return "eigen-cg-ichol"; }

 private:
  SolverSettings settings_;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg_;
};

#endif

}  // namespace

bool amg_available() {
#ifdef OFFSETMESH_HAVE_HYPRE
  return true;
#else
  return false;
#endif
}

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings, long unknowns) {
  SolverKind kind = settings.kind;
  if (kind == SolverKind::automatic) kind = unknowns <= settings.direct_max_unknowns ? SolverKind::direct : SolverKind::amg;
  if (kind == SolverKind::direct) return std::make_unique<CholmodSolver>(settings);
#ifdef OFFSETMESH_HAVE_HYPRE
  return std::make_unique<HypreAmgSolver>(settings);
#else
  log_warning("built without hypre: using CG with incomplete Cholesky for --solver amg");
  return std::make_unique<EigenIcSolver>(settings);
#endif
}

}  // namespace offsetmesh::fem2d
