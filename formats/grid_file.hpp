// The grid file (post_process -> fem2d, assess): the whole merged, renumbered mesh with materials,
// boundary groups and sources attached. Spec: formats/grid.md.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/encoding.hpp"

namespace offsetmesh {

struct Grid {
  std::vector<Vec2> nodes;
  std::vector<Triangle> triangles;        // counter-clockwise
  std::vector<int> triangle_material;     // per triangle: material id (index into materials by id)
  std::vector<int> triangle_region;       // per triangle: region id
  std::vector<MaterialRef> materials;
  std::vector<MaterialRef> regions;       // region ids and names
  std::vector<BoundaryGroup> groups;
  std::vector<GroupedEdge> boundary_edges;  // external boundary and interface edges, by group
  long bandwidth_before = 0;              // before reverse Cuthill-McKee
  long bandwidth_after = 0;
};

Grid read_grid_file(const std::string& path);
// Encoding: text, binary (raw-le blocks) or automatic by size; the default follows
// OFFSETMESH_ENCODING (formats/encoding.hpp). Readers accept either.
void write_grid_file(const std::string& path, const Grid& grid, Encoding encoding = Encoding::from_environment);

}  // namespace offsetmesh
