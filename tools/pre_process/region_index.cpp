#include "tools/pre_process/region_index.hpp"

#include <iomanip>

#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"

namespace offsetmesh::pre_process {

namespace {
const char* source_type_name(SourceType t) {
  return t == SourceType::disc ? "disc" : t == SourceType::point ? "point" : "area";
}
}  // namespace

void write_region_index(const std::string& path, const RegionIndex& index) {
  Json doc;
  doc["format"] = region_index_format;
  doc["version"] = region_index_version;
  doc["geometry"] = index.geometry;
  doc["regions"] = Json::array();
  for (const RegionIndexEntry& r : index.regions) {
    Json j{{"id", r.id},     {"name", r.name},         {"material", r.material}, {"material_id", r.material_id},
           {"boundary", r.boundary}, {"mesh", r.mesh}, {"area", r.area}};
    if (r.max_size) j["max_size"] = *r.max_size;
    doc["regions"].push_back(j);
  }
  doc["domain_area"] = index.domain_area;
  doc["groups"] = Json::array();
  for (const BoundaryGroup& g : index.groups) doc["groups"].push_back({{"id", g.id}, {"name", g.name}});
  doc["sources"] = Json::array();
  for (const LocatedSource& s : index.sources) {
    Json j{{"name", s.name}, {"type", source_type_name(s.type)}, {"center", {s.center.x, s.center.y}},
           {"region", s.region}};
    if (s.type == SourceType::disc) j["radius"] = s.radius;
    doc["sources"].push_back(j);
  }
  write_file_atomic(path, [&](std::ostream& out) { out << std::setprecision(17) << doc.dump(1) << "\n"; });
}

RegionIndex read_region_index(const std::string& path) {
  const Json doc = read_json_file(path);
  check_format_header(doc, path, region_index_format, region_index_version);
  const JsonCursor root(doc, path);
  RegionIndex index;
  index.geometry = root.string_or("geometry", "");
  const JsonCursor regions = root.at("regions");
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const JsonCursor r = regions.at(i);
    RegionIndexEntry e;
    e.id = static_cast<int>(r.at("id").integer());
    e.name = r.at("name").string();
    e.material = r.at("material").string();
    e.material_id = r.has("material_id") ? static_cast<int>(r.at("material_id").integer()) : 0;
    e.boundary = r.at("boundary").string();
    e.mesh = r.at("mesh").string();
    e.area = r.at("area").number();
    if (r.has("max_size")) e.max_size = r.at("max_size").number();
    if (e.id != static_cast<int>(i) + 1) r.at("id").fail("region ids must be 1, 2, ... in order");
    index.regions.push_back(e);
  }
  index.domain_area = root.at("domain_area").number();
  if (root.has("groups")) {
    const JsonCursor groups = root.at("groups");
    for (std::size_t i = 0; i < groups.size(); ++i)
      index.groups.push_back({static_cast<int>(groups.at(i).at("id").integer()), groups.at(i).at("name").string()});
  }
  if (root.has("sources")) {
    const JsonCursor sources = root.at("sources");
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const JsonCursor s = sources.at(i);
      LocatedSource l;
      l.name = s.string_or("name", "");
      const std::string type = s.at("type").string();
      if (type == "disc") l.type = SourceType::disc;
      else if (type == "point") l.type = SourceType::point;
      else s.at("type").fail("expected \"disc\" or \"point\", got \"" + type + "\"");
      const JsonCursor c = s.at("center");
      if (c.size() != 2) c.fail("expected [x, y]");
      l.center = {c.at(std::size_t{0}).number(), c.at(std::size_t{1}).number()};
      l.radius = s.number_or("radius", 0.0);
      l.region = static_cast<int>(s.at("region").integer());
      index.sources.push_back(l);
    }
  }
  return index;
}

}  // namespace offsetmesh::pre_process
