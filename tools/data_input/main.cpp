// Purpose: data_input, stage 1 of the offsetmesh pipeline: reads a 2D problem and writes its
//   boundary, discretised at the boundary resolution h0 = (largest bounding-box extent) /
//   boundary_resolution with the spacing reduced in narrow gaps, and the system definition.
// Reads: INPUT, one of: a native problem JSON (formats/problem.md), a Triangle .poly file (with its
//   .node file when the .poly has no vertices), a polygon-archive contours JSON array, an IGES file,
//   an SVG drawing or a Gmsh 1D mesh (docs/imports.md).
// Writes: DIR/geometry.json (formats/geometry.md), DIR/system.json (formats/system.md), and
//   DIR/mesh.json when the problem has a "mesh" parameters object.
// Sample runs:
//   data_input data/plate/problem.json -o work/plate
//   data_input ../shared/cases/triangle-poly/la.poly -o work/la --boundary-resolution 85
//   data_input ../shared/cases/polygon-archive/held-1.json -o work/held-1 -v
//   data_input ../shared/cases/triangle-poly/face.poly -o work/face --convex-hull
//   data_input data/lshape/problem.json -o work/ls-2 --density work/ls-1/density.json
//   data_input big.json -o work/big --max-boundary-nodes 2e7   (the guard's limit raised)
//   data_input ../shared/cases/polygon-archive/held-7a.json -o work/h7a --wedge-min-spacing 0.02
//   data_input ../shared/cases/polygon-archive/held-7c.json -o work/h7c --gap-spacings 3   (3 spacings across thin walls)
#include <optional>
#include <utility>

#include "libcommon/cli.hpp"
#include "libcommon/error.hpp"
#include "tools/data_input/boundary_resampling.hpp"
#include "tools/data_input/metric_resampling.hpp"
#include "tools/data_input/data_input.hpp"

int main(int argc, char** argv) {
  using namespace offsetmesh;
  data_input::DataInputOptions options;
  int boundary_resolution = 0, physics_resolution = -1;
  CLI::Option* br = nullptr;
  CLI::Option* pr = nullptr;
  std::string density_path;
  std::string metric = "isotropic";
  return run_tool(
      argc, argv, "data_input", "Reads a 2D problem and writes its discretised boundary and system definition.",
      offsetmesh::OutputKind::folder,
      [&](CLI::App& app) {
        app.add_option("INPUT", options.input, "problem JSON, Triangle .poly, contours JSON, IGES .igs/.iges, SVG .svg or Gmsh 1D .msh")->required();
        br = app.add_option("--boundary-resolution", boundary_resolution,
                            "h0 = largest bounding-box extent / N (overrides the problem's)");
        pr = app.add_option("--physics-resolution", physics_resolution, "physics resolution (overrides the problem's)");
        app.add_flag("--convex-hull", options.convex_hull, "the convex hull closes the domain (Triangle's -c)");
        app.add_option("--max-boundary-nodes", options.discretisation.max_boundary_nodes,
                       "resource guard: refuse a boundary resolution that would make more boundary points than this")
            ->check(CLI::PositiveNumber)
            ->capture_default_str()
            ->group("Resource guards");
        app.add_option("--gap-spacings", options.discretisation.feature.gap_spacings,
                       "every gap between boundary pieces (a thin wall, a narrow channel) is at least this many "
                       "boundary spacings wide, down to the spacing floors")
            ->check(CLI::Range(1.0, 10.0))
            ->capture_default_str()
            ->group("Boundary spacing");
        app.add_option("--wedge-min-spacing", options.discretisation.feature.wedge_min_spacing_ratio,
                       "floor of the spacing in a gap between two sides of one nearby feature (a sharp wedge), "
                       "as a fraction of h0")
            ->check(CLI::PositiveNumber)
            ->capture_default_str()
            ->group("Boundary spacing");
        app.add_option("--min-spacing", options.discretisation.feature.min_spacing_ratio,
                       "floor of the spacing in a gap between features joined only far away, as a fraction of h0")
            ->check(CLI::PositiveNumber)
            ->capture_default_str()
            ->group("Boundary spacing");
        app.add_option("--wedge-tip-angle", options.discretisation.feature.wedge_tip_angle_deg,
                       "degrees: at a corner of two straight sides sharper than this, one segment spans the tip "
                       "where the wedge is narrower than --gap-spacings spacings; at a vertex of 3+ pieces, sharper "
                       "sectors are cut and graded to their width, with a graded fan of fixed points beside each cut "
                       "(0: off)")
            ->check(CLI::NonNegativeNumber)
            ->capture_default_str()
            ->group("Boundary spacing");
        app.add_option("--density", density_path,
                       "a previous density.json: the spacing on every curve (boundary, holes, interfaces) is also at most its h (boundary adaptive)");
        app.add_option("--metric", metric,
                       "with a tensor --density: isotropic (its shortest spacing h) or anisotropic (the boundary at unit "
                       "metric length along it)")
            ->check(CLI::IsMember({"isotropic", "anisotropic"}))
            ->capture_default_str();
      },
      [&](const CommonOptions& common) {
        if (br->count()) options.boundary_resolution = boundary_resolution;
        if (pr->count()) options.physics_resolution = physics_resolution;
        if (!density_path.empty()) {
          data_input::DensityNodes nodes = metric == "anisotropic" ? data_input::read_density_nodes_in_metric(density_path)
                                                                   : data_input::read_density_nodes(density_path);
          options.discretisation.spacing_samples = std::move(nodes.boundary);
          options.density_interior_nodes = std::move(nodes.interior);
        }
        const auto result = data_input::run_data_input(options);
        data_input::write_data_input_outputs(common.output, result);
      });
}
