// The topology a mesh file's writer promises and its reader checks (formats/grid.md,
// formats/region_mesh.md), in O(#triangles): every triangle counter-clockwise, no triangle given
// twice, every edge on at most two triangles and, when on two, run in opposite directions (a
// conforming, consistently oriented triangulation); every listed boundary edge an edge of a
// triangle, and every border edge (on one triangle only) listed.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"

namespace offsetmesh::format_io {

struct TopologyRules {
  bool edges_listed_once = false;  // each mesh edge at most once in boundary_edges (the grid's "one entry per mesh edge")
};

// Throws InputError "<file>: triangles[i]: ..." or "<file>: boundary_edges[i]: ..." naming the
// entity, its nodes and coordinates. Indices must already be in range (check_triangles, check_edges).
void check_mesh_topology(const std::string& file, const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                         const std::vector<GroupedEdge>& boundary_edges, TopologyRules rules = {});

}  // namespace offsetmesh::format_io
