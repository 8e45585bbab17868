// Bandwidth reduction: reverse Cuthill-McKee on the node graph of a triangle mesh (Boost.Graph's numbering).
#pragma once

#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::post_process {

// Bandwidth of the P1 stiffness matrix: max |i - j| over the edges of the triangles (0 when empty).
long mesh_bandwidth(const std::vector<Triangle>& triangles);

// The reverse Cuthill-McKee ordering of the node graph of `triangles` on `node_count` nodes:
// returns new_index[old] (a permutation of 0..node_count-1). Each connected component starts at a
// pseudo-peripheral node, as Boost.Graph's cuthill_mckee_ordering numbers them, node for node.
std::vector<int> rcm_ordering(std::size_t node_count, const std::vector<Triangle>& triangles);

// Renumbers the grid's nodes: node i becomes new_index[i]; triangles and boundary edges follow.
// Triangles are then sorted by their smallest new node index (stable), so the element order follows
// the node order too; per-triangle material and region follow their triangles.
void renumber_nodes(Grid& grid, const std::vector<int>& new_index);

// Applies RCM to the grid and records bandwidth_before / bandwidth_after.
void reduce_bandwidth(Grid& grid);

}  // namespace offsetmesh::post_process
