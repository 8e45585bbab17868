// VTK XML UnstructuredGrid (.vtu, ASCII) export of a grid for ParaView: the triangles (VTK type 5)
// with CellData "material" and "region" (Int32), plus any point or cell arrays the caller adds
// (fem2d adds the temperature as point data and the gradient as cell data).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::post_process {

// A Float64 data array: `values` holds components per entry, entry-major
// (#nodes x components for point data, #triangles x components for cell data).
struct VtuArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// Throws InputError when an array's size does not match the grid (naming the array).
void write_vtu(std::ostream& out, const Grid& grid, const std::vector<VtuArray>& point_data = {},
               const std::vector<VtuArray>& cell_data = {});
void write_vtu_file(const std::string& path, const Grid& grid, const std::vector<VtuArray>& point_data = {},
                    const std::vector<VtuArray>& cell_data = {});  // atomic

}  // namespace offsetmesh::post_process
