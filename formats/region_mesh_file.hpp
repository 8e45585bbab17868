// The region mesh (mesh2d -> post_process): the triangulation of one material region.
// Spec: formats/region_mesh.md.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/encoding.hpp"

namespace offsetmesh {

// Where a node came from: a test checks that mesh2d adds no Steiner points.
enum class NodeOrigin : int { boundary = 0, layer = 1, secondary = 2, fixed = 3 };

struct RegionMesh {
  int region_id = 0;
  std::string region_name;
  MaterialRef material;
  std::vector<Vec2> nodes;
  std::vector<NodeOrigin> origin;      // per node
  std::vector<int> layer;              // per node: offset layer (0 for boundary and fixed nodes)
  std::vector<long> boundary_ids;      // per node: geometry point id, or -1 for deployed nodes
  std::vector<Triangle> triangles;     // counter-clockwise
  std::vector<GroupedEdge> boundary_edges;  // every boundary/interface/slit segment, as mesh edges
  std::vector<BoundaryGroup> groups;
};

RegionMesh read_region_mesh_file(const std::string& path);
// Encoding: text, binary (raw-le blocks) or automatic by size; the default follows
// OFFSETMESH_ENCODING (formats/encoding.hpp). Readers accept either.
void write_region_mesh_file(const std::string& path, const RegionMesh& mesh, Encoding encoding = Encoding::from_environment);

}  // namespace offsetmesh
