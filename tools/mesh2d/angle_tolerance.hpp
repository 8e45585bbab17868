// Angle tolerance checking (section 2.5): sharp corners of the new layer.
#pragma once

#include <vector>

#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d {

// Interior angle at b of the path a -> b -> c, measured on the unmeshed (right-hand) side, in
// degrees in [0, 360): 90 at a corner of a clockwise square, 270 at a corner of a square hole.
double interior_angle_deg(Vec2 a, Vec2 b, Vec2 c);

// A vertex with interior angle < options.secondary_angle_deg leaves the loop and is appended to
// `secondary` (it becomes a node but is not offset again); below options.snap_angle_deg its two
// neighbours are also snapped into their midpoint. Repeats on the neighbours of every change, so
// the loop has no such vertex left (unless it is down to 3 points, left to termination, 2.7).
// Returns the number of vertices removed.
std::size_t apply_angle_tolerance(RowLoop& loop, const DeploymentOptions& options, std::vector<Vec2>& secondary);

}  // namespace offsetmesh::mesh2d
