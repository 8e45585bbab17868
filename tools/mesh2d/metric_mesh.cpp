#include "tools/mesh2d/metric_mesh.hpp"

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"
#include "tools/mesh2d/loop_layout.hpp"
#include "tools/mesh2d/metric_deployment.hpp"

namespace offsetmesh::mesh2d {

Mesh2dResult mesh_region_in_metric(const BoundaryFile& boundary, const Mesh2dOptions& options, const DensityField* density) {
  Mesh2dResult result;
  const std::string label = region_label(boundary);

  // 1. The metric field and the guard on its node estimate.
  Stopwatch watch;
  std::unique_ptr<GeometricSizeField> geometric = make_geometric_background(boundary);
  std::unique_ptr<SizeField> expression;
  std::unique_ptr<MetricField> metric;
  if (!options.size_expression.empty()) {
    expression = make_expression_size_field(options.size_expression);
    metric = std::make_unique<MetricField>(*expression, boundary.max_size);
  } else if (density != nullptr) {
    metric = std::make_unique<MetricField>(*density, boundary.max_size);
  } else {
    metric = std::make_unique<MetricField>(*geometric, boundary.max_size);
  }
  result.estimated_triangles = estimate_metric_triangle_count(*geometric, *metric);
  check_node_estimate(label, "the metric", result.estimated_triangles, options.max_nodes);
  result.times.size_field_s = watch.wall_s();
  result.times.size_field_cpu_s = watch.cpu_s();
  log_verbose(label + ": estimated " + number_text(result.estimated_triangles, 3) + " triangles (unit triangles of the metric)");

  // 2. Normal offsetting in the metric.
  watch.restart();
  DeploymentOptions deployment = options.deployment;
  deployment.fixed_fill_max_edge = 0;
  std::vector<DeployedNode> nodes = deploy_nodes_in_metric(boundary, *metric, deployment, &result.deployment);
  result.times.deploy_s = watch.wall_s();
  result.times.deploy_cpu_s = watch.cpu_s();

  // 3. The CDT, then flips and smoothing in the metric.
  watch.restart();
  result.mesh = triangulate_region(boundary, nodes, &result.triangulation, QualityOptions{});
  result.metric_improvement = improve_in_metric(result.mesh, *metric, options.metric_improvement);
  result.times.triangulate_s = watch.wall_s();
  result.times.triangulate_cpu_s = watch.cpu_s();
  log_verbose(label + ": in the metric: " + std::to_string(result.metric_improvement.flips) + " flips (" +
              std::to_string(result.metric_improvement.flip_cap_hits) + " passes stopped at the cap), " +
              std::to_string(result.metric_improvement.moves) + " node moves");

  result.metric_quality = compute_metric_quality(result.mesh.nodes, result.mesh.triangles, *metric);
  if (options.compute_quality)
    result.quality = compute_mesh_quality(result.mesh.nodes, result.mesh.triangles,
                                          [&](Vec2 p) { return shortest_spacing(metric->at(p)); });
  return result;
}

}  // namespace offsetmesh::mesh2d
