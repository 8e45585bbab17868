#include "tools/fem2d/transient.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>

#include "formats/solution_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"
#include "tools/fem2d/boundary_conditions.hpp"
#include "tools/fem2d/sources.hpp"

namespace offsetmesh::fem2d {

namespace {

Vector full_load(const HeatModel& model, const Vector& Fp, double t) {
  return assemble_source_load(model, t) + assemble_boundary_load(model, t) + Fp;
}

// The largest eigenvalue mu of A^-1 K on the free nodes (A = M/dt + theta K, factored in `solver`),
// by power iteration from a fixed pseudo-random start. Each Rayleigh quotient x'Kx / x'Ax is at most
// the true mu, so an estimate above the stable limit proves the step unstable. The iteration stops
// when the estimate settles (relative change below 1e-3) or after `max_iterations`.
double largest_step_eigenvalue(const SparseMatrix& K, const SparseMatrix& A, const DirichletNodes& dirichlet,
                               LinearSolver& solver, int max_iterations) {
  const Eigen::Index n = K.rows();
  const Vector zero = Vector::Zero(n);
  Vector x = Vector::Zero(n);
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  for (int i : dirichlet.free_nodes) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    x[i] = double(state >> 11) / double(1ull << 53) - 0.5;
  }
  double mu = 0;
  for (int k = 0; k < max_iterations; ++k) {
    const Vector Kx = K * x;
    const double xAx = x.dot(A * x);
    if (!(xAx > 0)) break;
    const double next = x.dot(Kx) / xAx;
    const bool settled = k > 2 && std::fabs(next - mu) <= 1e-3 * std::fabs(next);
    mu = next;
    if (settled) break;
    Vector y = zero;
    scatter_free(solver.solve(reduced_rhs(A, Kx, zero, dirichlet)), dirichlet, y);
    const double norm = y.norm();
    if (!(norm > 0) || !std::isfinite(norm)) break;
    x = y / norm;
  }
  return mu;
}

// The theta-method with theta < 1/2 amplifies the mode of A^-1 K's eigenvalue mu by |1 - mu| per
// step: stable while mu <= 2, i.e. dt <= 2 / ((1 - 2 theta) lambda_max), lambda_max the largest
// eigenvalue of M^-1 K. Throws InputError naming dt and the bound when the estimate exceeds it.
void check_step_stability(const SparseMatrix& K, const SparseMatrix& A, const DirichletNodes& dirichlet,
                          LinearSolver& solver, double theta, double dt, double& dt_bound) {
  if (theta >= 0.5 || dirichlet.free_nodes.empty()) return;
  const double mu = largest_step_eigenvalue(K, A, dirichlet, solver, stability_power_iterations);
  if (!(mu > 0)) return;
  const double lambda_max = mu / (dt * (1 - theta * mu));
  dt_bound = 2 / ((1 - 2 * theta) * lambda_max);
  log_verbose("stability: lambda_max(M^-1 K) >= " + number_text(lambda_max, 3) + ", stable dt <= " + number_text(dt_bound, 3));
  if (mu > 2)
    throw InputError("time: the step dt = " + number_text(dt, 3) + " is unstable for theta = " + number_text(theta, 3) +
                     ": the stable bound is dt <= 2 / ((1 - 2 theta) lambda_max) = " + number_text(dt_bound, 3) +
                     " (lambda_max = " + number_text(lambda_max, 3) +
                     ", the largest eigenvalue of M^-1 K); use a smaller --dt or --fourier, or theta >= 0.5 "
                     "(unconditionally stable)");
}

// Max |T| and the node holding it; a non-finite value wins.
std::pair<double, Eigen::Index> largest_magnitude(const Vector& T) {
  double worst = 0;
  Eigen::Index at = 0;
  for (Eigen::Index i = 0; i < T.size(); ++i) {
    const double a = std::fabs(T[i]);
    if (!std::isfinite(a)) return {a, i};
    if (a > worst) worst = a, at = i;
  }
  return {worst, at};
}

void check_time_stepping(const SolveOptions& options) {
  require(options.theta >= 0 && options.theta <= 1, "theta must be in [0, 1]");
  require(options.dt > 0 && std::isfinite(options.dt), "the time step must be > 0");
  require(options.steps >= 1, "a transient run needs at least one time step");
}

// What the run assembles once: the pattern, the interior conduction operator (a Robin h(t) is
// added per step), the capacity matrix, the perfusion load and the Dirichlet nodes.
struct TransientOperators {
  SparsityPattern pattern;
  SparseMatrix K_int, M;
  Vector Fp;
  DirichletNodes dirichlet;
};

TransientOperators assemble_transient_operators(const HeatModel& model) {
  TransientOperators ops;
  ops.pattern = build_sparsity_pattern(*model.grid);
  ops.K_int = assemble_interior_operator(model, ops.pattern);
  ops.M = assemble_capacity(model, ops.pattern);
  ops.Fp = assemble_perfusion_load(model);
  ops.dirichlet = find_dirichlet_nodes(model);
  return ops;
}

// T at t = 0: the given nodal values, else the initial expression at the nodes.
Vector initial_field(const Grid& grid, const SolveOptions& options) {
  const Eigen::Index n = static_cast<Eigen::Index>(grid.nodes.size());
  Vector T0(n);
  if (!options.initial_values.empty()) {
    require(options.initial_values.size() == grid.nodes.size(), "the initial field has the wrong number of nodes");
    for (Eigen::Index i = 0; i < n; ++i) T0[i] = options.initial_values[i];
  } else {
    for (Eigen::Index i = 0; i < n; ++i) T0[i] = options.initial(grid.nodes[i].x, grid.nodes[i].y, 0);
  }
  return T0;
}

// The step matrix A = M/dt + theta K(t1), factored on the free nodes: refactored when K changes
// with t, checked for stability (theta < 1/2), solved once per step. Adds its times and counts
// to the run's result.
class StepMatrix {
 public:
  StepMatrix(const TransientOperators& ops, const SolveOptions& options, SolveResult& result)
      : ops_(ops), theta_(options.theta), dt_(options.dt), result_(result),
        solver_(make_linear_solver(options.solver, result.unknowns)) {
    result_.solver_name = solver_->name();
  }

