// The fem2d stage as a whole: read grid and system, build the model, solve, write the solution
// (and VTU), and summarise: min/max T per material, heat flow per boundary group, energy balance.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d {

struct StageOptions {
  std::string grid_path, system_path, output_path;
  std::string vtu_path;              // empty: no VTU
  double source_scale = 1;
  SolverSettings solver;
  TimeOverrides time;
};

nlohmann::json summarise(const HeatModel& model, const SolveResult& result);

// Runs the stage; returns the summary (printed by main with --json), null on MPI ranks other than 0.
nlohmann::json run_stage(const StageOptions& options);

}  // namespace offsetmesh::fem2d
