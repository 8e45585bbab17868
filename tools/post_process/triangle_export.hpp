// Triangle export (Shewchuk's .node/.ele/.poly), written next to mesh.msh as mesh.node, mesh.ele,
// mesh.poly; all indices 1-based.
//   mesh.node: "N 2 0 1", then "i x y marker" (marker: the group of a boundary edge at the node, 0
//              inside);
//   mesh.ele:  "T 3 1", then "i a b c material" (the regional attribute is the material id);
//   mesh.poly: "0 2 0 1" (vertices in mesh.node), "E 1", then "i a b group" (boundary marker =
//              boundary group id, external and interface edges), then "0" holes (the mesh is given).
// `triangle -rpq mesh` refines it keeping the materials and the markers.
#pragma once

#include <string>

#include "formats/grid_file.hpp"

namespace offsetmesh::post_process {

// Writes BASE.node, BASE.ele and BASE.poly (each atomically).
void write_triangle_files(const std::string& base, const Grid& grid);

class NodeLines;
// The same, with the node coordinates already formatted (post_process shares them between exports).
void write_triangle_files(const std::string& base, const Grid& grid, const NodeLines& node_lines);

}  // namespace offsetmesh::post_process