  void refactor(const SparseMatrix& K1) {
    A_ = ops_.M / dt_ + theta_ * K1;
    const Stopwatch watch;
    if (result_.unknowns > 0) solver_->factor_free(A_, ops_.dirichlet);
    result_.factor_s += watch.wall_s();
    ++result_.factorizations;
  }

  void check_stability(const SparseMatrix& K) {
    if (result_.unknowns > 0) check_step_stability(K, A_, ops_.dirichlet, *solver_, theta_, dt_, dt_bound_);
  }

  // T1 holds the Dirichlet values at t1; its free values become those of A T1 = rhs.
  void solve(const Vector& rhs, Vector& T1) {
    const Stopwatch watch;
    if (result_.unknowns > 0) scatter_free(solver_->solve(reduced_rhs(A_, rhs, T1, ops_.dirichlet)), ops_.dirichlet, T1);
    result_.solve_s += watch.wall_s();
    result_.iterations = solver_->last_iterations;
  }

  double dt_bound() const { return dt_bound_; }  // the stability estimate's bound, infinite without one

 private:
  const TransientOperators& ops_;
  double theta_, dt_;
  SolveResult& result_;
  std::unique_ptr<LinearSolver> solver_;
  SparseMatrix A_;
  double dt_bound_ = INFINITY;
};

// Growth guard (theta < 1/2): max |T| beyond growth_guard_factor times the largest of the
// initial field and the first nonzero steps means an instability the estimate missed (a Robin
// h(t), a barely unstable step). Steps with T = 0 everywhere (a source that starts later) do not
// count towards the reference. A non-finite T stops any run.
class GrowthGuard {
 public:
  explicit GrowthGuard(const Vector& T0) : reference_(largest_magnitude(T0).first), reference_steps_(reference_ > 0 ? 1 : 0) {}

  void check(const Grid& grid, const Vector& T1, int step, double t1, double theta, double dt, double dt_bound) {
    const auto [magnitude, node] = largest_magnitude(T1);
    if (reference_steps_ <= growth_reference_steps && magnitude > 0) {
      reference_ = std::fmax(reference_, magnitude);
      ++reference_steps_;
    }
    if (std::isfinite(magnitude) && !(theta < 0.5 && magnitude > growth_guard_factor * reference_)) return;
    log_progress_end();
    const Vec2 p = grid.nodes[static_cast<std::size_t>(node)];
    throw InputError("time: step " + std::to_string(step) + " (t = " + number_text(t1, 3) + "): the temperature " +
                     (std::isfinite(magnitude) ? "grew to " + number_text(T1[node], 3) : std::string("is not finite")) +
                     " at node " + std::to_string(node) + " (" + number_text(p.x, 3) + ", " + number_text(p.y, 3) +
                     "): the run is unstable (dt = " + number_text(dt, 3) + ", theta = " + number_text(theta, 3) +
                     (std::isfinite(dt_bound) ? ", estimated stable dt <= " + number_text(dt_bound, 3) : std::string()) +
                     "); no solution written");
  }

