// Runs one stress domain through data_input, pre_process, mesh2d (each region) and post_process,
// and checks the grid as a user would: conformity (tests/support/mesh_conformity.hpp: every input
// segment present as mesh edges, no triangle crossing a constraint, positive orientation, no
// duplicate nodes, so interface nodes are shared), holes empty (no triangle centroid in a hole),
// the area of the mesh and of each region equal to the domain's to k_area_rel_tol.
#pragma once

#include <cstdint>
#include <string>

#include "tests/stress/stress_domains.hpp"

namespace offsetmesh::stress {

constexpr double k_area_rel_tol = 1e-9;  // mesh area vs exact polygon area, relative to the domain's

struct CaseResult {
  std::uint64_t seed = 0;
  bool ok = false;
  std::string failed_stage;   // "data_input", ..., "check"; empty when ok
  std::string message;        // the stage's message or the check's summary (first lines)
  std::size_t nodes = 0, triangles = 0, regions = 0;
  double min_angle_deg = 0;
  double seconds = 0;
};

// The stages run on one problem file in `work`: the first failing stage and its message (log tail).
struct StageRun {
  bool ok = false;
  int exit_status = 0;        // of the failing stage
  std::string failed_stage;
  std::string message;
};
// `mesh2d_options` are added to every mesh2d command (e.g. "--quality paper").
StageRun run_stages(const std::string& problem_path, const std::string& work, const std::string& bin_dir,
                    const std::string& mesh2d_options = "");

// Meshes `domain` in the folder `work` (created, emptied first) with the tools in `bin_dir`.
CaseResult run_case(const StressDomain& domain, const std::string& work, const std::string& bin_dir);

// Checks the grid file `grid_path` against the geometry file `geometry_path` and the exact areas
// of `domain`; an empty string when valid, else what is wrong.
std::string check_grid(const StressDomain& domain, const std::string& geometry_path, const std::string& grid_path,
                       CaseResult* counts = nullptr);

}  // namespace offsetmesh::stress
