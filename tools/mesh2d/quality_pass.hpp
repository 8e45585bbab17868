// The quality pass after the region CDT (QualityOptions in triangulate.hpp, --quality improve):
// interior off-centres, removal of interior nodes pressed against a segment, star smoothing with
// Delaunay flips, and the mean smoothing (ODT / equilateral-apex moves guarded by the star's smallest
// angle, for the mean radius ratio). Boundary, interface and fixed nodes never move and no segment
// is split.
#pragma once

#include <cstddef>
#include <vector>

#include "tools/mesh2d/node_deployment.hpp"
#include "tools/mesh2d/region_cdt.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {

// Improves the region faces of `cdt` in place. Vertices with input below first_movable are boundary
// and fixed nodes; nodes[i] gives input i's layer. Inserted vertices get inputs next_input,
// next_input + 1, ...; their layers are returned in that order. mesh_nodes bounds the insertions
// (options.max_inserted_fraction per node). Counts go to stats.
std::vector<int> run_quality_pass(region_cdt::Cdt& cdt, int first_movable, const std::vector<DeployedNode>& nodes,
                                  const QualityOptions& options, TriangulationStats& stats, int next_input,
                                  std::size_t mesh_nodes);

}  // namespace offsetmesh::mesh2d
