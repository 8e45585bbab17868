// Distance tolerance checking (section 2.4): the tangential spacing along a new layer.
#pragma once

#include <vector>

#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/node_deployment.hpp"
#include "tools/mesh2d/size_field.hpp"

namespace offsetmesh::mesh2d {

// Snaps adjacent points closer than row_snap_fraction(options) * h into their midpoint (repeatedly, so
// a cluster collapses to one point), h the local size at the pair's midpoint. Closed loop.
void snap_close_points(RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options);

// Same on an open chain of points (collapsed centre lines, 2.6.1).
void snap_close_points(std::vector<Vec2>& chain, const BlendedSize& size, int layer, const DeploymentOptions& options);

// Inserts midpoints into every gap wider than options.insert_fraction * h, recursively, until all
// gaps are at most that wide (h re-evaluated at each new midpoint). Closed loop.
void insert_midpoints(RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options);

// Snap, then insert: the whole of 2.4.
void apply_distance_tolerance(RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options);

}  // namespace offsetmesh::mesh2d
