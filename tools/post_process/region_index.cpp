#include "tools/post_process/region_index.hpp"

#include <filesystem>
#include <set>

namespace offsetmesh::post_process {

RegionIndex read_region_index(const std::string& path) {
  const Json doc = read_json_file(path);
  check_format_header(doc, path, "offsetmesh-region-index", 1);
  const JsonCursor root(doc, path);
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  auto resolve = [&](const std::string& name) { return (folder / name).lexically_normal().string(); };

  RegionIndex index;
  index.path = path;
  const JsonCursor regions = root.at("regions");
  if (regions.size() == 0) regions.fail("the index lists no regions; pre_process found no closed loop");
  std::set<int> seen;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const JsonCursor r = regions.at(i);
    RegionIndexEntry e;
    e.id = static_cast<int>(r.at("id").integer());
    if (e.id < 1) r.at("id").fail("region ids are 1-based; got " + std::to_string(e.id));
    if (!seen.insert(e.id).second) r.at("id").fail("region id " + std::to_string(e.id) + " appears twice");
    e.name = r.string_or("name", "region-" + std::to_string(e.id));
    if (r.has("material")) {
      const Json& m = r.at("material").value();
      if (m.is_string()) e.material = m.get<std::string>();
      else if (m.is_number_integer()) e.material = std::to_string(m.get<long long>());
      else if (m.is_object() && m.contains("name")) e.material = r.at("material").at("name").string();
    }
    e.boundary_path = resolve(r.string_or("boundary", "region-" + std::to_string(e.id) + ".boundary.json"));
    e.mesh_path = resolve(r.string_or("mesh", "region-" + std::to_string(e.id) + ".mesh.json"));
    e.area = r.number_or("area", 0.0);
    index.regions.push_back(std::move(e));
  }
  index.domain_area = root.number_or("domain_area", 0.0);
  if (root.has("groups")) {
    const JsonCursor groups = root.at("groups");
    for (std::size_t i = 0; i < groups.size(); ++i) {
      const JsonCursor g = groups.at(i);
      index.groups.push_back({static_cast<int>(g.at("id").integer()), g.string_or("name", "")});
    }
  }
  if (root.has("sources")) index.sources = root.at("sources").value();
  return index;
}

}  // namespace offsetmesh::post_process