 private:
  double reference_;
  int reference_steps_;
};

// After step `step` (T0 -> T1): keeps it in the solution when it is an output step, takes the
// heat balance of the last one, shows the progress.
void record_step(const HeatModel& model, const TransientOperators& ops, const SolveOptions& options, int step,
                 const Vector& T0, const Vector& T1, SolveResult& r) {
  const double t0 = (step - 1) * options.dt, t1 = step * options.dt;
  if (step % options.output_every == 0 || step == options.steps) r.steps.push_back(make_step(*model.grid, t1, T1));
  if (step == options.steps) {
    StepState state;
    state.T1 = &T1;
    state.T0 = &T0;
    state.t1 = t1;
    state.t0 = t0;
    state.theta = options.theta;
    state.dt = options.dt;
    r.balance = compute_heat_balance(model, ops.pattern, ops.K_int, &ops.M, state);
  }
  const int progress_every = std::max(1, options.steps / 1000);
  if (progress_enabled() && (step % progress_every == 0 || step == options.steps))
    log_progress("time step " + std::to_string(step) + " of " + std::to_string(options.steps));
}

}  // namespace

SolveResult solve_transient(const HeatModel& model, const SolveOptions& options) {
  const Grid& grid = *model.grid;
  const double theta = options.theta, dt = options.dt;
  check_time_stepping(options);
  SolveResult r;
  const Stopwatch watch;
  const TransientOperators ops = assemble_transient_operators(model);
  r.unknowns = static_cast<long>(ops.dirichlet.free_nodes.size());
  Vector T0 = initial_field(grid, options);
  r.steps.push_back(make_step(grid, 0, T0));
  SparseMatrix K0 = with_robin(model, ops.K_int, 0);
  Vector F0 = full_load(model, ops.Fp, 0);
  StepMatrix A(ops, options, r);
  r.assemble_s = watch.wall_s();
  if (!model.time_dependent_operator) {
    A.refactor(K0);
    A.check_stability(K0);
  }
  GrowthGuard guard(T0);
  Vector T1 = T0;
  for (int step = 1; step <= options.steps; ++step) {
    const double t1 = step * dt;
    SparseMatrix K1 = model.time_dependent_operator ? with_robin(model, ops.K_int, t1) : K0;
    if (model.time_dependent_operator) {
      A.refactor(K1);
      if (step == 1) A.check_stability(K1);
    }
    const Vector F1 = full_load(model, ops.Fp, t1);
    const Vector rhs = ops.M * T0 / dt - (1 - theta) * (K0 * T0) + theta * F1 + (1 - theta) * F0;
    T1 = T0;
    apply_dirichlet_values(model, ops.dirichlet, t1, T1);
    A.solve(rhs, T1);
    guard.check(grid, T1, step, t1, theta, dt, A.dt_bound());
    record_step(model, ops, options, step, T0, T1, r);
    T0 = T1;
    F0 = F1;
    if (model.time_dependent_operator) K0 = std::move(K1);
  }
  log_progress_end();
  return r;
}

namespace {

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The step of Fourier number 1 (Fo = k dt / (c h^2)) on the most restrictive triangle: the smallest
// c h^2 / k_max, h its shortest edge, k_max the largest eigenvalue of its conductivity.
double fourier_step(const HeatModel& model) {
  const Grid& grid = *model.grid;
  double ratio = INFINITY;
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const Triangle& t = grid.triangles[e];
    double h = INFINITY;
    for (int a = 0; a < 3; ++a) h = std::fmin(h, distance(grid.nodes[t[a]], grid.nodes[t[(a + 1) % 3]]));
    const MaterialModel& m = model.materials[model.triangle_material[e]];
    const double tr = 0.5 * (m.k[0] + m.k[3]);
    const double k_max = tr + std::sqrt(std::fmax(0.0, tr * tr - (m.k[0] * m.k[3] - m.k[1] * m.k[2])));
    ratio = std::fmin(ratio, m.c * h * h / k_max);
  }
  return ratio;
}

