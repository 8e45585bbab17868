// medit 2D mesh export (.mesh, read by FreeFem++'s readmesh): MeshVersionFormatted 2, Dimension 2,
// Vertices (x y 0), Triangles (1-based nodes, label = material id), Edges (label = boundary group
// id), End. FreeFem++ uses the triangle label as the region number and the edge label as the
// boundary label, so a FreeFem script can name boundaries by the groups of the system file.
#pragma once

#include <iosfwd>
#include <string>

#include "formats/grid_file.hpp"

namespace offsetmesh::post_process {

class NodeLines;

void write_medit(std::ostream& out, const Grid& grid);
void write_medit_file(const std::string& path, const Grid& grid);  // atomic
// The same, with the node lines already formatted (post_process shares them between exports).
void write_medit(std::ostream& out, const Grid& grid, const NodeLines& node_lines);
void write_medit_file(const std::string& path, const Grid& grid, const NodeLines& node_lines);

}  // namespace offsetmesh::post_process
