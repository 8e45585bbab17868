// Boundary file reader and writer. Layout and constraints: formats/boundary.md.
#include "formats/boundary_file.hpp"

#include "formats/json_io.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

void check_ids(const std::string& file, const std::string& key, const std::vector<long>& ids, std::size_t points) {
  // Point ids are optional (empty: unknown); when present there is one per point, each >= 0.
  if (ids.empty()) return;
  check_length(file, key, ids.size(), points, "one geometry point id per point");
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] < 0) fail(file, item(key, i), "geometry point id " + std::to_string(ids[i]) + " must be >= 0");
}

void validate_boundary(const BoundaryFile& b, const std::string& file) {
  const std::set<int> group_ids = check_groups(file, "groups", b.groups);
  if (!(b.h0 > 0) || !std::isfinite(b.h0)) fail(file, "h0", "base spacing " + double_text(b.h0) + " must be finite and > 0");
  if (b.max_size && (!(*b.max_size > 0) || !std::isfinite(*b.max_size)))
    fail(file, "max_size", "size cap " + double_text(*b.max_size) + " must be finite and > 0");
  if (!std::isfinite(b.area) || !(b.area > 0)) fail(file, "area", "region area " + double_text(b.area) + " must be > 0");
  if (b.loops.empty()) fail(file, "loops", "a region needs its outer loop (loops[0])");
  for (std::size_t l = 0; l < b.loops.size(); ++l) {
    const BoundaryLoop& loop = b.loops[l];
    const std::string where = item("loops", l);
    if (loop.outer != (l == 0))
      fail(file, where + ".outer", l == 0 ? "loops[0] must be the outer loop (\"outer\": true)"
                                          : "only loops[0] is the outer loop; the others are holes (\"outer\": false)");
    const std::size_t n = loop.points.size();
    if (n < 3) fail(file, where + ".points", "a closed loop needs at least 3 points, got " + std::to_string(n));
    check_finite(file, where + ".points", loop.points);
    check_ids(file, where + ".point_ids", loop.point_ids, n);
    check_length(file, where + ".spacing", loop.spacing.size(), n, "one spacing per point");
    for (std::size_t i = 0; i < n; ++i)
      if (!(loop.spacing[i] > 0) || !std::isfinite(loop.spacing[i]))
        fail(file, item(where + ".spacing", i), "spacing " + double_text(loop.spacing[i]) + " must be finite and > 0");
    check_length(file, where + ".groups", loop.groups.size(), n, "one group per segment; segment i joins points i and i+1 mod n");
    for (std::size_t i = 0; i < n; ++i) check_group_ref(file, item(where + ".groups", i), loop.groups[i], group_ids);
    for (std::size_t i = 0; i < n; ++i)
      if (loop.points[i] == loop.points[(i + 1) % n])
        fail(file, item(where + ".points", i), "zero-length segment to the next point");
    // The region lies to the right of every segment: outer loop clockwise, holes counter-clockwise.
    const double a = signed_area(loop.points);
    if (loop.outer && !(a < 0))
      fail(file, where, "the outer loop must be clockwise (signed area " + double_text(a) + ", expected < 0)");
    if (!loop.outer && !(a > 0))
      fail(file, where, "a hole loop must be counter-clockwise (signed area " + double_text(a) + ", expected > 0)");
  }
  for (std::size_t s = 0; s < b.slits.size(); ++s) {
    const BoundarySlit& slit = b.slits[s];
    const std::string where = item("slits", s);
    const std::size_t n = slit.points.size();
    if (n < 2) fail(file, where + ".points", "a slit needs at least 2 points, got " + std::to_string(n));
    check_finite(file, where + ".points", slit.points);
    check_ids(file, where + ".point_ids", slit.point_ids, n);
    check_length(file, where + ".groups", slit.groups.size(), n - 1, "one group per segment of the open chain");
    for (std::size_t i = 0; i + 1 < n; ++i) check_group_ref(file, item(where + ".groups", i), slit.groups[i], group_ids);
  }
  check_finite(file, "fixed_nodes", b.fixed_nodes);
  check_ids(file, "fixed_ids", b.fixed_ids, b.fixed_nodes.size());
}

Json ids_json(const std::vector<long>& ids) { return Json(ids); }

}  // namespace

