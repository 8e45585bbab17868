#include "tools/post_process/triangle_export.hpp"

#include <ostream>

#include "libcommon/atomic_file.hpp"
#include "tools/post_process/text_writer.hpp"

namespace offsetmesh::post_process {

void write_triangle_files(const std::string& base, const Grid& grid) { write_triangle_files(base, grid, NodeLines(grid)); }

void write_triangle_files(const std::string& base, const Grid& grid, const NodeLines& node_lines) {
  std::vector<int> marker(grid.nodes.size(), 0);
  for (const auto& e : grid.boundary_edges) {
    if (marker[e.a] == 0) marker[e.a] = e.group;
    if (marker[e.b] == 0) marker[e.b] = e.group;
  }
  write_file_atomic(base + ".node", [&](std::ostream& stream) {
    TextWriter out(stream);
    out << grid.nodes.size() << " 2 0 1\n";
    node_lines.for_each_coordinate_pair(
        [&](std::size_t i, std::string_view xy) { out << i + 1 << ' ' << xy << ' ' << marker[i] << "\n"; });
  });
  write_file_atomic(base + ".ele", [&](std::ostream& stream) {
    TextWriter out(stream);
    out << grid.triangles.size() << " 3 1\n";
    for (std::size_t t = 0; t < grid.triangles.size(); ++t) {
      const auto& tri = grid.triangles[t];
      out << t + 1 << ' ' << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << ' '
          << (t < grid.triangle_material.size() ? grid.triangle_material[t] : 0) << "\n";
    }
  });
  write_file_atomic(base + ".poly", [&](std::ostream& stream) {
    TextWriter out(stream);
    out << "0 2 0 1\n" << grid.boundary_edges.size() << " 1\n";
    for (std::size_t i = 0; i < grid.boundary_edges.size(); ++i) {
      const auto& e = grid.boundary_edges[i];
      out << i + 1 << ' ' << e.a + 1 << ' ' << e.b + 1 << ' ' << e.group << "\n";
    }
    out << "0\n";
  });
}

}  // namespace offsetmesh::post_process
