// mesh2d --metric anisotropic: one region meshed in the metric. The metric comes from the density
// file (its tensor form; a scalar density as M = I / h^2), else from --size-expr or the geometric
// field as I / h^2, spacing capped by the boundary file's max_size. Guard: the metric's node
// estimate (half of estimate_metric_triangle_count) against --max-nodes. Then the metric node
// deployment (metric_deployment.hpp), the CDT of the nodes (triangulate_region, no isotropic
// quality pass) and the metric flips and smoothing (metric_improvement.hpp); the result carries
// the quality in the metric. The isotropic quality pass, --smooth and the fill between fixed nodes
// are not applied.
#pragma once

#include "tools/mesh2d/mesh2d_run.hpp"

namespace offsetmesh::mesh2d {

Mesh2dResult mesh_region_in_metric(const BoundaryFile& boundary, const Mesh2dOptions& options, const DensityField* density);

}  // namespace offsetmesh::mesh2d
