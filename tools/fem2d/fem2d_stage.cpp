#include "tools/fem2d/fem2d_stage.hpp"

#include <algorithm>
#include <cmath>

#include "formats/grid_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"
#include "libcommon/output_set.hpp"
#include "tools/fem2d/distributed_solve.hpp"
#include "tools/fem2d/solution_vtu.hpp"

namespace offsetmesh::fem2d {

namespace {

// A solution with a non-finite value is never written: names the step, the node and the field.
void check_finite_solution(const Grid& grid, const std::vector<SolutionStep>& steps) {
  for (const SolutionStep& s : steps) {
    for (std::size_t i = 0; i < s.T.size(); ++i) {
      const bool bad_T = !std::isfinite(s.T[i]);
      const bool bad_grad = i < s.grad.size() && !(std::isfinite(s.grad[i].x) && std::isfinite(s.grad[i].y));
      if (!bad_T && !bad_grad) continue;
      const Vec2 p = grid.nodes[i];
      const std::string where = "node " + std::to_string(i) + " " + point_text(p, 6) + ", t = " + number_text(s.time, 6);
      throw InputError(std::string("the computed ") + (bad_T ? "temperature" : "temperature gradient") +
                       " is not finite at " + where +
                       " (a source, boundary value or material property too large, or an unstable time step); "
                       "no solution written");
    }
  }
}

}  // namespace

nlohmann::json summarise(const HeatModel& model, const SolveResult& result) {
  using nlohmann::json;
  const Grid& grid = *model.grid;
  const std::vector<double>& T = result.steps.back().T;
  std::vector<double> lo(model.materials.size(), INFINITY), hi(model.materials.size(), -INFINITY);
  for (std::size_t e = 0; e < grid.triangles.size(); ++e)
    for (int v : grid.triangles[e]) {
      lo[model.triangle_material[e]] = std::min(lo[model.triangle_material[e]], T[v]);
      hi[model.triangle_material[e]] = std::max(hi[model.triangle_material[e]], T[v]);
    }
  json materials = json::array();
  for (std::size_t m = 0; m < model.materials.size(); ++m) {
    if (!std::isfinite(lo[m])) continue;  // not on this grid
    materials.push_back({{"id", model.materials[m].id}, {"name", model.materials[m].name}, {"T_min", lo[m]}, {"T_max", hi[m]}});
  }
  json groups = json::array();
  for (const GroupFlow& g : result.balance.groups)
    groups.push_back({{"id", g.group}, {"name", g.name}, {"type", bc_type_name(g.type)}, {"heat_outflow", g.outflow},
                      {"heat_outflow_recovered", g.outflow_recovered}});
  const HeatBalance& b = result.balance;
  return json{{"tool", "fem2d"},
              {"nodes", grid.nodes.size()},
              {"triangles", grid.triangles.size()},
              {"unknowns", result.unknowns},
              {"solver", result.solver_name},
              {"iterations", result.iterations},
              {"transient", result.steps.size() > 1 || result.steps.back().time != 0},
              {"time", result.steps.back().time},
              {"seconds", {{"assemble", result.assemble_s}, {"factor", result.factor_s}, {"solve", result.solve_s}}},
              {"materials", materials},
              {"boundary_groups", groups},
              {"energy_balance",
               {{"sources", b.sources},
                {"boundary_outflow", b.boundary_outflow},
                {"perfusion", b.perfusion},
                {"storage", b.storage},
                {"flow_scale", b.flow_scale},
                {"relative_imbalance", b.relative_imbalance()}}}};
}

nlohmann::json run_stage(const StageOptions& options) {
  const MpiWorld world = mpi_world();  // several ranks under mpirun: rank 0 alone reports and writes
  if (!world.root()) set_verbosity(Verbosity::quiet);
  Grid grid;
  SystemFile system;
  {
    PhaseTimer timer("read", PhaseTimer::Report::wall_and_cpu);
    grid = read_grid_file(options.grid_path);
    system = read_system_file(options.system_path);
  }
  const bool steady = options.time.steady || !(system.time.transient || options.time.dt || options.time.fourier ||
                                               options.time.steps || options.time.end_time);
  ModelOptions mo;
  mo.grid_path = options.grid_path;
  mo.system_path = options.system_path;
  mo.source_scale = options.source_scale;
  mo.steady = steady;
  HeatModel model;
  {
    PhaseTimer timer("check the grid and the system", PhaseTimer::Report::wall_and_cpu);
    model = build_heat_model(grid, system, mo);
  }
  if (!steady && world.size > 1)
    throw UsageError("a transient run is solved on one rank; start fem2d without mpirun (or -np 1), or give --steady");
  SolveOptions so;
  so.solver = options.solver;
  resolve_time_settings(model, system.time, options.time, options.system_path, so);
  log_verbose("grid: " + std::to_string(grid.nodes.size()) + " nodes, " + std::to_string(grid.triangles.size()) +
              " triangles; " + (so.transient ? std::to_string(so.steps) + " time steps" : std::string("steady")));
  const SolveResult result = world.size > 1 ? solve_steady_distributed(model, so, world) : solve_heat(model, so);
  if (!world.root()) return nullptr;
  check_finite_solution(grid, result.steps);

  Solution solution;
  solution.node_count = grid.nodes.size();
  solution.grid = options.grid_path;
  solution.solver = "fem2d";
  solution.steps = result.steps;
  {
    PhaseTimer timer("write", PhaseTimer::Report::wall_and_cpu);
    // All or nothing: solution.json and the VTK files are renamed into place together; a failure
    // removes the temporaries and this set's files from an earlier run (libcommon/output_set.hpp).
    std::vector<std::string> members;
    if (options.output_path != "-") members.push_back(options.output_path);
    if (!options.vtu_path.empty()) {
      if (so.transient) {
        const auto series = solution_vtu_series_paths(options.vtu_path, solution.steps.size());
        members.insert(members.end(), series.begin(), series.end());
      } else {
        members.push_back(options.vtu_path);
      }
    }
    OutputSet output_set(std::move(members));
    write_solution_file(options.output_path, solution);
    if (!options.vtu_path.empty()) {
      if (so.transient) write_solution_vtu_series(options.vtu_path, grid, solution);
      else write_solution_vtu(options.vtu_path, grid, solution.steps.back());
    }
    output_set.commit();
  }
  return summarise(model, result);
}

}  // namespace offsetmesh::fem2d
