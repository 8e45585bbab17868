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
//   mesh2d out/plate/regions/region-1.boundary.json -o out/plate/regions/region-1.mesh.json -v --density out/plate/density.json --gradation 0.3
//   mesh2d region-1.boundary.json -o region-1.mesh.json --size-expr "0.005 + 0.1*x" --placement paper
//   mesh2d region-1.boundary.json -o region-1.mesh.json --quality paper
//   mesh2d out/plate/regions/region-1.boundary.json -o out/plate/regions/region-1.mesh.json -v --density out/plate/density.json --metric anisotropic
#include <cstdio>
#include <string>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "libcommon/cli.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"

namespace {

using namespace offsetmesh::mesh2d;

// The tuning groups, listed by --help-all only (libcommon/cli.hpp).
const char* const size_field_group = "Size field";
const char* const deployment_group = "Node deployment (the paper's tolerances)";
const char* const quality_group = "Quality pass";
const char* const guard_group = "Resource guards";

// The options as parsed: the option structs, the mode names given as words, and the options that
// act only under one placement or quality mode (given under another, they are refused, exit 2,
// rather than silently ignored).
struct CommandLine {
  Mesh2dOptions options;
  std::string placement = options.deployment.placement == Placement::staggered ? "staggered" : "paper";
  std::string quality = options.quality.improve ? "improve" : "paper";
  std::string boundary_grading = options.boundary_grading ? "on" : "off";
  std::string metric = "isotropic";
  std::vector<CLI::Option*> quality_only;
  CLI::Option* snap_fraction = nullptr;
  CLI::Option* fan_angle = nullptr;
  CLI::Option* edge_weight = nullptr;
  CLI::Option* fill_min = nullptr;
  CLI::Option* metric_sweeps = nullptr;
  CLI::Option* smooth = nullptr;
};

void add_user_options(CLI::App& app, CommandLine& c) {
  Mesh2dOptions& o = c.options;
  app.add_option("boundary", o.boundary_path, "region boundary file (W/regions/region-K.boundary.json)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--density", o.density_path, "density file: target edge length h on a background mesh")
      ->check(CLI::ExistingFile);
  app.add_option("--size-expr", o.size_expression, "target edge length h(x, y) as a muparser expression");
  app.add_option("--placement", c.placement, "new points: staggered (above edge midpoints at about sqrt(3)/2 h: --staggered-edge-weight) or paper (along node normals)")
      ->check(CLI::IsMember({"staggered", "paper"}))
      ->capture_default_str();
  app.add_option("--quality", c.quality, "after the CDT: improve (off-centres inside, smoothing; no boundary node added or moved) or paper (the CDT alone)")
      ->check(CLI::IsMember({"improve", "paper"}))
      ->capture_default_str();
  app.add_option("--gradation", o.gradation,
                 "gradation slope s, as assess's: the boundary spacing grows into the density at |grad h| <= s "
                 "(0: off; 0.2 is the growth factor 1.2 per edge that mesh2d's --gradation used to take)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
}

void add_size_field_options(CLI::App& app, CommandLine& c) {
  Mesh2dOptions& o = c.options;
  app.add_option("--metric", c.metric,
                 "isotropic (the paper's method on the size h) or anisotropic (rows offset, spaced, triangulated and "
                 "improved in the density's metric; docs/tools/mesh2d.md)")
      ->check(CLI::IsMember({"isotropic", "anisotropic"}))->capture_default_str()->group(size_field_group);
  app.add_option("--geometry-weight-first", o.geometry_weight_first, "weight Wg of the geometric size on offset layer 1 (h = Wg hg + (1-Wg) hp)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(size_field_group);
  app.add_option("--geometry-weight-later", o.geometry_weight_later, "weight Wg of the geometric size after offset layer 1")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(size_field_group);
  app.add_option("--boundary-grading", c.boundary_grading,
                 "with --density: the region's boundary spacing seeds the gradation limit, so the interior grades from the boundary nodes to the density (off: the paper's layer-1 blend alone)")
      ->check(CLI::IsMember({"on", "off"}))->capture_default_str()->group(size_field_group);
}

void add_deployment_options(CLI::App& app, CommandLine& c) {
  DeploymentOptions& d = c.options.deployment;
  app.add_option("--offset-convergence", d.offset_convergence, "re-evaluate h at a new point until it changes by less than this fraction (paper 2.3)")
      ->check(CLI::Range(1e-6, 1.0))->capture_default_str()->group(deployment_group);
  app.add_option("--offset-max-iterations", d.offset_max_iterations, "at most this many re-evaluations of h at a new point (paper 2.3)")
      ->check(CLI::Range(1, 1000))->capture_default_str()->group(deployment_group);
  c.snap_fraction = app.add_option("--snap-fraction", d.snap_fraction, "--placement paper: neighbours in a row closer than this times h are merged (staggered: 0.7) (paper 2.4)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(deployment_group);
  app.add_option("--insert-fraction", d.insert_fraction, "gaps in a row wider than this times h get a midpoint (paper 2.4)")
      ->check(CLI::Range(1.0, 10.0))->capture_default_str()->group(deployment_group);
  app.add_option("--secondary-angle", d.secondary_angle_deg, "a row vertex with a smaller angle (deg) leaves the row, its two neighbours joined (paper 2.5)")
      ->check(CLI::Range(0.0, 180.0))->capture_default_str()->group(deployment_group);
  app.add_option("--snap-angle", d.snap_angle_deg, "a row vertex with a smaller angle (deg) also has its two neighbours snapped together (paper 2.5)")
      ->check(CLI::Range(0.0, 180.0))->capture_default_str()->group(deployment_group);
  app.add_option("--collapse-tolerance", d.collapse_tolerance, "points of a collapsed loop within this times h of the previous row are dropped (paper 2.6.1)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(deployment_group);
  app.add_option("--fixed-node-clearance", d.fixed_node_clearance, "deployed points within this times h of a fixed node go (at least the snap fraction: 0.7 with staggered placement)")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str()->group(deployment_group);
  app.add_option("--boundary-clearance", d.boundary_clearance, "deployed points within this times h of a boundary segment go")
      ->check(CLI::Range(0.0, 10.0))->capture_default_str()->group(deployment_group);
  c.fan_angle = app.add_option("--staggered-fan-angle", d.staggered_fan_angle_deg, "staggered: extra points fanned per this turn (deg) at reflex vertices")
      ->check(CLI::Range(1.0, 180.0))->capture_default_str()->group(deployment_group);
  c.edge_weight = app.add_option("--staggered-edge-weight", d.staggered_edge_weight, "staggered: a new point at sqrt(3)/2 h^(1-w) s^w above an edge of length s (0: sqrt(3)/2 h)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(deployment_group);
  c.fill_min = app.add_option("--fixed-fill-min", d.fixed_fill_min_edge, "fill between fixed nodes: groups of fixed-node triangles whose median edge is below this times h are left alone (the fixed nodes are the mesh there)")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str()->group(deployment_group);
  app.add_option("--fixed-fill", d.fixed_fill_max_edge, "groups of triangles of three fixed nodes with median edge up to this times h get each triangle's centroid as a node before the offsetting (0 = off)")
      ->check(CLI::Range(0.0, 100.0))->capture_default_str()->group(deployment_group);
}

void add_quality_options(CLI::App& app, CommandLine& c) {
  QualityOptions& q = c.options.quality;
  const auto quality_only = [&](CLI::Option* option) { c.quality_only.push_back(option->capture_default_str()->group(quality_group)); };
  quality_only(app.add_option("--quality-angle", q.target_angle_deg, "triangles with a smaller angle (deg) are improved")->check(CLI::Range(1.0, 34.0)));
  quality_only(app.add_option("--quality-sweeps", q.global_sweeps, "then max-min-angle smoothing sweeps over the interior nodes of triangles below 40 deg")
                   ->check(CLI::Range(0, 100)));
  quality_only(app.add_option("--quality-mean-sweeps", q.mean_sweeps, "then sweeps moving interior nodes of triangles with 2r/R below --quality-mean-below to raise the mean radius ratio (0 = off)")
                   ->check(CLI::Range(0, 100)));
  quality_only(app.add_option("--quality-mean-below", q.mean_below_radius_ratio, "the mean sweeps visit nodes of triangles with 2r/R below this")
                   ->check(CLI::Range(0.0, 1.0)));
  quality_only(app.add_option("--quality-mean-guard", q.mean_guard_angle_deg, "a mean-sweep move leaves no star triangle's smallest angle (deg) below this or below that triangle's smallest angle before, whichever is less")
                   ->check(CLI::Range(0.0, 60.0)));
  quality_only(app.add_option("--quality-fixed-sweeps", q.fixed_sweeps, "before the mean sweeps, sweeps moving every interior node near a fixed node to raise the radius ratios of its star, with Delaunay flips (0 = off)")
                   ->check(CLI::Range(0, 100)));
  quality_only(app.add_option("--quality-fixed-rings", q.fixed_rings, "those sweeps visit the interior nodes at most this many edges from a fixed node")
                   ->check(CLI::Range(0, 100)));
  quality_only(app.add_option("--quality-max-inserted", q.max_inserted_fraction, "at most this many off-centres per mesh node")
                   ->check(CLI::Range(0.0, 10.0)));
  c.metric_sweeps = app.add_option("--metric-sweeps", c.options.metric_improvement.sweeps,
                 "--metric anisotropic: rounds of metric flips and one smoothing sweep in the metric after the CDT (0 = the CDT alone)")
      ->check(CLI::Range(0, 100))->capture_default_str()->group(quality_group);
  c.smooth = app.add_option("--smooth", c.options.smooth_iterations, "Laplacian smoothing sweeps after the CDT, under either --quality (0 = off; paper 2.9)")
      ->check(CLI::Range(0, 1000))->capture_default_str()->group(quality_group);
}

void add_guard_options(CLI::App& app, CommandLine& c) {
  app.add_option("--max-nodes", c.options.max_nodes, "refuse regions whose estimated node count is above this")
      ->check(CLI::PositiveNumber)->capture_default_str()->group(guard_group);
  app.add_option("--max-layers", c.options.deployment.max_layers, "safety bound on the number of offset layers")
      ->check(CLI::PositiveNumber)->capture_default_str()->group(guard_group);
}

// The mode words into the option structs.
void apply_modes(CommandLine& c, const offsetmesh::CommonOptions& common) {
  Mesh2dOptions& o = c.options;
  o.output_path = common.output;
  o.deployment.placement = c.placement == "paper" ? Placement::paper : Placement::staggered;
  o.quality.improve = c.quality == "improve";
  o.boundary_grading = c.boundary_grading == "on";
  o.compute_quality = common.verbose;
  if (o.gradation >= 1.0)
    offsetmesh::log_warning("--gradation " + offsetmesh::number_text(o.gradation) +
                            " is a slope |grad h| <= s (neighbours up to " + offsetmesh::number_text(1 + o.gradation) +
                            " times larger); a growth factor g per edge is --gradation g-1, e.g. 1.2 -> 0.2");
  o.metric = c.metric == "anisotropic" ? MetricMode::anisotropic : MetricMode::isotropic;
}

void refuse_options_out_of_mode(const CommandLine& c) {
  const Mesh2dOptions& o = c.options;
  if (c.snap_fraction->count() > 0 && o.deployment.placement != Placement::paper)
    throw offsetmesh::UsageError(
        "--snap-fraction acts only with --placement paper (the staggered placement, the default, snaps "
        "neighbours closer than 0.7 h: one point per edge); add --placement paper or leave it out");
  if (c.fan_angle->count() > 0 && o.deployment.placement != Placement::staggered)
    throw offsetmesh::UsageError("--staggered-fan-angle acts only with --placement staggered (the default); "
                                 "leave it out with --placement paper");
  if (c.edge_weight->count() > 0 && o.deployment.placement != Placement::staggered)
    throw offsetmesh::UsageError("--staggered-edge-weight acts only with --placement staggered (the default); "
                                 "leave it out with --placement paper");
  if (!o.quality.improve)
    for (const CLI::Option* option : c.quality_only)
      if (option->count() > 0)
        throw offsetmesh::UsageError(option->get_name() + " acts only with --quality improve (the default); "
                                     "--quality paper is the CDT alone: leave it out");
  if (c.metric_sweeps->count() > 0 && o.metric != MetricMode::anisotropic)
    throw offsetmesh::UsageError("--metric-sweeps acts only with --metric anisotropic; leave it out or add --metric anisotropic");
  if (o.metric == MetricMode::anisotropic) {
    std::vector<const CLI::Option*> isotropic_only(c.quality_only.begin(), c.quality_only.end());
    isotropic_only.push_back(c.smooth);
    for (const CLI::Option* option : isotropic_only)
      if (option->count() > 0)
        throw offsetmesh::UsageError(option->get_name() + " acts only with --metric isotropic (the default); "
                                     "--metric anisotropic improves the CDT in the metric (--metric-sweeps): leave it out");
  }
  if (c.fill_min->count() > 0 && o.deployment.fixed_fill_max_edge <= 0)
    throw offsetmesh::UsageError("--fixed-fill-min acts only when the fill between fixed nodes is on; "
                                 "--fixed-fill 0 turns it off: leave one of them out");
}

// -v: per-phase times, deployment counts and, when computed, the mesh quality.
void log_result(const Mesh2dResult& r, const Mesh2dOptions& o) {
  const Mesh2dTimes& t = r.times;
  char line[256];
  std::snprintf(line, sizeof line, "read %.3f s, size field %.3f s, deploy %.3f s, triangulate %.3f s, write %.3f s",
                t.read_s, t.size_field_s, t.deploy_s, t.triangulate_s, t.write_s);
  offsetmesh::log_verbose(line);
  std::snprintf(line, sizeof line, "CPU: read %.3f s, size field %.3f s, deploy %.3f s, triangulate %.3f s, write %.3f s",
                t.read_cpu_s, t.size_field_cpu_s, t.deploy_cpu_s, t.triangulate_cpu_s, t.write_cpu_s);
  offsetmesh::log_verbose(line);
  std::snprintf(line, sizeof line, "%d layers, %zu secondary points, %zu Boolean operations, %zu fill points between fixed nodes",
                r.deployment.layers, r.deployment.secondary_points, r.deployment.boolean_operations,
                r.deployment.fixed_fill_points);
  offsetmesh::log_verbose(line);
  if (o.compute_quality) offsetmesh::log_verbose(r.quality.summary());
  if (o.metric == MetricMode::anisotropic) offsetmesh::log_verbose(r.metric_quality.summary());
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Blocks up to 32 MB (CGAL's growing face and vertex blocks, the deployment's arrays) from the
  // heap, whose freed space later phases reuse, instead of fresh mmap'd pages each time (fewer page
  // faults, the same peak; see docs/decisions.md#mesh2d-malloc).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
  CommandLine c;
  return offsetmesh::run_tool(
      argc, argv, "mesh2d", "Mesh one region: normal-offsetting node deployment + constrained Delaunay triangulation.",
      offsetmesh::OutputKind::file,
      [&](CLI::App& app) {
        add_user_options(app, c);
        add_size_field_options(app, c);
        add_deployment_options(app, c);
        add_quality_options(app, c);
        add_guard_options(app, c);
      },
      [&](const offsetmesh::CommonOptions& common) {
        apply_modes(c, common);
        refuse_options_out_of_mode(c);
        log_result(run_mesh2d(c.options), c.options);
      });
}
