// fem2d — the heat conduction stage of the offsetmesh pipeline.
//
// Purpose: solves  c dT/dt = div(k grad T) - omega (T - Ta) + S  with linear triangles on the grid,
//   steady or with the theta-method in time; Dirichlet / Neumann / Robin conditions per boundary
//   group (a group without one is insulated, zero flux, with a warning naming it; a steady problem
//   with no Dirichlet or Robin condition and no perfusion is refused); area, disc and point
//   sources scaled by --source-scale. Direct solver CHOLMOD, or CG with hypre BoomerAMG for large
//   grids (--solver auto picks by size).
// Reads:  W/grid.json (nodes, triangles, triangle materials, boundary edges by group),
//         W/system.json (materials c, k, omega, Ta; boundary conditions; sources; time settings).
//         The two are joined by id after checking that they give every material and group the
//         same id and name (exit 1 naming both files and the entity otherwise).
// Writes: W/solution.json (nodal T per kept step, recovered nodal gradients),
//         --vtu W/solution.vtu (temperature, gradient, material; transient: solution-NNNN.vtu + .pvd),
//         --json: a summary on stdout (min/max T per material, heat flow per group, energy balance).
// Sample runs:
//   fem2d W/grid.json W/system.json -o W/solution.json --vtu W/solution.vtu --json
//   fem2d W/grid.json W/system.json -o W/solution.json --source-scale 2.5 --solver direct
//   fem2d W/grid.json W/system.json -o W/solution.json --theta 0.5 --dt 0.01 --steps 100 --output-every 10
//   mpirun -np 2 fem2d W/grid.json W/system.json -o W/solution.json   (steady, the rows on 2 ranks)
#include <iostream>

#include "libcommon/cli.hpp"
#include "libcommon/error.hpp"
#include "tools/fem2d/fem2d_stage.hpp"

namespace {
// The tuning groups, listed by --help-all only (libcommon/cli.hpp).
const char* const solver_group = "Linear solver";
const char* const guard_group = "Resource guards";
}  // namespace

int main(int argc, char** argv) {
  using namespace offsetmesh;
  fem2d::StageOptions o;
  std::string solver = "auto";
  bool json = false;
  double theta = 0, dt = 0, fourier = 0, end_time = 0;
  int steps = 0, every = 0;
  std::string initial;
  CLI::Option *theta_opt, *dt_opt, *fo_opt, *end_opt, *steps_opt, *every_opt, *initial_opt;
  return run_tool(
      argc, argv, "fem2d", "Heat conduction on the grid: steady or theta-method transient, P1 finite elements.", offsetmesh::OutputKind::file,
      [&](CLI::App& app) {
        app.add_option("grid", o.grid_path, "grid file (post_process)")->required();
        app.add_option("system", o.system_path, "system file (data_input)")->required();
        app.add_option("--vtu", o.vtu_path, "also write a VTK file (a .pvd series for transient runs)");
        app.add_option("--source-scale", o.source_scale, "multiply every source by this factor")->capture_default_str();
        app.add_flag("--json", json, "print a JSON summary on stdout");
        app.add_option("--solver", solver, "linear solver: auto (direct up to --direct-max-unknowns, else amg), direct (CHOLMOD) or amg (CG + hypre BoomerAMG)")
            ->check(CLI::IsMember({"auto", "direct", "amg"}))
            ->capture_default_str();
        app.add_option("--direct-max-unknowns", o.solver.direct_max_unknowns, "auto: direct up to this many unknowns")
            ->capture_default_str()->group(solver_group);
        app.add_option("--direct-ordering", o.solver.direct_ordering, "direct: fill-reducing ordering auto, amd or metis")
            ->capture_default_str()->group(solver_group);
        app.add_option("--amg-tolerance", o.solver.amg_relative_tolerance, "amg: relative residual tolerance")
            ->capture_default_str()->group(solver_group);
        app.add_flag("--steady", o.time.steady, "solve the steady problem even if the system is transient");
        theta_opt = app.add_option("--theta", theta, "theta-method: 0 explicit, 0.5 Crank-Nicolson, 1 implicit Euler");
        dt_opt = app.add_option("--dt", dt, "time step (makes the run transient)");
        fo_opt = app.add_option("--fourier", fourier, "time step by the Fourier number k dt / (c h^2)");
        steps_opt = app.add_option("--steps", steps, "number of time steps");
        end_opt = app.add_option("--end-time", end_time, "end time (steps = ceil(end / dt))");
        every_opt = app.add_option("--output-every", every, "keep every N-th time step in the solution");
        app.add_option("--max-steps", o.time.max_steps,
                       "refuse a transient run of more time steps than this")
            ->check(CLI::PositiveNumber)
            ->capture_default_str()
            ->group(guard_group);
        initial_opt = app.add_option("--initial", initial, "initial field: a number, an expression of x, y or a solution file");
      },
      [&](const CommonOptions& common) {
        o.output_path = common.output;
        if (json && o.output_path == "-") throw UsageError("--json and -o - would both write to stdout; give -o a file");
        o.solver.kind = fem2d::parse_solver_kind(solver);
        if (*theta_opt) o.time.theta = theta;
        if (*dt_opt) o.time.dt = dt;
        if (*fo_opt) o.time.fourier = fourier;
        if (*steps_opt) o.time.steps = steps;
        if (*end_opt) o.time.end_time = end_time;
        if (*every_opt) o.time.output_every = every;
        if (*initial_opt) o.time.initial = initial;
        const auto summary = fem2d::run_stage(o);
        if (json && !summary.is_null()) std::cout << summary.dump(2) << "\n";
      });
}
