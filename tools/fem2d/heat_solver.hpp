// fem2d's phases for one problem: assemble, eliminate Dirichlet values, factor, solve (steady, or
// the theta-method in time), recover gradients, balance the heat.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/solution_file.hpp"
#include "tools/fem2d/heat_balance.hpp"
#include "tools/fem2d/linear_solver.hpp"

namespace offsetmesh::fem2d {

struct SolveOptions {
  SolverSettings solver;
  bool transient = false;
  double theta = 1;                  // 0 explicit Euler, 0.5 Crank-Nicolson, 1 implicit Euler
  double dt = 0;                     // > 0 when transient
  int steps = 0;                     // time steps when transient
  int output_every = 1;              // keep every N-th step (and the first and last)
  Expression initial;                // initial field, when initial_values is empty
  std::vector<double> initial_values;// per node, overrides `initial`
};

struct SolveResult {
  std::vector<SolutionStep> steps;   // steady: one step at t = 0; transient: t = 0 then every N-th
  HeatBalance balance;               // of the last step
  std::string solver_name;
  long unknowns = 0;                 // free nodes (after Dirichlet elimination)
  int factorizations = 0;
  int iterations = 0;                // amg: PCG iterations of the last solve
  double assemble_s = 0, factor_s = 0, solve_s = 0;
};

SolveResult solve_heat(const HeatModel& model, const SolveOptions& options);

// Command-line values that override the system file's time settings.
// The resource guard on the number of time steps (fem2d --max-steps): a run of more steps is
// refused before any is taken.
inline constexpr double default_max_steps = 1e6;

struct TimeOverrides {
  bool steady = false;
  double max_steps = default_max_steps;
  std::optional<double> theta, dt, fourier, end_time;
  std::optional<int> steps, output_every;
  std::optional<std::string> initial;  // constant, expression or solution file path
};

// Fills the time fields of `options` from the system file and the overrides:
//   dt from --dt / time.dt, else end_time / steps when both are given, else from the Fourier number Fo = k dt / (c h^2) with the smallest
//   c h^2 / k over the triangles (h = shortest edge, k = largest eigenvalue of the tensor);
//   steps from --steps / time.steps, else ceil(end_time / dt) with dt shrunk to end exactly there.
// A previous solution file as the initial field must have the grid's node count.
void resolve_time_settings(const HeatModel& model, const TimeSettings& time, const TimeOverrides& overrides,
                           const std::string& system_path, SolveOptions& options);

}  // namespace offsetmesh::fem2d
