// The region index (pre_process -> mesh2d driver, post_process, the tests): the material regions
// of one geometry, the boundary and mesh file of each, the domain area, the boundary groups and
// the point/disc sources located in their regions. Spec: formats/region_index.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/system_file.hpp"

namespace offsetmesh {

struct RegionIndexEntry {
  int id = 0;                 // K, 1-based, in order, stable for a given geometry
  std::string name;           // optional in the file: "region-K"
  std::string material;       // the system file's material name
  int material_id = 0;        // optional in the file: 0
  std::string boundary;       // "region-K.boundary.json", relative to the index's folder
  std::string mesh;           // "region-K.mesh.json", relative to the index's folder
  double area = 0;
  std::optional<double> max_size;
};

struct LocatedSource {
  std::string name;
  SourceType type = SourceType::point;  // point or disc (area sources are not located)
  Vec2 center;
  double radius = 0;          // disc sources: > 0
  int region = 0;             // region id K holding the centre; 0 when outside the domain
};

struct RegionIndex {
  std::string geometry;       // the geometry file pre_process read (optional: "")
  std::vector<RegionIndexEntry> regions;
  double domain_area = 0;     // sum of the region areas
  std::vector<BoundaryGroup> groups;
  std::vector<LocatedSource> sources;
};

inline constexpr const char* region_index_format = "offsetmesh-region-index";
inline constexpr int region_index_version = 1;

RegionIndex read_region_index_file(const std::string& path);
void write_region_index_file(const std::string& path, const RegionIndex& index);

// A file name of the index resolved against the index's folder.
std::string resolve_region_file(const std::string& index_path, const std::string& name);

}  // namespace offsetmesh
