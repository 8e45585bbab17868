#include "tools/post_process/medit_export.hpp"

#include <ostream>

#include "tools/post_process/text_writer.hpp"

#include "libcommon/atomic_file.hpp"

namespace offsetmesh::post_process {

void write_medit(std::ostream& stream, const Grid& grid) { write_medit(stream, grid, NodeLines(grid)); }

void write_medit(std::ostream& stream, const Grid& grid, const NodeLines& node_lines) {
  TextWriter out(stream);
  out << "MeshVersionFormatted 2\n\nDimension 2\n\n";
  out << "Vertices\n" << grid.nodes.size() << "\n";
  out << node_lines.text();
  out << "\nTriangles\n" << grid.triangles.size() << "\n";
  for (std::size_t t = 0; t < grid.triangles.size(); ++t) {
    const auto& tri = grid.triangles[t];
    out << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << ' '
        << (t < grid.triangle_material.size() ? grid.triangle_material[t] : 0) << "\n";
  }
  out << "\nEdges\n" << grid.boundary_edges.size() << "\n";
  for (const auto& e : grid.boundary_edges) out << e.a + 1 << ' ' << e.b + 1 << ' ' << e.group << "\n";
  out << "\nEnd\n";
}

void write_medit_file(const std::string& path, const Grid& grid) {
  write_file_atomic(path, [&](std::ostream& out) { write_medit(out, grid); });
}

void write_medit_file(const std::string& path, const Grid& grid, const NodeLines& node_lines) {
  write_file_atomic(path, [&](std::ostream& out) { write_medit(out, grid, node_lines); });
}

}  // namespace offsetmesh::post_process
