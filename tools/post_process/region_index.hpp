// The region index as post_process uses it: read by the shared reader of
// formats/region_index_file.hpp (spec formats/region_index.md), with the boundary and mesh file
// names resolved against the index's folder and the sources passed on as JSON.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/region_index_file.hpp"
#include "libcommon/json_file.hpp"

namespace offsetmesh::post_process {

struct RegionIndexEntry {
  int id = 0;
  std::string name;
  std::string material;        // the system file's material name
  int material_id = 0;         // its id there (0: not given)
  std::string boundary_path;   // resolved against the index's folder
  std::string mesh_path;       // resolved against the index's folder
  double area = 0;
};

struct RegionIndex {
  std::string path;
  std::vector<RegionIndexEntry> regions;
  double domain_area = 0;
  std::vector<BoundaryGroup> groups;
  Json sources = Json::array();  // [{"name", "type", "center", "region"(, "radius")}, ...]
};

// The shared reader, plus: an index without regions is rejected (nothing to merge).
RegionIndex read_region_index(const std::string& path);

}  // namespace offsetmesh::post_process
