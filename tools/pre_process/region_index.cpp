#include "tools/pre_process/region_index.hpp"

namespace offsetmesh::pre_process {

void write_region_index(const std::string& path, const RegionIndex& index) { write_region_index_file(path, index); }

RegionIndex read_region_index(const std::string& path) { return read_region_index_file(path); }

}  // namespace offsetmesh::pre_process
