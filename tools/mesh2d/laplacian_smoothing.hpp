// Optional Laplacian smoothing (section 2.9), off by default: each deployed node moves toward the
// centroid of its mesh neighbours. Boundary and fixed nodes never move.
#pragma once

#include <vector>

#include "formats/common_types.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d {

struct SmoothingOptions {
  int iterations = 3;          // sweeps over all deployed nodes
  double relaxation = 1.0;     // 1: move all the way to the centroid; < 1 damps the move
};

// Smooths `nodes` (positions) over the triangles `triangles` (indices into nodes, CCW). A move that
// would invert one of the node's triangles is not made, so a valid mesh stays valid. Gauss-Seidel
// sweeps in node order (deterministic, as the node order is).
void smooth_deployed_nodes(std::vector<DeployedNode>& nodes, const std::vector<Triangle>& triangles,
                           const SmoothingOptions& options = {});

}  // namespace offsetmesh::mesh2d
