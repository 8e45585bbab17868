// post_process: merges the region meshes of one geometry into the grid and its exports.
//
// Purpose:  Module 4 of the pipeline. Reads the region meshes listed by pre_process's index,
//           coalesces the nodes shared by two regions (by geometry point id, coordinates
//           checked), renumbers the nodes with reverse Cuthill-McKee (bandwidth before/after with
//           -v and in the grid file), attaches boundary groups, and writes the grid and exports.
// Reads:    W/regions/index.json (offsetmesh-region-index) and the region-K.mesh.json files it
//           lists (each mesh's material and groups must be its index entry's); optionally
//           W/system.json (--system), whose material and group ids and names must be the grid's
//           (exit 1 naming both files otherwise) and which names groups the meshes left unnamed.
// Writes:   W/grid.json (formats/grid.md), W/mesh.msh (Gmsh MSH 4.1 ASCII, physical groups named
//           after materials and boundary groups), W/mesh.vtu (VTK XML, cell data material and
//           region), W/mesh.mesh (medit, for FreeFem++ readmesh), W/mesh.png (the mesh drawn),
//           W/mesh-stats.json (counts, quality, bandwidths, areas: what scripts/adapt reports);
//           W/mesh.node/.ele/.poly (Triangle). --exports picks which of msh, vtu, medit, triangle
//           are written (default all; a loop's intermediate iterations need only grid.json);
//           --no-picture: no mesh.png. An output left out is removed from W (never a stale one
//           beside the new grid). scripts/adapt passes --exports and --no-picture from its own
//           --exports (default msh,vtu, no picture).
// Sample runs:
//   post_process out/plate/regions/index.json -o out/plate
//   post_process out/plate/regions/index.json -o out/plate --system out/plate/system.json -v
//   post_process out/plate/regions/index.json -o out/plate --exports vtu --no-picture
#include <string>

#include "libcommon/cli.hpp"
#include "tools/post_process/post_process.hpp"

int main(int argc, char** argv) {
  offsetmesh::post_process::PostProcessOptions options;
  std::string exports = "all";
  return offsetmesh::run_tool(
      argc, argv, "post_process", "Merge region meshes into one renumbered grid and export it (msh, vtu, medit, png).",
      offsetmesh::OutputKind::folder,
      [&](CLI::App& app) {
        app.add_option("index", options.index_path, "region index written by pre_process (W/regions/index.json)")
            ->required()
            ->check(CLI::ExistingFile);
        app.add_option("--system", options.system_path, "system file (W/system.json): checked against the grid's material and group names; names unnamed groups")
            ->check(CLI::ExistingFile);
        app.add_option("--picture-width", options.picture_width_px, "width of mesh.png in pixels")
            ->check(CLI::Range(16, 20000));
        app.add_flag("!--no-picture", options.write_picture, "do not draw mesh.png (an earlier run's is removed)");
        app.add_option("--quality-warning-angle", options.quality_warning_angle_deg,
                       "warn (even under -q) when the final mesh has an angle below this (deg), naming the place "
                       "and the likely cause; also in mesh-stats.json \"warnings\"")
            ->check(CLI::Range(0.0, 60.0))
            ->capture_default_str();
        app.add_option("--exports", exports,
                       "exports besides grid.json and mesh-stats.json: all, none, or a comma list of msh, vtu, "
                       "medit, triangle (mesh.node/.ele/.poly); one left out is removed from the output folder")
            ->capture_default_str();
      },
      [&](const offsetmesh::CommonOptions& common) {
        options.output_dir = common.output;
        options.exports = offsetmesh::post_process::parse_export_set(exports);
        offsetmesh::post_process::run_post_process(options);
      });
}
