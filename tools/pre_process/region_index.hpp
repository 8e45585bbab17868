// The region index (pre_process -> mesh2d driver, post_process): the list of material regions of
// one geometry, the boundary and mesh file of each, the domain area, the boundary groups, and the
// point/disc sources located in their regions. Spec: tools/pre_process/README.md, "index.json".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/system_file.hpp"

namespace offsetmesh::pre_process {

struct RegionIndexEntry {
  int id = 0;                 // K, 1-based, stable for a given geometry
  std::string name;
  std::string material;
  int material_id = 0;
  std::string boundary;       // "region-K.boundary.json", relative to the index's folder
  std::string mesh;           // "region-K.mesh.json", relative to the index's folder
  double area = 0;
  std::optional<double> max_size;
};

struct LocatedSource {
  std::string name;
  SourceType type = SourceType::point;
  Vec2 center;
  double radius = 0;
  int region = 0;             // region id K holding the centre; 0 when outside the domain
};

struct RegionIndex {
  std::string geometry;       // the geometry file pre_process read
  std::vector<RegionIndexEntry> regions;
  double domain_area = 0;     // sum of the region areas
  std::vector<BoundaryGroup> groups;
  std::vector<LocatedSource> sources;
};

inline constexpr const char* region_index_format = "offsetmesh-region-index";
inline constexpr int region_index_version = 1;

void write_region_index(const std::string& path, const RegionIndex& index);
RegionIndex read_region_index(const std::string& path);

}  // namespace offsetmesh::pre_process
