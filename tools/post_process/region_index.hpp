// The region index (pre_process -> post_process, the driver, the tests): the list of material
// regions of one geometry, with their boundary and mesh file names, areas, groups and sources.
//
//   {"format":"offsetmesh-region-index","version":1,
//    "regions":[{"id":K,"name":..,"material":..,"boundary":"region-K.boundary.json",
//                "mesh":"region-K.mesh.json","area":..}],
//    "domain_area":..,"groups":[{"id":..,"name":..}],"sources":[...]}
//
// File names inside are relative to the index file; the reader resolves them.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "libcommon/json_file.hpp"

namespace offsetmesh::post_process {

struct RegionIndexEntry {
  int id = 0;
  std::string name;
  std::string material;        // material name (or its id as text when the index gives a number)
  std::string boundary_path;   // resolved against the index's folder
  std::string mesh_path;       // resolved against the index's folder
  double area = 0;
};

struct RegionIndex {
  std::string path;
  std::vector<RegionIndexEntry> regions;
  double domain_area = 0;
  std::vector<BoundaryGroup> groups;
  Json sources = Json::array();  // passed through as written by pre_process
};

RegionIndex read_region_index(const std::string& path);

}  // namespace offsetmesh::post_process
