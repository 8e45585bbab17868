// The post_process stage as phases: read the region index and the region meshes, merge them
// (coalescing interface nodes), reduce the bandwidth (RCM), attach groups, write the grid file and
// the exports (mesh.msh, mesh.vtu, mesh.mesh, mesh.png).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/grid_file.hpp"
#include "formats/region_index_file.hpp"
#include "formats/system_file.hpp"
#include "tools/post_process/merge_regions.hpp"

namespace offsetmesh::post_process {

// The exports besides grid.json and mesh-stats.json (which are always written) and mesh.png
// (PostProcessOptions::write_picture). A loop's intermediate iterations need only the grid: at 1M
// triangles the four exports are 190 MB of the 220 MB written.
struct ExportSet {
  bool msh = true;       // mesh.msh
  bool vtu = true;       // mesh.vtu
  bool medit = true;     // mesh.mesh
  bool triangle = true;  // mesh.node, mesh.ele, mesh.poly
};

// "all", "none", or a comma-separated list of msh, vtu, medit, triangle; throws UsageError naming
// an unknown entry.
ExportSet parse_export_set(const std::string& list);

struct PostProcessOptions {
  std::string index_path;        // W/regions/index.json
  std::string output_dir;        // W
  std::string system_path;       // optional: W/system.json, for group and material names
  int picture_width_px = 1200;   // mesh.png width
  bool write_picture = true;
  ExportSet exports;             // the exports to write; an export left out is removed from output_dir
  // Mesh area and domain area (from the index) differing by more than this, relative, is warned
  // about: a hole meshed or a region missing.
  double area_tolerance = 1e-9;
  // A final mesh with an angle below this (degrees) is warned about, naming the place and the
  // likely cause (--quality-warning-angle; docs/tools/post_process.md, "Quality warning").
  double quality_warning_angle_deg = 10;
};

struct MeshQuality {
  double min_angle_deg = 0;
  double mean_radius_ratio = 0;
  double min_radius_ratio = 0;
  double area = 0;
  std::size_t worst_triangle = 0;   // the triangle with the smallest angle
  std::size_t below_warning = 0;    // triangles with an angle below the warning angle
};

struct PostProcessResult {
  Grid grid;
  MergeStats merge;
  MeshQuality quality;
  double domain_area = 0;        // from the index (0 when it gives none)
  std::vector<std::string> warnings;  // every warning printed, also in mesh-stats.json
};

MeshQuality mesh_quality(const Grid& grid, double warning_angle_deg = 10);

// The warning for a mesh whose smallest angle is below the warning angle: how many triangles,
// the smallest angle, where (coordinates, region, material) and the likely cause. Empty when the
// mesh is above it.
std::string quality_warning(const Grid& grid, const MeshQuality& quality, double warning_angle_deg);

// Phases 1-3: read, merge, renumber. No files written.
PostProcessResult build_grid(const PostProcessOptions& options);

// Phases 2-3 on the index and its region meshes in memory (pre_process's and mesh2d's results:
// the Python module's path, no file read), the grid build_grid makes from their files. meshes[i]
// is index.regions[i]'s mesh, named sources[i] in messages; `system` (optional) stands for the
// file options.system_path names (read when `system` is null and the path is not empty);
// options.index_path names the index in messages.
PostProcessResult build_grid(const RegionIndex& index, std::vector<RegionMesh> meshes, std::vector<std::string> sources,
                             const SystemFile* system, const PostProcessOptions& options);

// Threads that write the output files at once: the hardware's, at most max_output_threads.
constexpr std::size_t max_output_threads = 4;
std::size_t output_threads();

// Phase 4: grid.json, mesh.msh, mesh.vtu, mesh.mesh, mesh.node/.ele/.poly, mesh-stats.json and
// mesh.png into options.output_dir, the files written concurrently (output_threads()). Exports
// not in options.exports are not written, and an earlier run's copy of one is removed (it would
// describe another grid).
void write_outputs(const PostProcessOptions& options, const PostProcessResult& result);

// The whole stage.
PostProcessResult run_post_process(const PostProcessOptions& options);

}  // namespace offsetmesh::post_process
