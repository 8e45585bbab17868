// Region mesh file reader and writer. Layout and constraints: formats/region_mesh.md.
#include "formats/region_mesh_file.hpp"

#include "formats/json_io.hpp"
#include "formats/mesh_topology.hpp"
#include "libcommon/atomic_file.hpp"

namespace offsetmesh {

namespace {

using namespace format_io;

constexpr int max_node_origin = int(NodeOrigin::fixed);

void validate_region_mesh(const RegionMesh& m, const std::string& file) {
  const std::size_t n = m.nodes.size();
  check_finite(file, "nodes", m.nodes);
  check_length(file, "origin", m.origin.size(), n, "one per node");
  check_length(file, "layer", m.layer.size(), n, "one per node");
  check_length(file, "boundary_ids", m.boundary_ids.size(), n, "one per node");
  for (std::size_t i = 0; i < n; ++i) {
    const int o = int(m.origin[i]);
    if (o < 0 || o > max_node_origin)
      fail(file, item("origin", i), "node origin " + std::to_string(o) + " is not 0 (boundary), 1 (layer), 2 (secondary) or 3 (fixed)");
    if (m.layer[i] < 0) fail(file, item("layer", i), "layer " + std::to_string(m.layer[i]) + " must be >= 0");
    if (m.boundary_ids[i] < -1) fail(file, item("boundary_ids", i), "must be a geometry point id >= 0, or -1");
  }
  check_triangles(file, "triangles", m.triangles, n);
  const std::set<int> group_ids = check_groups(file, "groups", m.groups);
  check_edges(file, "boundary_edges", m.boundary_edges, n, group_ids);
  check_mesh_topology(file, m.nodes, m.triangles, m.boundary_edges);
}

}  // namespace

RegionMesh read_region_mesh_file(const std::string& path) {
  RegionMesh mesh = read_stage_file(path, "region-mesh", [&](const JsonCursor& root) {
    RegionMesh m;
    m.region_id = read_int(root.at("region_id"));
    m.region_name = root.string_or("region_name", "");
    m.material = read_material_ref(root.at("material"));
    m.nodes = read_points(root.at("nodes"));
    const std::vector<int> origin = read_ints(root.at("origin"));
    m.origin.reserve(origin.size());
    for (int o : origin) m.origin.push_back(NodeOrigin(o));
    m.layer = read_ints(root.at("layer"));
    m.boundary_ids = read_longs(root.at("boundary_ids"));
    m.triangles = read_triangles(root.at("triangles"));
    m.boundary_edges = read_edges(root.at("boundary_edges"));
    m.groups = read_groups(root.at("groups"));
    return m;
  });
  validate_region_mesh(mesh, path);  // after the file's bytes and parsed document are freed (a lower peak)
  return mesh;
}

void write_region_mesh_file(const std::string& path, const RegionMesh& mesh, Encoding encoding) {
  validate_region_mesh(mesh, path + ": not written");
  std::vector<int> origin;
  origin.reserve(mesh.origin.size());
  for (NodeOrigin o : mesh.origin) origin.push_back(int(o));
  write_file_atomic(path, [&](std::ostream& out) {
    JsonWriter w(out, writes_binary(encoding, entries_in(mesh.nodes) + 3 * mesh.nodes.size() +
                                                     entries_in(mesh.triangles) + entries_in(mesh.boundary_edges)));
    w.header("region-mesh");
    w.key("region_id"); w.integer(mesh.region_id);
    w.key("region_name"); w.string(mesh.region_name);
    w.key("material"); w.value(material_ref_json(mesh.material));
    w.key("groups"); w.groups(mesh.groups);
    w.key("nodes"); w.points(mesh.nodes);
    w.key("origin"); w.ints(origin);
    w.key("layer"); w.ints(mesh.layer);
    w.key("boundary_ids"); w.longs(mesh.boundary_ids);
    w.key("triangles"); w.triangles(mesh.triangles);
    w.key("boundary_edges"); w.edges(mesh.boundary_edges);
    w.finish();
  });
}

}  // namespace offsetmesh
