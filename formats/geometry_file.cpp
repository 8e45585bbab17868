// Geometry file reader and writer. Layout and constraints: formats/geometry.md.
#include "formats/geometry_file.hpp"

#include <optional>
#include <set>

#include "formats/json_io.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/coordinate_range.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

void validate_geometry(const GeometryFile& g, const std::string& file) {
  const std::size_t n = g.points.size();
  if (!(g.h0 > 0) || !std::isfinite(g.h0)) fail(file, "h0", "base spacing " + double_text(g.h0) + " must be finite and > 0");
  if (g.boundary_resolution <= 0)
    fail(file, "boundary_resolution", "must be a positive integer, got " + std::to_string(g.boundary_resolution));
  if (g.physics_resolution < 0)
    fail(file, "physics_resolution", "must be >= 0 (0: no physics), got " + std::to_string(g.physics_resolution));
  check_finite(file, "points", g.points);
  auto point_name = [&](std::size_t i) {
    std::string name = item("points", i);
    for (std::size_t k = 0; k < g.segments.size(); ++k)
      if (std::size_t(g.segments[k].a) == i || std::size_t(g.segments[k].b) == i) {
        name += " (" + item("segments", k);
        const int e = g.segments[k].entity;
        if (e >= 0 && std::size_t(e) < g.entities.size()) name += ", " + g.entities[std::size_t(e)];
        return name + ")";
      }
    return name;
  };
  std::optional<BoundingBox> domain;
  if (!g.points.empty()) domain = bounding_box(g.points);
  check_coordinate_range(file, g.points, domain, point_name);
  check_length(file, "spacing", g.spacing.size(), n, "one boundary spacing per point");
  for (std::size_t i = 0; i < n; ++i)
    if (!(g.spacing[i] > 0) || !std::isfinite(g.spacing[i]))
      fail(file, item("spacing", i), "spacing " + double_text(g.spacing[i]) + " must be finite and > 0");
  const std::set<int> group_ids = check_groups(file, "groups", g.groups);
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    const GeometrySegment& s = g.segments[i];
    for (int v : {s.a, s.b})
      if (v < 0 || std::size_t(v) >= n)
        fail(file, item("segments", i), "point index " + std::to_string(v) + " out of range (" + std::to_string(n) + " points)");
    if (s.a == s.b) fail(file, item("segments", i), "joins point " + std::to_string(s.a) + " to itself");
    check_group_ref(file, item("segments", i), s.group, group_ids);
    if (s.entity < 0 || (!g.entities.empty() && std::size_t(s.entity) >= g.entities.size()))
      fail(file, item("segments", i), "entity index " + std::to_string(s.entity) + " out of range (" +
                                          std::to_string(g.entities.size()) + " entities)");
  }
  check_unique_ids(file, "materials", g.materials);
  std::set<std::string> material_names;
  for (std::size_t i = 0; i < g.materials.size(); ++i) {
    if (g.materials[i].name.empty()) fail(file, item("materials", i), "a material needs a name");
    if (!material_names.insert(g.materials[i].name).second)
      fail(file, item("materials", i), "material name '" + g.materials[i].name + "' appears twice");
  }
  auto check_listed = [&](const std::string& where, const std::string& name) {
    if (!g.materials.empty() && !material_names.count(name))
      fail(file, where, "material '" + name + "' is not listed in \"materials\"");
  };
  check_listed("default_material", g.default_material);
  for (std::size_t r = 0; r < g.regions.size(); ++r) {
    const RegionDef& def = g.regions[r];
    const std::string where = item("regions", r);
    if (def.material.empty()) fail(file, where + ".material", "a region needs a material name");
    check_listed(where + ".material", def.material);
    if (!def.seed && !def.loop_entity) fail(file, where, "a region needs a \"seed\" point or a \"loop_entity\"");
    if (def.seed && (!std::isfinite(def.seed->x) || !std::isfinite(def.seed->y)))
      fail(file, where + ".seed", "coordinate is not finite");
    if (def.loop_entity && (*def.loop_entity < 0 || std::size_t(*def.loop_entity) >= g.entities.size()))
      fail(file, where + ".loop_entity", "entity index " + std::to_string(*def.loop_entity) + " out of range (" +
                                             std::to_string(g.entities.size()) + " entities)");
    if (def.max_size && (!(*def.max_size > 0) || !std::isfinite(*def.max_size)))
      fail(file, where + ".max_size", "size cap " + double_text(*def.max_size) + " must be finite and > 0");
  }
  check_finite(file, "holes", g.holes);
  for (std::size_t i = 0; i < g.fixed_points.size(); ++i)
    if (g.fixed_points[i] < 0 || std::size_t(g.fixed_points[i]) >= n)
      fail(file, item("fixed_points", i), "point index " + std::to_string(g.fixed_points[i]) + " out of range (" +
                                              std::to_string(n) + " points)");
}

}  // namespace

