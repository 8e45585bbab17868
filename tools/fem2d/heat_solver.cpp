#include "tools/fem2d/heat_solver.hpp"

#include "formats/p1_gradients.hpp"
#include "libcommon/log.hpp"
#include "tools/fem2d/boundary_conditions.hpp"
#include "tools/fem2d/sources.hpp"
#include "tools/fem2d/transient.hpp"

namespace offsetmesh::fem2d {

SolutionStep make_step(const Grid& grid, double t, const Vector& T) {
  SolutionStep s;
  s.time = t;
  s.T.assign(T.data(), T.data() + T.size());
  s.grad = recovered_gradients(grid, {T.data(), static_cast<std::size_t>(T.size())});
  return s;
}

namespace {

SolveResult solve_steady(const HeatModel& model, const SolveOptions& options) {
  const Grid& grid = *model.grid;
  SolveResult r;
  Stopwatch watch;
  const SparsityPattern pattern;  // not built: compute_heat_balance does not use it
  SparseMatrix K_int, K_robin;
  Vector F;
  {
    PhaseTimer timer("assemble", PhaseTimer::Report::wall_and_cpu);
    {
      PhaseTimer part("  conduction operator and its pattern", PhaseTimer::Report::wall_and_cpu);
      K_int = assemble_interior_operator(model);  // no slot table: the steady solve assembles once
      if (has_robin(model)) K_robin = with_robin(model, K_int, 0);
    }
    PhaseTimer part("  loads", PhaseTimer::Report::wall_and_cpu);
    F = assemble_source_load(model, 0) + assemble_boundary_load(model, 0) + assemble_perfusion_load(model);
  }
  const SparseMatrix& A = has_robin(model) ? K_robin : K_int;  // no copy without Robin terms
  Vector T = Vector::Zero(static_cast<Eigen::Index>(grid.nodes.size()));
  const DirichletNodes dirichlet = find_dirichlet_nodes(model);
  apply_dirichlet_values(model, dirichlet, 0, T);
  Vector b_f;
  {
    PhaseTimer timer("eliminate Dirichlet values (right-hand side)", PhaseTimer::Report::wall_and_cpu);
    b_f = reduced_rhs(A, F, T, dirichlet);
  }
  r.assemble_s = watch.wall_s();
  r.unknowns = static_cast<long>(dirichlet.free_nodes.size());
  if (r.unknowns > 0) {
    auto solver = make_linear_solver(options.solver, r.unknowns);
    r.solver_name = solver->name();
    watch.restart();
    {
      PhaseTimer timer("factor (" + solver->name() + ")", PhaseTimer::Report::wall_and_cpu);
      solver->factor_free(A, dirichlet);  // the free-free block of A
    }
    r.factor_s = watch.wall_s();
    r.factorizations = 1;
    watch.restart();
    {
      PhaseTimer timer("solve", PhaseTimer::Report::wall_and_cpu);
      scatter_free(solver->solve(b_f), dirichlet, T);
    }
    r.solve_s = watch.wall_s();
    r.iterations = solver->last_iterations;
    if (r.iterations > 0)
      log_verbose("CG: " + std::to_string(r.iterations) + " iterations, relative residual " +
                  std::to_string(solver->last_relative_residual));
  }
  {
    PhaseTimer timer("gradient recovery and heat balance", PhaseTimer::Report::wall_and_cpu);
    r.steps.push_back(make_step(grid, 0, T));
    StepState state;
    state.T1 = &T;
    r.balance = compute_heat_balance(model, pattern, K_int, nullptr, state, &r.steps.back().grad);
  }
  return r;
}

}  // namespace

SolveResult solve_heat(const HeatModel& model, const SolveOptions& options) {
  return options.transient ? solve_transient(model, options) : solve_steady(model, options);
}

}  // namespace offsetmesh::fem2d
