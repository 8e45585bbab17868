// mesh2d: node deployment by normal offsetting and constrained Delaunay triangulation of one region.
//
// Purpose:  Module 3 of the pipeline (Sullivan & Zhang 1997, section 2). Builds the size field
//           (geometric background mesh of the boundary nodes, optionally blended with a density
//           file or an analytic expression), deploys nodes layer by layer from the boundary loops
//           (where fixed interior nodes lie about sqrt(3) h apart, the centroids of their triangles
//           first: --fixed-fill), triangulates them with every boundary segment a constraint (no
//           node added on a segment), improves the triangles below --quality-angle by interior
//           off-centres and smoothing (--quality improve, the default; --quality paper: the CDT
//           alone), and writes the region mesh. -v prints per-phase timings and mesh quality.
// Reads:    W/regions/region-K.boundary.json (formats/boundary.md); optionally a density file
//           (formats/density.md, from assess) given with --density.
// Writes:   W/regions/region-K.mesh.json (formats/region_mesh.md), atomically.
// Sample runs:
//   mesh2d out/plate/regions/region-1.boundary.json -o out/plate/regions/region-1.mesh.json
//   mesh2d out/plate/regions/region-1.boundary.json -o out/plate/regions/region-1.mesh.json -v
//   mesh2d out/plate/regions/region-1.boundary.json -o out/plate/regions/region-1.mesh.json -v --density out/plate/density.json --gradation 1.3
//   mesh2d region-1.boundary.json -o region-1.mesh.json --size-expr "0.005 + 0.1*x" --placement paper
//   mesh2d region-1.boundary.json -o region-1.mesh.json --quality paper
#include <cstdio>
#include <string>
#include <vector>

#include "libcommon/cli.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"

