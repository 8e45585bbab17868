// Grid file reader and writer. Layout and constraints: formats/grid.md.
#include "formats/grid_file.hpp"

#include "formats/json_io.hpp"
#include "formats/mesh_topology.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

// The constraints of formats/grid.md that the JSON types alone do not express.
void validate_grid(const Grid& g, const std::string& file) {
  check_finite(file, "nodes", g.nodes);
  check_triangles(file, "triangles", g.triangles, g.nodes.size());
  check_length(file, "triangle_material", g.triangle_material.size(), g.triangles.size(), "one per triangle");
  check_length(file, "triangle_region", g.triangle_region.size(), g.triangles.size(), "one per triangle");
  const std::set<int> material_ids = check_unique_ids(file, "materials", g.materials);
  const std::set<int> region_ids = check_unique_ids(file, "regions", g.regions);
  const std::set<int> group_ids = check_groups(file, "groups", g.groups);
  for (std::size_t i = 0; i < g.triangle_material.size(); ++i)
    if (!material_ids.count(g.triangle_material[i]))
      fail(file, item("triangle_material", i), "material id " + std::to_string(g.triangle_material[i]) +
                                                   " is not listed in \"materials\"");
  for (std::size_t i = 0; i < g.triangle_region.size(); ++i)
    if (!region_ids.count(g.triangle_region[i]))
      fail(file, item("triangle_region", i), "region id " + std::to_string(g.triangle_region[i]) +
                                                 " is not listed in \"regions\"");
  check_edges(file, "boundary_edges", g.boundary_edges, g.nodes.size(), group_ids);
  check_mesh_topology(file, g.nodes, g.triangles, g.boundary_edges, {.edges_listed_once = true});
  if (g.bandwidth_before < 0) fail(file, "bandwidth_before", "must be >= 0");
  if (g.bandwidth_after < 0) fail(file, "bandwidth_after", "must be >= 0");
}

std::vector<MaterialRef> read_refs(const JsonCursor& array) {
  std::vector<MaterialRef> out(array.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = read_material_ref(array.at(i));
  return out;
}

Json refs_json(const std::vector<MaterialRef>& refs) {
  Json a = Json::array();
  for (const auto& r : refs) a.push_back(material_ref_json(r));
  return a;
}

}  // namespace

Grid read_grid_file(const std::string& path) {
  Grid grid = read_stage_file(path, "grid", [&](const JsonCursor& root) {
    Grid g;
    g.nodes = read_points(root.at("nodes"));
    g.triangles = read_triangles(root.at("triangles"));
    g.triangle_material = read_ints(root.at("triangle_material"));
    g.triangle_region = read_ints(root.at("triangle_region"));
    g.materials = read_refs(root.at("materials"));
    g.regions = read_refs(root.at("regions"));
    g.groups = read_groups(root.at("groups"));
    g.boundary_edges = read_edges(root.at("boundary_edges"));
    if (root.has("bandwidth_before")) g.bandwidth_before = long(root.at("bandwidth_before").integer());
    if (root.has("bandwidth_after")) g.bandwidth_after = long(root.at("bandwidth_after").integer());
    return g;
  });
  validate_grid(grid, path);  // after the file's bytes and parsed document are freed (a lower peak)
  return grid;
}

void write_grid_file(const std::string& path, const Grid& grid, Encoding encoding) {
  validate_grid(grid, path + ": not written");
  write_file_atomic(path, [&](std::ostream& out) {
    JsonWriter w(out, writes_binary(encoding, entries_in(grid.nodes) + entries_in(grid.triangles) +
                                                     entries_in(grid.triangle_material) + entries_in(grid.triangle_region) +
                                                     entries_in(grid.boundary_edges)));
    w.header("grid");
    w.key("materials"); w.value(refs_json(grid.materials));
    w.key("regions"); w.value(refs_json(grid.regions));
    w.key("groups"); w.groups(grid.groups);
    w.key("bandwidth_before"); w.integer(grid.bandwidth_before);
    w.key("bandwidth_after"); w.integer(grid.bandwidth_after);
    w.key("nodes"); w.points(grid.nodes);
    w.key("triangles"); w.triangles(grid.triangles);
    w.key("triangle_material"); w.ints(grid.triangle_material);
    w.key("triangle_region"); w.ints(grid.triangle_region);
    w.key("boundary_edges"); w.edges(grid.boundary_edges);
    w.finish();
  });
}

}  // namespace offsetmesh