GeometryFile read_geometry_file(const std::string& path) {
  return read_stage_file(path, "geometry", [&](const JsonCursor& root) {
    GeometryFile g;
    g.source = root.string_or("source", "");
    g.units = root.string_or("units", "1");
    if (root.has("boundary_resolution")) g.boundary_resolution = read_int(root.at("boundary_resolution"));
    if (root.has("physics_resolution")) g.physics_resolution = read_int(root.at("physics_resolution"));
    g.h0 = root.at("h0").number();
    g.points = read_points(root.at("points"));
    g.spacing = read_doubles(root.at("spacing"));
    {
      const JsonCursor segs = root.at("segments");
      if (const auto b = bulk_shape(segs.value())) {
        // Rows [a, b, group] or [a, b, group, entity], decoded from the lean document's block.
        if (b->count > 0 && (!b->all_integers || (b->width != 3 && b->width != 4))) throw NeedPlainDocument{};
        const std::size_t w = b->count > 0 ? b->width : 3;
        g.segments.resize(b->count / w);
        auto int_at = [&](std::size_t i) {
          const double v = b->value(i);
          if (!(v >= -2147483648.0 && v <= 2147483647.0)) throw NeedPlainDocument{};
          return int(v);
        };
        for (std::size_t i = 0; i < g.segments.size(); ++i)
          g.segments[i] = {int_at(w * i), int_at(w * i + 1), int_at(w * i + 2), w == 4 ? int_at(w * i + 3) : 0};
      } else {
        g.segments.resize(segs.size());
        for (std::size_t i = 0; i < g.segments.size(); ++i) {
          const JsonCursor s = segs.at(i);
          const std::size_t len = s.size();
          if (len != 3 && len != 4) s.fail("expected a segment [a, b, group, entity], got an array of " + std::to_string(len));
          g.segments[i].a = read_int(s.at(0));
          g.segments[i].b = read_int(s.at(1));
          g.segments[i].group = read_int(s.at(2));
          g.segments[i].entity = len == 4 ? read_int(s.at(3)) : 0;
        }
      }
    }
    if (root.has("entities")) {
      const JsonCursor e = root.at("entities");
      g.entities.resize(e.size());
      for (std::size_t i = 0; i < g.entities.size(); ++i) g.entities[i] = e.at(i).string();
    }
    if (root.has("groups")) g.groups = read_groups(root.at("groups"));
    if (root.has("regions")) {
      const JsonCursor regions = root.at("regions");
      g.regions.resize(regions.size());
      for (std::size_t r = 0; r < g.regions.size(); ++r) {
        const JsonCursor c = regions.at(r);
        RegionDef& def = g.regions[r];
        def.name = c.string_or("name", "");
        def.material = c.at("material").string();
        if (c.has("seed")) def.seed = read_point(c.at("seed"));
        if (c.has("loop_entity")) def.loop_entity = read_int(c.at("loop_entity"));
        if (c.has("max_size")) def.max_size = c.at("max_size").number();
      }
    }
    g.default_material = root.string_or("default_material", "default");
    if (root.has("materials")) {
      const JsonCursor materials = root.at("materials");
      g.materials.resize(materials.size());
      for (std::size_t i = 0; i < g.materials.size(); ++i) g.materials[i] = read_material_ref(materials.at(i));
    }
    if (root.has("holes")) g.holes = read_points(root.at("holes"));
    if (root.has("fixed_points")) g.fixed_points = read_ints(root.at("fixed_points"));
    if (root.has("convex_hull")) g.convex_hull = root.at("convex_hull").boolean();
    validate_geometry(g, path);
    return g;
  });
}

void write_geometry_file(const std::string& path, const GeometryFile& geometry, Encoding encoding) {
  validate_geometry(geometry, path + ": not written");
  Json regions = Json::array();
  for (const RegionDef& def : geometry.regions) {
    Json r = {{"name", def.name}, {"material", def.material}};
    if (def.seed) r["seed"] = {def.seed->x, def.seed->y};
    if (def.loop_entity) r["loop_entity"] = *def.loop_entity;
    if (def.max_size) r["max_size"] = *def.max_size;
    regions.push_back(std::move(r));
  }
  write_file_atomic(path, [&](std::ostream& out) {
    JsonWriter w(out, writes_binary(encoding, entries_in(geometry.points) + entries_in(geometry.spacing) +
                                                     entries_in(geometry.holes) + entries_in(geometry.fixed_points)));
    w.header("geometry");
    w.key("source"); w.string(geometry.source);
    w.key("units"); w.string(geometry.units);
    w.key("boundary_resolution"); w.integer(geometry.boundary_resolution);
    w.key("physics_resolution"); w.integer(geometry.physics_resolution);
    w.key("h0"); w.number(geometry.h0);
    w.key("default_material"); w.string(geometry.default_material);
    w.key("materials");
    {
      Json materials = Json::array();
      for (const MaterialRef& m : geometry.materials) materials.push_back(material_ref_json(m));
      w.value(materials);
    }
    w.key("convex_hull"); w.boolean(geometry.convex_hull);
    w.key("groups"); w.groups(geometry.groups);
    w.key("regions"); w.value(regions);
    w.key("holes"); w.points(geometry.holes);
    w.key("fixed_points"); w.ints(geometry.fixed_points);
    w.key("entities"); w.value(Json(geometry.entities));
    w.key("points"); w.points(geometry.points);
    w.key("spacing"); w.doubles(geometry.spacing);
    w.key("segments");
    w.raw("[");
    for (std::size_t i = 0; i < geometry.segments.size(); ++i) {
      const GeometrySegment& s = geometry.segments[i];
      w.raw(i ? ",\n    [" : "\n    [");
      w.integer(s.a); w.raw(",");
      w.integer(s.b); w.raw(",");
      w.integer(s.group); w.raw(",");
      w.integer(s.entity); w.raw("]");
    }
    w.raw(geometry.segments.empty() ? "]" : "\n  ]");
    w.finish();
  });
}

}  // namespace offsetmesh
