#include "tools/mesh2d/mesh2d_run.hpp"

#include <cmath>

#include "libcommon/number_text.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/mesh2d/laplacian_smoothing.hpp"
#include "tools/mesh2d/loop_layout.hpp"
#include "tools/mesh2d/metric_mesh.hpp"

namespace offsetmesh::mesh2d {

Mesh2dResult mesh_region(const BoundaryFile& boundary, const Mesh2dOptions& options, const DensityField* density) {
  if (options.metric == MetricMode::anisotropic) return mesh_region_in_metric(boundary, options, density);
  Mesh2dResult result;
  const std::string label = region_label(boundary);

  // 1. Size fields: the geometric background, the optional physics field, their blend.
  Stopwatch watch;
  // The boundary CDT is the background mesh's and, with the deployed nodes inserted, the region's.
  BoundaryCdtPtr boundary_cdt = prepare_boundary_cdt(boundary);
  std::unique_ptr<GeometricSizeField> geometric = make_geometric_background(boundary, triangulate_boundary(*boundary_cdt));
  std::unique_ptr<SizeField> physics;
  if (!options.size_expression.empty()) {
    physics = make_expression_size_field(options.size_expression);
  } else if (density != nullptr) {
    physics = make_graded_density_field(*density, options.gradation, options.boundary_grading ? geometric.get() : nullptr);
  }
  BlendedSize size;
  size.geometric = geometric.get();
  size.physics = physics.get();
  size.geometry_weight_first_layer = options.geometry_weight_first;
  size.geometry_weight_later = options.geometry_weight_later;
  size.max_size = boundary.max_size;
  // Resource guard: about one node per two triangles.
  result.estimated_triangles = estimate_triangle_count(*geometric, size);
  check_node_estimate(label, "the size field", result.estimated_triangles, options.max_nodes);
  result.times.size_field_s = watch.wall_s();
  result.times.size_field_cpu_s = watch.cpu_s();
  log_verbose(label + ": estimated " + number_text(result.estimated_triangles, 3) + " triangles");

  // 2. Node deployment by normal offsetting.
  watch.restart();
  std::vector<DeployedNode> nodes = deploy_nodes(boundary, size, options.deployment, &result.deployment);
  result.times.deploy_s = watch.wall_s();
  result.times.deploy_cpu_s = watch.cpu_s();

  // 3. Constrained Delaunay triangulation of boundary and deployed nodes.
  watch.restart();
  result.mesh = triangulate_region(std::move(boundary_cdt), boundary, nodes, &result.triangulation, options.quality);
  // 4. Optional Laplacian smoothing (2.9) over the mesh's own connectivity; boundary and fixed
  //    nodes stay, and a move that would invert a triangle is not made.
  if (options.smooth_iterations > 0) {
    std::vector<DeployedNode> mesh_nodes(result.mesh.nodes.size());
    for (std::size_t i = 0; i < mesh_nodes.size(); ++i)
      mesh_nodes[i] = {result.mesh.nodes[i], result.mesh.origin[i], result.mesh.layer[i], result.mesh.boundary_ids[i]};
    SmoothingOptions smoothing;
    smoothing.iterations = options.smooth_iterations;
    smooth_deployed_nodes(mesh_nodes, result.mesh.triangles, smoothing);
    for (std::size_t i = 0; i < mesh_nodes.size(); ++i) result.mesh.nodes[i] = mesh_nodes[i].position;
  }
  result.times.triangulate_s = watch.wall_s();
  result.times.triangulate_cpu_s = watch.cpu_s();
  const TriangulationStats& ts = result.triangulation;
  const std::size_t dropped = ts.dropped_outside + ts.dropped_on_constraint + ts.dropped_duplicate;
  if (options.quality.improve)
    log_verbose(label + ": quality pass: " + std::to_string(ts.quality_bad_before) + " -> " + std::to_string(ts.quality_bad_after) +
                " triangles below " + number_text(options.quality.target_angle_deg, 3) + " deg; " + std::to_string(ts.quality_inserted) +
                " off-centres inserted, " + std::to_string(ts.quality_rejected) + " rejected, " + std::to_string(ts.quality_removed) +
                " interior nodes removed, " + std::to_string(ts.quality_moved) + " node moves (" +
                std::to_string(ts.quality_mean_moved) + " mean, " + std::to_string(ts.quality_fixed_moved) + " near fixed nodes)");
  if (dropped > 0)
    log_verbose(label + ": dropped " + std::to_string(dropped) + " deployed nodes (" + std::to_string(ts.dropped_outside) +
                " outside, " + std::to_string(ts.dropped_on_constraint) + " on a segment, " +
                std::to_string(ts.dropped_duplicate) + " duplicates)");

  if (options.compute_quality)
    result.quality = compute_mesh_quality(result.mesh.nodes, result.mesh.triangles, [&](Vec2 p) { return size.at(p, 2); });
  return result;
}

Mesh2dResult run_mesh2d(const Mesh2dOptions& options) {
  if (!options.density_path.empty() && !options.size_expression.empty())
    throw UsageError("give either --density or --size-expr, not both");
  Stopwatch watch;
  const BoundaryFile boundary = read_boundary_file(options.boundary_path);
  check_loop_layout(boundary, options.boundary_path);
  std::optional<DensityField> density;
  if (!options.density_path.empty()) density = read_density_file(options.density_path);
  const double read_s = watch.wall_s();
  const double read_cpu_s = watch.cpu_s();

  Mesh2dResult result = mesh_region(boundary, options, density ? &*density : nullptr);
  result.times.read_s = read_s;
  result.times.read_cpu_s = read_cpu_s;

  watch.restart();
  write_region_mesh_file(options.output_path, result.mesh);
  result.times.write_s = watch.wall_s();
  result.times.write_cpu_s = watch.cpu_s();
  return result;
}

}  // namespace offsetmesh::mesh2d
