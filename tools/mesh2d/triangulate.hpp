// Constrained Delaunay triangulation of the deployed nodes (CGAL, exact predicates), with every
// boundary, interface and slit segment a constraint; triangles outside the region are removed.
// No Steiner points: the mesh's nodes are exactly the input nodes.
#pragma once

#include <string>
#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d {

// What triangulate_region did with the deployed nodes (all counts are of input nodes).
struct TriangulationStats {
  std::size_t input_nodes = 0;
  std::size_t boundary_nodes = 0;          // loops + slits + fixed nodes, as listed in the boundary file
  std::size_t merged_boundary_nodes = 0;   // boundary nodes at the same coordinates as an earlier one
  std::size_t dropped_outside = 0;         // deployed nodes outside the region (or in a hole)
  std::size_t dropped_on_constraint = 0;   // deployed nodes exactly on a boundary or slit segment
  std::size_t dropped_duplicate = 0;       // deployed nodes at the coordinates of an earlier node
};

// `nodes` starts with the boundary nodes in boundary-file order (loops, slits, fixed nodes), as
// deploy_nodes() returns them; the rest are deployed nodes. Deployed nodes outside the region, on a
// constraint or duplicated are dropped and counted in stats. Throws InputError naming the region
// when boundary segments intersect (CGAL would need a Steiner point) or a fixed node is outside.
RegionMesh triangulate_region(const BoundaryFile& boundary, const std::vector<DeployedNode>& nodes,
                              TriangulationStats* stats = nullptr);

// The CDT of a region's boundary nodes alone (loops, slits, fixed nodes), with every loop and slit
// segment a constraint: the paper's background mesh. nodes are the unique boundary nodes;
// input_to_node maps each boundary node (boundary-file order) to its index in nodes; triangles are
// all finite triangles (CCW), in_region marks those inside the region.
struct BoundaryTriangulation {
  std::vector<Vec2> nodes;
  std::vector<int> input_to_node;
  std::vector<Triangle> triangles;
  std::vector<char> in_region;
};
BoundaryTriangulation triangulate_boundary(const BoundaryFile& boundary);

// Boundary nodes in boundary-file order (loops, slits, fixed nodes): the order both functions use.
std::vector<Vec2> boundary_nodes_in_order(const BoundaryFile& boundary);

// "region 3 (steel)" for messages.
std::string region_label(const BoundaryFile& boundary);

}  // namespace offsetmesh::mesh2d
