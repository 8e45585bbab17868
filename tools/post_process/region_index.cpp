#include "tools/post_process/region_index.hpp"

#include "libcommon/error.hpp"

namespace offsetmesh::post_process {

RegionIndex read_region_index(const std::string& path) {
  const offsetmesh::RegionIndex file = read_region_index_file(path);
  if (file.regions.empty())
    throw InputError(path + ": regions: the index lists no regions; pre_process found no closed loop");
  RegionIndex index;
  index.path = path;
  for (const offsetmesh::RegionIndexEntry& r : file.regions)
    index.regions.push_back({r.id, r.name, r.material, r.material_id, resolve_region_file(path, r.boundary),
                             resolve_region_file(path, r.mesh), r.area});
  index.domain_area = file.domain_area;
  index.groups = file.groups;
  for (const LocatedSource& s : file.sources) {
    Json j{{"name", s.name}, {"type", s.type == SourceType::disc ? "disc" : "point"}, {"center", {s.center.x, s.center.y}},
           {"region", s.region}};
    if (s.type == SourceType::disc) j["radius"] = s.radius;
    index.sources.push_back(std::move(j));
  }
  return index;
}

}  // namespace offsetmesh::post_process
