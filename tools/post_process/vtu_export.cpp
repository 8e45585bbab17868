#include "tools/post_process/vtu_export.hpp"

#include <ostream>

#include "tools/post_process/text_writer.hpp"

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"

namespace offsetmesh::post_process {
namespace {

constexpr int vtk_triangle = 5;

// XML attribute values: the few characters that would end or break the attribute.
std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void check_array(const VtuArray& a, std::size_t entries, const char* kind) {
  if (a.components < 1 || a.values.size() != entries * std::size_t(a.components))
    throw InputError(std::string("vtu export: ") + kind + " array \"" + a.name + "\" has " + std::to_string(a.values.size()) +
                     " values; expected " + std::to_string(entries) + " x " + std::to_string(a.components));
}

void write_float_arrays(TextWriter& out, const std::vector<VtuArray>& arrays) {
  for (const auto& a : arrays) {
    out << "        <DataArray type=\"Float64\" Name=\"" << xml_escaped(a.name) << "\" NumberOfComponents=\""
        << a.components << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < a.values.size(); ++i)
      out << (i % std::size_t(a.components) == 0 ? "          " : " ") << a.values[i]
          << ((i + 1) % std::size_t(a.components) == 0 ? "\n" : "");
    out << "        </DataArray>\n";
  }
}

}  // namespace

void write_vtu(std::ostream& stream, const Grid& grid, const std::vector<VtuArray>& point_data,
               const std::vector<VtuArray>& cell_data) {
  const std::size_t n = grid.nodes.size(), t = grid.triangles.size();
  for (const auto& a : point_data) check_array(a, n, "point");
  for (const auto& a : cell_data) check_array(a, t, "cell");
  auto per_triangle = [&](const std::vector<int>& v, std::size_t k) { return k < v.size() ? v[k] : 0; };
  TextWriter out(stream);
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << t << "\">\n";
  out << "      <PointData>\n";
  write_float_arrays(out, point_data);
  out << "      </PointData>\n";
  out << "      <CellData Scalars=\"material\">\n";
  out << "        <DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < t; ++k) out << (k % 16 == 0 ? "          " : " ") << per_triangle(grid.triangle_material, k) << (k % 16 == 15 || k + 1 == t ? "\n" : "");
  out << "        </DataArray>\n";
  out << "        <DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < t; ++k) out << (k % 16 == 0 ? "          " : " ") << per_triangle(grid.triangle_region, k) << (k % 16 == 15 || k + 1 == t ? "\n" : "");
  out << "        </DataArray>\n";
  write_float_arrays(out, cell_data);
  out << "      </CellData>\n";
  out << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : grid.nodes) out << "          " << p.x << ' ' << p.y << " 0\n";
  out << "        </DataArray>\n      </Points>\n";
  out << "      <Cells>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& tri : grid.triangles) out << "          " << tri[0] << ' ' << tri[1] << ' ' << tri[2] << "\n";
  out << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < t; ++k) out << (k % 16 == 0 ? "          " : " ") << 3 * (k + 1) << (k % 16 == 15 || k + 1 == t ? "\n" : "");
  out << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < t; ++k) out << (k % 16 == 0 ? "          " : " ") << vtk_triangle << (k % 16 == 15 || k + 1 == t ? "\n" : "");
  out << "        </DataArray>\n      </Cells>\n";
  out << "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

void write_vtu_file(const std::string& path, const Grid& grid, const std::vector<VtuArray>& point_data,
                    const std::vector<VtuArray>& cell_data) {
  write_file_atomic(path, [&](std::ostream& out) { write_vtu(out, grid, point_data, cell_data); });
}

}  // namespace offsetmesh::post_process