int main(int argc, char** argv) {
  using namespace offsetmesh::mesh2d;
  Mesh2dOptions options;
  DeploymentOptions& d = options.deployment;
  std::string placement_name = d.placement == Placement::staggered ? "staggered" : "paper";
  std::string quality_name = options.quality.improve ? "improve" : "paper";
  std::string boundary_grading_name = options.boundary_grading ? "on" : "off";
  // Options that act only under one placement or quality mode: given under another, they are
  // refused (exit 2) rather than silently ignored.
  std::vector<CLI::Option*> quality_only;
  CLI::Option* snap_fraction_option = nullptr;
  CLI::Option* fan_angle_option = nullptr;
  CLI::Option* fill_min_option = nullptr;
  return offsetmesh::run_tool(
      argc, argv, "mesh2d", "Mesh one region: normal-offsetting node deployment + constrained Delaunay triangulation.",
      offsetmesh::OutputKind::file,
      [&](CLI::App& app) {
        app.add_option("boundary", options.boundary_path, "region boundary file (W/regions/region-K.boundary.json)")
            ->required()
            ->check(CLI::ExistingFile);
        app.add_option("--density", options.density_path, "density file: target edge length h on a background mesh")
            ->check(CLI::ExistingFile);
        app.add_option("--size-expr", options.size_expression, "target edge length h(x, y) as a muparser expression");
        app.add_option("--placement", placement_name, "new points: staggered (above edge midpoints at sqrt(3)/2 h) or paper (along node normals)")
            ->check(CLI::IsMember({"staggered", "paper"}))
            ->capture_default_str();
        app.add_option("--quality", quality_name, "after the CDT: improve (off-centres inside, smoothing; no boundary node added or moved) or paper (the CDT alone)")
            ->check(CLI::IsMember({"improve", "paper"}))
            ->capture_default_str();
        quality_only.push_back(app.add_option("--quality-angle", options.quality.target_angle_deg, "quality pass: triangles with a smaller angle (deg) are improved")
            ->check(CLI::Range(1.0, 34.0))->capture_default_str());
        quality_only.push_back(app.add_option("--quality-sweeps", options.quality.global_sweeps, "quality pass: then max-min-angle smoothing sweeps over the interior nodes of triangles below 40 deg")
            ->check(CLI::Range(0, 100))->capture_default_str());
        quality_only.push_back(app.add_option("--quality-mean-sweeps", options.quality.mean_sweeps, "quality pass: then sweeps moving interior nodes of triangles with 2r/R below --quality-mean-below to raise the mean radius ratio (0 = off)")
            ->check(CLI::Range(0, 100))->capture_default_str());
        quality_only.push_back(app.add_option("--quality-mean-below", options.quality.mean_below_radius_ratio, "quality pass: the mean sweeps visit nodes of triangles with 2r/R below this")
            ->check(CLI::Range(0.0, 1.0))->capture_default_str());
        quality_only.push_back(app.add_option("--quality-mean-guard", options.quality.mean_guard_angle_deg, "quality pass: a mean-sweep move leaves no star triangle's smallest angle (deg) below this or below that triangle's smallest angle before, whichever is less")
            ->check(CLI::Range(0.0, 60.0))->capture_default_str());
        quality_only.push_back(app.add_option("--quality-fixed-sweeps", options.quality.fixed_sweeps, "quality pass: before the mean sweeps, sweeps moving every interior node near a fixed node to raise the radius ratios of its star, with Delaunay flips (0 = off)")
            ->check(CLI::Range(0, 100))->capture_default_str());
        quality_only.push_back(app.add_option("--quality-fixed-rings", options.quality.fixed_rings, "quality pass: those sweeps visit the interior nodes at most this many edges from a fixed node")
            ->check(CLI::Range(0, 100))->capture_default_str());
        quality_only.push_back(app.add_option("--quality-max-inserted", options.quality.max_inserted_fraction, "quality pass: at most this many off-centres per mesh node")
            ->check(CLI::Range(0.0, 10.0))->capture_default_str());
        app.add_option("--geometry-weight-first", options.geometry_weight_first, "Wg on offset layer 1 (h = Wg hg + (1-Wg) hp)")
            ->check(CLI::Range(0.0, 1.0))->capture_default_str();
        app.add_option("--geometry-weight-later", options.geometry_weight_later, "Wg after offset layer 1")
            ->check(CLI::Range(0.0, 1.0))->capture_default_str();
        app.add_option("--gradation", options.gradation, "gradation limit g on the density field: |grad h| <= g - 1")
            ->check(CLI::Range(1.0, 100.0))->capture_default_str();
        app.add_option("--boundary-grading", boundary_grading_name,
                       "with --density: the region's boundary spacing seeds the gradation limit, so the interior grades from the boundary nodes to the density (off: the paper's layer-1 blend alone)")
            ->check(CLI::IsMember({"on", "off"}))
            ->capture_default_str();
        app.add_option("--smooth", options.smooth_iterations, "Laplacian smoothing sweeps (0 = off)")
            ->check(CLI::Range(0, 1000))->capture_default_str();
        app.add_option("--max-nodes", options.max_nodes, "refuse regions whose estimated node count is above this")
            ->check(CLI::PositiveNumber)->capture_default_str();
        // The paper's tolerances (DeploymentOptions), each a named option.
        app.add_option("--offset-convergence", d.offset_convergence, "2.3: re-evaluate h until it changes by less than this fraction")
            ->check(CLI::Range(1e-6, 1.0))->capture_default_str();
        app.add_option("--offset-max-iterations", d.offset_max_iterations, "2.3: at most this many re-evaluations")
            ->check(CLI::Range(1, 1000))->capture_default_str();
        snap_fraction_option = app.add_option("--snap-fraction", d.snap_fraction, "2.4, --placement paper: neighbours closer than this times h are merged (staggered: 0.7)")
            ->check(CLI::Range(0.0, 1.0))->capture_default_str();
        app.add_option("--insert-fraction", d.insert_fraction, "2.4: gaps wider than this times h get a midpoint")
            ->check(CLI::Range(1.0, 10.0))->capture_default_str();
        app.add_option("--secondary-angle", d.secondary_angle_deg, "2.5: vertex angle (deg) below which a point leaves the row")
            ->check(CLI::Range(0.0, 180.0))->capture_default_str();
        app.add_option("--snap-angle", d.snap_angle_deg, "2.5: vertex angle (deg) below which its neighbours are snapped")
            ->check(CLI::Range(0.0, 180.0))->capture_default_str();
        app.add_option("--collapse-tolerance", d.collapse_tolerance, "2.6.1: collapsed points within this times h of the previous row go")
            ->check(CLI::Range(0.0, 1.0))->capture_default_str();
        app.add_option("--fixed-node-clearance", d.fixed_node_clearance, "deployed points within this times h of a fixed node go (at least the snap fraction: 0.7 with staggered placement)")
            ->check(CLI::Range(0.0, 10.0))->capture_default_str();
        app.add_option("--boundary-clearance", d.boundary_clearance, "deployed points within this times h of a boundary segment go")
            ->check(CLI::Range(0.0, 10.0))->capture_default_str();
        fan_angle_option = app.add_option("--staggered-fan-angle", d.staggered_fan_angle_deg, "staggered: extra points fanned per this turn (deg) at reflex vertices")
            ->check(CLI::Range(1.0, 180.0))->capture_default_str();
        fill_min_option = app.add_option("--fixed-fill-min", d.fixed_fill_min_edge, "fill between fixed nodes: groups of fixed-node triangles whose median edge is below this times h are left alone (the fixed nodes are the mesh there)")
            ->check(CLI::Range(0.0, 100.0))->capture_default_str();
        app.add_option("--fixed-fill", d.fixed_fill_max_edge, "groups of triangles of three fixed nodes with median edge up to this times h get each triangle's centroid as a node before the offsetting (0 = off)")
            ->check(CLI::Range(0.0, 100.0))->capture_default_str();
        app.add_option("--max-layers", d.max_layers, "safety bound on the number of offset layers")
            ->check(CLI::PositiveNumber)->capture_default_str();
      },
      [&](const offsetmesh::CommonOptions& common) {
        options.output_path = common.output;
        d.placement = placement_name == "paper" ? Placement::paper : Placement::staggered;
        options.quality.improve = quality_name == "improve";
        options.boundary_grading = boundary_grading_name == "on";
        options.compute_quality = common.verbose;
        if (snap_fraction_option->count() > 0 && d.placement != Placement::paper)
          throw offsetmesh::UsageError(
              "--snap-fraction acts only with --placement paper (the staggered placement, the default, snaps "
              "neighbours closer than 0.7 h: one point per edge); add --placement paper or leave it out");
        if (fan_angle_option->count() > 0 && d.placement != Placement::staggered)
          throw offsetmesh::UsageError("--staggered-fan-angle acts only with --placement staggered (the default); "
                                       "leave it out with --placement paper");
        if (!options.quality.improve)
          for (const CLI::Option* o : quality_only)
            if (o->count() > 0)
              throw offsetmesh::UsageError(o->get_name() + " acts only with --quality improve (the default); "
                                           "--quality paper is the CDT alone: leave it out");
        if (fill_min_option->count() > 0 && d.fixed_fill_max_edge <= 0)
          throw offsetmesh::UsageError("--fixed-fill-min acts only when the fill between fixed nodes is on; "
                                       "--fixed-fill 0 turns it off: leave one of them out");
        const Mesh2dResult r = run_mesh2d(options);
        const Mesh2dTimes& t = r.times;
        char line[256];
        std::snprintf(line, sizeof line, "read %.3f s, size field %.3f s, deploy %.3f s, triangulate %.3f s, write %.3f s",
                      t.read_s, t.size_field_s, t.deploy_s, t.triangulate_s, t.write_s);
        offsetmesh::log_verbose(line);
        std::snprintf(line, sizeof line, "%d layers, %zu secondary points, %zu Boolean operations, %zu fill points between fixed nodes",
                      r.deployment.layers, r.deployment.secondary_points, r.deployment.boolean_operations,
                      r.deployment.fixed_fill_points);
        offsetmesh::log_verbose(line);
        if (options.compute_quality) offsetmesh::log_verbose(r.quality.summary());
      });
}
