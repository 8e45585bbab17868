// VTK XML UnstructuredGrid (.vtu) export of a grid for ParaView: the triangles (VTK type 5) with
// CellData "material" and "region" (Int32), plus any point or cell arrays the caller adds. A thin
// front of the shared writer formats/vtu_writer.hpp (ASCII for small meshes, appended raw binary
// for large ones, by Encoding / OFFSETMESH_ENCODING).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "formats/grid_file.hpp"
#include "formats/vtu_writer.hpp"

namespace offsetmesh::post_process {

using VtuArray = offsetmesh::VtuArray;

// Throws InputError when an array's size does not match the grid (naming the array).
void write_vtu(std::ostream& out, const Grid& grid, const std::vector<VtuArray>& point_data = {},
               const std::vector<VtuArray>& cell_data = {}, Encoding encoding = Encoding::from_environment);
void write_vtu_file(const std::string& path, const Grid& grid, const std::vector<VtuArray>& point_data = {},
                    const std::vector<VtuArray>& cell_data = {},
                    Encoding encoding = Encoding::from_environment);  // atomic

}  // namespace offsetmesh::post_process