BoundaryFile read_boundary_file(const std::string& path) {
  return read_stage_file(path, "boundary", [&](const JsonCursor& root) {
    BoundaryFile b;
    b.region_id = read_int(root.at("region_id"));
    b.region_name = root.string_or("region_name", "");
    b.material = read_material_ref(root.at("material"));
    b.h0 = root.at("h0").number();
    if (root.has("max_size") && !root.at("max_size").value().is_null()) b.max_size = root.at("max_size").number();
    b.area = root.at("area").number();
    b.groups = read_groups(root.at("groups"));
    const JsonCursor loops = root.at("loops");
    b.loops.resize(loops.size());
    for (std::size_t l = 0; l < b.loops.size(); ++l) {
      const JsonCursor c = loops.at(l);
      BoundaryLoop& loop = b.loops[l];
      loop.outer = c.at("outer").boolean();
      loop.points = read_points(c.at("points"));
      if (c.has("point_ids")) loop.point_ids = read_longs(c.at("point_ids"));
      loop.spacing = read_doubles(c.at("spacing"));
      loop.groups = read_ints(c.at("groups"));
    }
    if (root.has("slits")) {
      const JsonCursor slits = root.at("slits");
      b.slits.resize(slits.size());
      for (std::size_t s = 0; s < b.slits.size(); ++s) {
        const JsonCursor c = slits.at(s);
        b.slits[s].points = read_points(c.at("points"));
        if (c.has("point_ids")) b.slits[s].point_ids = read_longs(c.at("point_ids"));
        b.slits[s].groups = read_ints(c.at("groups"));
      }
    }
    if (root.has("fixed_nodes")) b.fixed_nodes = read_points(root.at("fixed_nodes"));
    if (root.has("fixed_ids")) b.fixed_ids = read_longs(root.at("fixed_ids"));
    validate_boundary(b, path);
    return b;
  });
}

void write_boundary_file(const std::string& path, const BoundaryFile& boundary, Encoding encoding) {
  validate_boundary(boundary, path + ": not written");
  write_file_atomic(path, [&](std::ostream& out) {
    std::size_t entries = entries_in(boundary.fixed_nodes);
    for (const BoundaryLoop& loop : boundary.loops) entries += entries_in(loop.points) + entries_in(loop.spacing);
    for (const BoundarySlit& slit : boundary.slits) entries += entries_in(slit.points);
    JsonWriter w(out, writes_binary(encoding, entries));
    w.header("boundary");
    w.key("region_id"); w.integer(boundary.region_id);
    w.key("region_name"); w.string(boundary.region_name);
    w.key("material"); w.value(material_ref_json(boundary.material));
    w.key("h0"); w.number(boundary.h0);
    if (boundary.max_size) { w.key("max_size"); w.number(*boundary.max_size); }
    w.key("area"); w.number(boundary.area);
    w.key("groups"); w.groups(boundary.groups);
    w.key("loops");
    w.raw("[");
    for (std::size_t l = 0; l < boundary.loops.size(); ++l) {
      const BoundaryLoop& loop = boundary.loops[l];
      w.raw(l ? ",\n  {\"outer\": " : "\n  {\"outer\": ");
      w.boolean(loop.outer);
      w.raw(",\n  \"points\": "); w.points(loop.points);
      if (!loop.point_ids.empty()) { w.raw(",\n  \"point_ids\": "); w.value(ids_json(loop.point_ids)); }
      w.raw(",\n  \"spacing\": "); w.doubles(loop.spacing);
      w.raw(",\n  \"groups\": "); w.value(Json(loop.groups));
      w.raw("}");
    }
    w.raw("\n  ]");
    w.key("slits");
    w.raw("[");
    for (std::size_t s = 0; s < boundary.slits.size(); ++s) {
      const BoundarySlit& slit = boundary.slits[s];
      w.raw(s ? ",\n  {\"points\": " : "\n  {\"points\": ");
      w.points(slit.points);
      if (!slit.point_ids.empty()) { w.raw(",\n  \"point_ids\": "); w.value(ids_json(slit.point_ids)); }
      w.raw(",\n  \"groups\": "); w.value(Json(slit.groups));
      w.raw("}");
    }
    w.raw(boundary.slits.empty() ? "]" : "\n  ]");
    w.key("fixed_nodes"); w.points(boundary.fixed_nodes);
    if (!boundary.fixed_ids.empty()) { w.key("fixed_ids"); w.value(ids_json(boundary.fixed_ids)); }
    w.finish();
  });
}

}  // namespace offsetmesh
