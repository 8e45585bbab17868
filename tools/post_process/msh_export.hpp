// Gmsh MSH 4.1 ASCII export of a grid: one 2D physical group (and one surface entity) per material,
// named after it; one 1D physical group (and one curve entity) per boundary group, named after it
// ("interface" for group 0). Nodes are all classified on the first surface entity; elements are
// the boundary edges (type 1, 2-node line) followed by the triangles (type 2). Node tag = grid
// node index + 1; `gmsh mesh.msh -0` reloads it with the same counts.
#pragma once

#include <iosfwd>
#include <string>

#include "formats/grid_file.hpp"

namespace offsetmesh::post_process {

class NodeLines;

void write_msh(std::ostream& out, const Grid& grid);
void write_msh_file(const std::string& path, const Grid& grid);  // atomic
// The same, with the node lines already formatted (post_process shares them between exports).
void write_msh(std::ostream& out, const Grid& grid, const NodeLines& node_lines);
void write_msh_file(const std::string& path, const Grid& grid, const NodeLines& node_lines);

// The name a boundary group gets in exported files: its name, or "interface" (0),
// "internal" (-1), "group-K".
std::string boundary_group_label(const Grid& grid, int group_id);

}  // namespace offsetmesh::post_process
