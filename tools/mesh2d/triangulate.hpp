// Constrained Delaunay triangulation of the deployed nodes (CGAL, exact predicates), with every
// boundary, interface and slit segment a constraint; triangles outside the region are removed.
// No Steiner points: the mesh's nodes are exactly the input nodes.
#pragma once

#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d {

RegionMesh triangulate_region(const BoundaryFile& boundary, const std::vector<DeployedNode>& nodes);

}  // namespace offsetmesh::mesh2d