// dt: --dt or time.dt; else end_time / steps when both are given; else from the Fourier number.
double time_step(const HeatModel& model, const TimeSettings& time, const TimeOverrides& o, const std::string& system_path) {
  const std::optional<double> dt = o.dt ? o.dt : (o.fourier ? std::nullopt : time.dt);
  const std::optional<double> fourier = o.fourier ? o.fourier : time.fourier;
  const std::optional<int> steps_given = o.steps ? o.steps : time.steps;
  const std::optional<double> end_given = o.end_time ? o.end_time : time.end_time;
  double step = 0;
  if (dt) {
    step = *dt;
  } else if (!fourier && steps_given && end_given && *steps_given > 0) {
    step = *end_given / *steps_given;  // steps and end time: the step that ends there
  } else if (fourier) {
    step = *fourier * fourier_step(model);
  } else {
    throw InputError(system_path + ": time: a transient run needs dt or a Fourier number (or --dt / --fourier)");
  }
  require(step > 0 && std::isfinite(step), system_path + ": time: dt must be > 0");
  return step;
}

// The number of steps (--steps or time.steps, else ceil(end_time / dt)) within --max-steps; with an
// end time, dt shrinks to end exactly there.
void count_steps(const TimeSettings& time, const TimeOverrides& o, const std::string& system_path, SolveOptions& options) {
  const std::optional<int> steps = o.steps ? o.steps : (o.end_time ? std::nullopt : time.steps);
  const std::optional<double> end_time = o.end_time ? o.end_time : time.end_time;
  double count = 0;
  std::string counted;
  if (steps) {
    count = *steps;
    counted = "steps";
  } else if (end_time) {
    require(*end_time > 0 && std::isfinite(*end_time), system_path + ": time: end_time must be > 0");
    count = std::ceil(*end_time / options.dt - 1e-9);
    counted = "end_time / dt = " + number_text(*end_time, 3) + " / " + number_text(options.dt, 3);
  } else {
    throw InputError(system_path + ": time: a transient run needs steps or end_time (or --steps / --end-time)");
  }
  require(count >= 1, system_path + ": time: steps must be >= 1, got " + number_text(count, 3));
  if (!(count <= o.max_steps))
    throw InputError(system_path + ": time: " + number_text(count, 3) + " time steps (" + counted +
                     ") is above --max-steps " + number_text(o.max_steps, 3) +
                     "; use a larger dt or fewer steps, or raise --max-steps");
  options.steps = static_cast<int>(count);
  if (!steps) options.dt = *end_time / options.steps;
}

// Initial field: --initial (number, expression or solution file), else the system's.
void initial_condition(const HeatModel& model, const TimeSettings& time, const TimeOverrides& o,
                       const std::string& system_path, SolveOptions& options) {
  std::string initial_file = time.initial_solution;
  std::optional<ScalarExpr> initial_expr;
  if (o.initial) {
    const std::string text = trimmed(*o.initial);
    if (text.find(".json") != std::string::npos) {
      initial_file = text;
    } else {
      initial_file.clear();
      ScalarExpr e;
      e.expr = text;
      e.is_constant = false;
      initial_expr = e;
    }
  }
  if (!initial_file.empty()) {
    const Solution previous = read_solution_file(initial_file);
    require(previous.node_count == model.grid->nodes.size() && !previous.steps.empty() &&
                previous.steps.back().T.size() == model.grid->nodes.size(),
            initial_file + ": the initial solution has " + std::to_string(previous.node_count) + " nodes, the grid " +
                std::to_string(model.grid->nodes.size()) + "; it must come from the same grid");
    options.initial_values = previous.steps.back().T;
  } else {
    options.initial = field_expression(initial_expr.value_or(time.initial), system_path + ": time: initial");
  }
}

}  // namespace

void resolve_time_settings(const HeatModel& model, const TimeSettings& time, const TimeOverrides& o,
                           const std::string& system_path, SolveOptions& options) {
  options.transient = !o.steady && (time.transient || o.dt || o.fourier || o.steps || o.end_time);
  if (!options.transient) return;
  options.theta = o.theta.value_or(time.theta);
  require(options.theta >= 0 && options.theta <= 1, "theta must be in [0, 1], got " + std::to_string(options.theta));
  options.output_every = o.output_every.value_or(time.output_every);
  require(options.output_every >= 1, "output every N steps needs N >= 1");
  options.dt = time_step(model, time, o, system_path);
  count_steps(time, o, system_path, options);
  initial_condition(model, time, o, system_path, options);
}

}  // namespace offsetmesh::fem2d
