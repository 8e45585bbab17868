// pre_process: split the problem's boundary into one boundary file per material region.
//
// Purpose: Module 2 of the pipeline (Sullivan & Zhang 1997): all closed loops of the geometry's
//   segment graph found, ranked by decreasing area, nesting determined; every bounded face that
//   `triangle -p` would mesh becomes one region, with its outer loop clockwise and its holes
//   counter-clockwise (region on the right); interface loops shared by two regions carry identical
//   point ids; slits and free vertices go to the region holding them; sources are located.
// Reads:  geometry file (formats/geometry_file.hpp): points, spacing, segments (group, entity),
//   regions (seed / loop_entity, material, max_size), default_material, the material table
//   (materials: the system file's ids, so the regions' material ids are the same with or without
//   --system), holes, fixed_points, convex_hull, h0. With --system: the disc/point sources to
//   locate; its materials and groups must agree with the geometry's by id and name (exit 1 naming
//   both files otherwise).
// Writes: OUT/region-K.boundary.json (K = 1..n, formats/boundary_file.hpp) and OUT/index.json
//   (tools/pre_process/README.md). Invalid geometry (open loop, self-intersecting or crossing
//   loops, zero-length or duplicate segment, duplicate point) exits 1 naming entity and coordinates;
//   so do points outside the coordinate range data_input keeps to (|x|, |y| <= 1e30, extent >= 1e-30
//   and >= 1e-9 times the largest |coordinate|), e.g. in a hand-written geometry file:
//   "geometry.json: points[1] (segments[0], rectangle 'sq'): the point (1e+300, 0) lies beyond
//   |x|, |y| <= 1e+30, the coordinate range offsetmesh computes in: rescale the problem (its units)
//   into that range".
// Sample runs:
//   pre_process W/geometry.json -o W/regions
//   pre_process W/geometry.json -o W/regions --system W/system.json -v
#include <optional>
#include <string>

#include "formats/geometry_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/cli.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/pre_process/region_split.hpp"

int main(int argc, char** argv) {
  std::string geometry_path, system_path;
  return offsetmesh::run_tool(
      argc, argv, "pre_process", "Split a geometry file into one boundary file per material region", offsetmesh::OutputKind::folder,
      [&](CLI::App& app) {
        app.add_option("geometry", geometry_path, "geometry file written by data_input")->required();
        app.add_option("--system", system_path, "system file: the sources to locate; its materials and groups must match the geometry's");
      },
      [&](const offsetmesh::CommonOptions& options) {
        using namespace offsetmesh;
        GeometryFile geometry;
        std::optional<SystemFile> system;
        {
          PhaseTimer timer("read");
          geometry = read_geometry_file(geometry_path);
          if (!system_path.empty()) system = read_system_file(system_path);
        }
        const pre_process::RegionSplit split =
            pre_process::split_regions(geometry, geometry_path, system ? &*system : nullptr, system_path);
        {
          PhaseTimer timer("write");
          pre_process::write_region_split(split, options.output);
        }
        log_info(std::to_string(split.regions.size()) + " region(s), domain area " +
                 std::to_string(split.index.domain_area) + " -> " + options.output + "/index.json");
      });
}
