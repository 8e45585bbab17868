// The mesh2d stage as a library function: read the boundary file (and density file), build the
// size fields, deploy nodes, triangulate, write the region mesh. main.cpp is a thin wrapper.
#pragma once

#include <string>

#include "formats/boundary_file.hpp"
#include "formats/density_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "tools/mesh2d/mesh_quality.hpp"
#include "tools/mesh2d/metric_improvement.hpp"
#include "tools/mesh2d/node_deployment.hpp"
#include "tools/mesh2d/size_field.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {

// Default resource guard: refuse regions whose estimated node count is above this.
inline constexpr double default_max_nodes = 20e6;

// mesh2d's default quality pass: on, with QualityOptions' tolerances (the mean smoothing included)
// and two smoothing sweeps over the interior nodes of triangles below 40 deg, for about 3% of
// mesh2d's CPU time (docs/decisions.md#quality-sweeps; the present figures in docs/tools/mesh2d.md).
inline constexpr int default_quality_sweeps = 2;
inline QualityOptions default_quality_options() {
  QualityOptions q;
  q.improve = true;
  q.global_sweeps = default_quality_sweeps;
  return q;
}

// --metric: isotropic is the paper's method on the size h (the default); anisotropic deploys,
// triangulates and improves in the metric (metric_mesh.hpp).
enum class MetricMode { isotropic, anisotropic };

struct Mesh2dOptions {
  std::string boundary_path;          // region-K.boundary.json
  std::string output_path;            // region-K.mesh.json ("-" for stdout)
  std::string density_path;           // optional density file (physics field hp)
  std::string size_expression;        // optional muparser expression of x, y (physics field hp)
  DeploymentOptions deployment;
  double geometry_weight_first = 0.75;  // Wg on offset layer 1 (the paper)
  double geometry_weight_later = 0.0;   // Wg after layer 1 (the paper)
  // Gradation slope of the boundary spacing into the density (libcommon/size_field.hpp); the density
  // itself is used as given (assess grades it).
  double gradation = default_gradation;
  // The region's boundary spacing is graded into the density (make_graded_density_field), so the
  // interior grades from the boundary nodes to the density; false: the paper's blend alone.
  bool boundary_grading = true;
  int smooth_iterations = 0;            // Laplacian smoothing sweeps (2.9), off by default
  // The quality pass after the CDT (triangulate.hpp): on by default (--quality improve); off
  // (--quality paper) gives the paper's mesh, the CDT of the deployed nodes alone.
  QualityOptions quality = default_quality_options();
  double max_nodes = default_max_nodes; // resource guard on the estimated node count
  bool compute_quality = true;          // fill Mesh2dResult::quality (costs about 15% of the run)
  MetricMode metric = MetricMode::isotropic;
  MetricImprovementOptions metric_improvement;  // --metric anisotropic: flips and smoothing
};

// Wall-clock and process CPU seconds per phase (on a shared machine the CPU figures are the
// comparable ones).
struct Mesh2dTimes {
  double read_s = 0, size_field_s = 0, deploy_s = 0, triangulate_s = 0, write_s = 0;
  double read_cpu_s = 0, size_field_cpu_s = 0, deploy_cpu_s = 0, triangulate_cpu_s = 0, write_cpu_s = 0;
};

struct Mesh2dResult {
  RegionMesh mesh;
  MeshQuality quality;                // empty unless options.compute_quality
  DeploymentStats deployment;
  TriangulationStats triangulation;
  Mesh2dTimes times;
  double estimated_triangles = 0;
  MetricQuality metric_quality;       // --metric anisotropic only
  MetricImprovementStats metric_improvement;
};

// Meshes one region in memory. `density` (optional) is the physics field before gradation
// limiting; options.size_expression, when not empty, is used instead of it if both are given
// (the caller rejects that combination). Throws InputError when the estimate exceeds max_nodes.
Mesh2dResult mesh_region(const BoundaryFile& boundary, const Mesh2dOptions& options, const DensityField* density = nullptr);

// The whole stage: reads options.boundary_path (and density_path), meshes, writes output_path.
Mesh2dResult run_mesh2d(const Mesh2dOptions& options);

}  // namespace offsetmesh::mesh2d
