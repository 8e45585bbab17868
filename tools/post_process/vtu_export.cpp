#include "tools/post_process/vtu_export.hpp"

namespace offsetmesh::post_process {

void write_vtu(std::ostream& out, const Grid& grid, const std::vector<VtuArray>& point_data,
               const std::vector<VtuArray>& cell_data, Encoding encoding) {
  VtuContent content;
  content.point_data = point_data;
  content.cell_data = cell_data;
  offsetmesh::write_vtu(out, grid, content, encoding);
}

void write_vtu_file(const std::string& path, const Grid& grid, const std::vector<VtuArray>& point_data,
                    const std::vector<VtuArray>& cell_data, Encoding encoding) {
  VtuContent content;
  content.point_data = point_data;
  content.cell_data = cell_data;
  offsetmesh::write_vtu_file(path, grid, content, encoding);
}

}  // namespace offsetmesh::post_process
