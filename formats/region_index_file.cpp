// Region index reader and writer. Layout, required and optional keys: formats/region_index.md.
#include "formats/region_index_file.hpp"

#include <cmath>
#include <filesystem>

#include "formats/json_io.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

const char* source_type_name(SourceType t) {
  return t == SourceType::disc ? "disc" : t == SourceType::point ? "point" : "area";
}

std::string default_name(int id) { return "region-" + std::to_string(id); }

// The checks of formats/region_index.md that the JSON types do not express; `file` is the path
// (reader) or "<path>: not written" (writer).
void validate_region_index(const RegionIndex& x, const std::string& file) {
  for (std::size_t i = 0; i < x.regions.size(); ++i) {
    const RegionIndexEntry& r = x.regions[i];
    const std::string where = item("regions", i);
    if (r.id != int(i) + 1)
      fail(file, where + ".id", "region ids must be 1, 2, ... in order (got " + std::to_string(r.id) + " at position " +
                                    std::to_string(i) + ")");
    if (r.material.empty()) fail(file, where + ".material", "must name a material");
    if (r.boundary.empty()) fail(file, where + ".boundary", "must name the region's boundary file");
    if (r.mesh.empty()) fail(file, where + ".mesh", "must name the region's mesh file");
    if (!(r.area >= 0) || !std::isfinite(r.area)) fail(file, where + ".area", "must be finite and >= 0");
    if (r.max_size && !(*r.max_size > 0 && std::isfinite(*r.max_size)))
      fail(file, where + ".max_size", "must be finite and > 0");
  }
  if (!(x.domain_area >= 0) || !std::isfinite(x.domain_area)) fail(file, "domain_area", "must be finite and >= 0");
  check_groups(file, "groups", x.groups);
  for (std::size_t i = 0; i < x.sources.size(); ++i) {
    const LocatedSource& s = x.sources[i];
    const std::string where = item("sources", i);
    if (s.type == SourceType::area) fail(file, where + ".type", "area sources are not located in the index");
    if (!std::isfinite(s.center.x) || !std::isfinite(s.center.y)) fail(file, where + ".center", "coordinate is not finite");
    if (s.type == SourceType::disc && !(s.radius > 0 && std::isfinite(s.radius)))
      fail(file, where + ".radius", "a disc source needs a finite radius > 0");
    if (s.region < 0 || std::size_t(s.region) > x.regions.size())
      fail(file, where + ".region", "region " + std::to_string(s.region) + " is not 0 (outside) or a listed region id");
  }
}

}  // namespace

RegionIndex read_region_index_file(const std::string& path) {
  const Json doc = read_stage_document(path, "region-index");
  const JsonCursor root(doc, path);
  RegionIndex index;
  index.geometry = root.string_or("geometry", "");
  const JsonCursor regions = root.at("regions");
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const JsonCursor r = regions.at(i);
    RegionIndexEntry e;
    e.id = read_int(r.at("id"));
    e.name = r.string_or("name", default_name(e.id));
    const JsonCursor material = r.at("material");
    if (!material.value().is_string())
      material.fail("expected the material's name as a string (as in the system file), got " +
                    std::string(material.value().type_name()));
    e.material = material.string();
    e.material_id = r.has("material_id") ? read_int(r.at("material_id")) : 0;
    e.boundary = r.at("boundary").string();
    e.mesh = r.at("mesh").string();
    e.area = r.at("area").number();
    if (r.has("max_size")) e.max_size = r.at("max_size").number();
    index.regions.push_back(std::move(e));
  }
  index.domain_area = root.at("domain_area").number();
  if (root.has("groups")) index.groups = read_groups(root.at("groups"));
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
      l.center = read_point(s.at("center"));
      if (l.type == SourceType::disc) l.radius = s.at("radius").number();
      else l.radius = s.number_or("radius", 0.0);
      l.region = read_int(s.at("region"));
      index.sources.push_back(std::move(l));
    }
  }
  validate_region_index(index, path);
  return index;
}

void write_region_index_file(const std::string& path, const RegionIndex& index) {
  validate_region_index(index, path + ": not written");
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
  doc["groups"] = groups_json(index.groups);
  doc["sources"] = Json::array();
  for (const LocatedSource& s : index.sources) {
    Json j{{"name", s.name}, {"type", source_type_name(s.type)}, {"center", {s.center.x, s.center.y}},
           {"region", s.region}};
    if (s.type == SourceType::disc) j["radius"] = s.radius;
    doc["sources"].push_back(j);
  }
  write_file_atomic(path, doc.dump(1, ' ', false, Json::error_handler_t::replace) + "\n");
}

std::string resolve_region_file(const std::string& index_path, const std::string& name) {
  return (std::filesystem::path(index_path).parent_path() / name).lexically_normal().string();
}

}  // namespace offsetmesh
