// The one VTK XML UnstructuredGrid (.vtu) writer, shared by post_process (mesh.vtu) and fem2d
// (solution.vtu): the grid's triangles (VTK type 5) with CellData "material" (and "region") as
// Int32, plus the caller's Float64 point and cell arrays. Two encodings, chosen like the stage
// files' (formats/encoding.hpp): ASCII, or raw binary appended data (<AppendedData
// encoding="raw">, UInt64 block headers) for large meshes, which ParaView, VTK and meshio read.
// Doubles are written exactly (shortest round-trip text in ASCII, the bits in binary), and the
// same input gives the same bytes on every run.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "formats/encoding.hpp"
#include "formats/grid_file.hpp"

namespace offsetmesh {

// A Float64 data array: `values` holds components per entry, entry-major
// (#nodes x components for point data, #triangles x components for cell data).
struct VtuArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

struct VtuContent {
  std::vector<VtuArray> point_data;
  std::vector<VtuArray> cell_data;
  bool region_array = true;     // CellData "region" beside "material"
  std::string point_scalars;    // PointData Scalars="..." (ParaView's default colouring), if any
  std::string point_vectors;    // PointData Vectors="...", if any
};

// Throws InputError when an array's size does not match the grid (naming the array).
void write_vtu(std::ostream& out, const Grid& grid, const VtuContent& content,
               Encoding encoding = Encoding::from_environment);
void write_vtu_file(const std::string& path, const Grid& grid, const VtuContent& content,
                    Encoding encoding = Encoding::from_environment);  // atomic

}  // namespace offsetmesh
