#include "tools/post_process/merge_regions.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

#include "libcommon/error.hpp"
#include "libcommon/number_text.hpp"

namespace offsetmesh::post_process {
namespace {

// Exact coordinate key: the bit patterns of x and y (with -0 folded into +0).
struct CoordKey {
  std::uint64_t x, y;
  bool operator==(const CoordKey&) const = default;
};
struct CoordKeyHash {
  std::size_t operator()(const CoordKey& k) const { return std::hash<std::uint64_t>()(k.x * 0x9E3779B97F4A7C15ull ^ k.y); }
};
CoordKey coord_key(Vec2 p) {
  CoordKey k{};
  const double x = p.x == 0 ? 0.0 : p.x, y = p.y == 0 ? 0.0 : p.y;
  std::memcpy(&k.x, &x, sizeof x);
  std::memcpy(&k.y, &y, sizeof y);
  return k;
}

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

// Merges the region meshes one after the other into one grid; run() lists the steps.
class RegionMerger {
 public:
  // `owned`: meshes itself, whose lone region's node and triangle arrays the grid may take.
  RegionMerger(const std::vector<RegionMesh>& meshes, const std::vector<std::string>& sources, const MergeOptions& options,
               std::vector<RegionMesh>* owned = nullptr)
      : meshes_(meshes), sources_(sources), owned_(owned) {
    BoundingBox box;
    for (const auto& m : meshes)
      for (const auto& p : m.nodes) box.add(p);
    tolerance_ = options.coincidence_tolerance * std::max(box.empty() ? 1.0 : box.largest_extent(), 1e-300);
  }

  Grid run(MergeStats* stats_out) {
    // The merged arrays at their final size (nodes: at most the regions' sum) in one allocation
    // each: grown by doubling they briefly held up to twice that, at the merge's memory peak.
    // A lone region's node and triangle arrays, when the merger owns them, become the grid's as
    // they are (its nodes are merged nodes 0..n-1 and its triangles keep their order): no copy and
    // no fresh pages for one (page faults are dear: docs/decisions.md#merge-takes-a-lone-region).
    std::size_t node_total = 0, triangle_total = 0;
    for (const auto& m : meshes_) node_total += m.nodes.size(), triangle_total += m.triangles.size();
    const bool take_lone = owned_ != nullptr && meshes_.size() == 1;
    if (!take_lone) grid_.nodes.reserve(node_total), grid_.triangles.reserve(triangle_total);
    node_region_.reserve(node_total);
    grid_.triangle_material.reserve(triangle_total);
    grid_.triangle_region.reserve(triangle_total);
    for (std::size_t r = 0; r < meshes_.size(); ++r) {
      const RegionMesh& m = meshes_[r];
      const std::string file = name_of(r);
      if (!m.boundary_ids.empty() && m.boundary_ids.size() != m.nodes.size())
        throw InputError(file + ": boundary_ids has " + std::to_string(m.boundary_ids.size()) + " entries for " +
                         std::to_string(m.nodes.size()) + " nodes");
      stats_.input_nodes += m.nodes.size();
      if (take_lone) grid_.nodes = std::move((*owned_)[r].nodes);
      const std::vector<int> to_merged = merge_nodes(r, take_lone ? grid_.nodes : m.nodes, take_lone, file);  // 1. nodes
      if (take_lone) add_triangles_in_place((*owned_)[r], file);  // 2. triangles
      else add_triangles(m, to_merged, file);
      add_boundary_edges(m, to_merged, file);                    // 3. boundary edges
      for (const auto& g : m.groups) group_names_.emplace(g.id, g.name);
      material_names_.emplace(m.material.id, m.material.name);
      grid_.regions.push_back({m.region_id, m.region_name});
    }
    drop_unused_nodes();                                         // 4. nodes no triangle uses
    for (const auto& [id, name] : material_names_) grid_.materials.push_back({id, name});
    // Reserved groups (0 interface, -1 internal) are not listed: exports name them themselves.
    for (const auto& [id, name] : group_names_)
      if (id > 0) grid_.groups.push_back({id, name});
    if (stats_out) *stats_out = stats_;
    return std::move(grid_);
  }

 private:
  // Node i of region r (a lone region's taken nodes are the grid's).
  Vec2 node_of(std::size_t r, std::size_t i) const { return meshes_[r].nodes.empty() ? grid_.nodes[i] : meshes_[r].nodes[i]; }

  std::string name_of(std::size_t r) const {
    if (r < sources_.size() && !sources_[r].empty()) return sources_[r];
    return "region " + std::to_string(meshes_[r].region_id);
  }

  // Nodes: shared points by id (checked by coordinates), boundary nodes without an id by exact
  // coordinates against earlier regions, the rest new. Returns each node's merged node.
  // `nodes` are region r's; `in_place`: they are the grid's nodes already (a lone region's, taken).
  std::vector<int> merge_nodes(std::size_t r, const std::vector<Vec2>& nodes, bool in_place, const std::string& file) {
    std::vector<int> to_merged(nodes.size(), -1);
    for (std::size_t i = 0; i < nodes.size(); ++i) to_merged[i] = merge_node(r, i, nodes[i], in_place, file);
    return to_merged;
  }

  int merge_node(std::size_t r, std::size_t i, Vec2 p, bool in_place, const std::string& file) {
    const RegionMesh& m = meshes_[r];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError(file + ": node " + std::to_string(i) + " has a coordinate that is not a finite number");
    const long id = m.boundary_ids.empty() ? -1 : m.boundary_ids[i];
    int merged = id >= 0 ? node_with_id(r, i, id, file) : -1;
    const bool on_boundary =
        id >= 0 || (i < m.origin.size() && (m.origin[i] == NodeOrigin::boundary || m.origin[i] == NodeOrigin::fixed));
    if (merged < 0 && on_boundary) {
      // A boundary point with an id not seen yet (or none) may still be an earlier region's node.
      const auto it = by_coordinates_.find(coord_key(p));
      if (it != by_coordinates_.end() && node_region_[it->second] != int(r)) merged = it->second;
    }
    if (merged >= 0) {
      ++stats_.coalesced_nodes;
    } else {
      merged = static_cast<int>(in_place ? i : grid_.nodes.size());
      if (!in_place) grid_.nodes.push_back(p);
      node_region_.push_back(int(r));
      if (on_boundary) by_coordinates_.emplace(coord_key(p), merged);
    }
    if (id >= 0) by_point_id_.emplace(id, merged);
    return merged;
  }

  // The merged node of geometry point `id` made by an earlier region, or -1.
  int node_with_id(std::size_t r, std::size_t i, long id, const std::string& file) const {
    const auto it = by_point_id_.find(id);
    if (it == by_point_id_.end()) return -1;
    const int merged = it->second;
    if (node_region_[merged] == int(r))
      throw InputError(file + ": nodes " + std::to_string(i) + " and another node of this region both carry "
                       "geometry point id " + std::to_string(id));
    const Vec2 p = node_of(r, i), q = grid_.nodes[merged];
    if (distance(p, q) > tolerance_)
      throw InputError(file + ": node " + std::to_string(i) + " (geometry point " + std::to_string(id) + ") is at " +
                       point_text(p, 17) + " but " + name_of(node_region_[merged]) + " has that point at " +
                       point_text(q, 17) + "; the region meshes do not come from one geometry, rerun pre_process and mesh2d");
    return merged;
  }

  // Triangles, checked for range and orientation.
  void add_triangles(const RegionMesh& m, const std::vector<int>& to_merged, const std::string& file) {
    const std::size_t n = m.nodes.size();
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      Triangle tri = m.triangles[t];
      for (int& v : tri) {
        check_node_index(file, t, v, n);
        v = to_merged[std::size_t(v)];
      }
      check_triangle(file, t, tri);
      grid_.triangles.push_back(tri);
      grid_.triangle_material.push_back(m.material.id);
      grid_.triangle_region.push_back(m.region_id);
    }
  }

  // A lone region's triangles (its nodes already the grid's: merged node i is its node i), checked
  // as add_triangles checks them and taken as they are.
  void add_triangles_in_place(RegionMesh& m, const std::string& file) {
    const std::size_t n = grid_.nodes.size();
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      for (const int v : m.triangles[t]) check_node_index(file, t, v, n);
      check_triangle(file, t, m.triangles[t]);
    }
    grid_.triangles = std::move(m.triangles);
    grid_.triangle_material.assign(grid_.triangles.size(), m.material.id);
    grid_.triangle_region.assign(grid_.triangles.size(), m.region_id);
  }

  static void check_node_index(const std::string& file, std::size_t t, int v, std::size_t n) {
    if (v < 0 || std::size_t(v) >= n)
      throw InputError(file + ": triangle " + std::to_string(t) + " refers to node " + std::to_string(v) +
                       " but the region mesh has " + std::to_string(n) + " nodes");
  }

  void check_triangle(const std::string& file, std::size_t t, const Triangle& tri) const {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      throw InputError(file + ": triangle " + std::to_string(t) + " uses one node twice after coalescing");
    if (orient2d(grid_.nodes[tri[0]], grid_.nodes[tri[1]], grid_.nodes[tri[2]]) <= 0)
      throw InputError(file + ": triangle " + std::to_string(t) + " is not counter-clockwise (nodes " +
                       point_text(grid_.nodes[tri[0]], 17) + ", " + point_text(grid_.nodes[tri[1]], 17) + ", " +
                       point_text(grid_.nodes[tri[2]], 17) + "); the region mesh is invalid");
  }

  // Boundary edges: an edge listed by two regions is an interface, written once.
  void add_boundary_edges(const RegionMesh& m, const std::vector<int>& to_merged, const std::string& file) {
    const std::size_t n = to_merged.size();
    for (std::size_t e = 0; e < m.boundary_edges.size(); ++e) {
      const GroupedEdge& ge = m.boundary_edges[e];
      if (ge.a < 0 || std::size_t(ge.a) >= n || ge.b < 0 || std::size_t(ge.b) >= n || ge.a == ge.b)
        throw InputError(file + ": boundary edge " + std::to_string(e) + " (" + std::to_string(ge.a) + ", " +
                         std::to_string(ge.b) + ") is not an edge between two nodes of the region mesh");
      GroupedEdge merged{to_merged[std::size_t(ge.a)], to_merged[std::size_t(ge.b)], ge.group};
      const auto [it, inserted] = edge_slot_.emplace(edge_key(merged.a, merged.b), grid_.boundary_edges.size());
      if (inserted) grid_.boundary_edges.push_back(merged);
      else ++stats_.interface_edges;
    }
  }

  // A mesh node outside every triangle would make the FEM system singular: such nodes go, and
  // the boundary edges on them too.
  void drop_unused_nodes() {
    std::vector<int> used(grid_.nodes.size(), 0);
    for (const auto& t : grid_.triangles)
      for (int v : t) used[std::size_t(v)] = 1;
    if (std::find(used.begin(), used.end(), 0) == used.end()) return;
    std::vector<int> renumber(grid_.nodes.size(), -1);
    std::vector<Vec2> kept;
    for (std::size_t i = 0; i < grid_.nodes.size(); ++i)
      if (used[i]) renumber[i] = static_cast<int>(kept.size()), kept.push_back(grid_.nodes[i]);
    stats_.dropped_nodes = grid_.nodes.size() - kept.size();
    grid_.nodes = std::move(kept);
    for (auto& t : grid_.triangles)
      for (int& v : t) v = renumber[std::size_t(v)];
    std::vector<GroupedEdge> edges;
    for (auto e : grid_.boundary_edges)
      if (renumber[std::size_t(e.a)] >= 0 && renumber[std::size_t(e.b)] >= 0)
        edges.push_back({renumber[std::size_t(e.a)], renumber[std::size_t(e.b)], e.group});
    grid_.boundary_edges = std::move(edges);
  }

  const std::vector<RegionMesh>& meshes_;
  const std::vector<std::string>& sources_;
  std::vector<RegionMesh>* owned_ = nullptr;
  double tolerance_ = 0;
  MergeStats stats_;
  Grid grid_;
  std::unordered_map<long, int> by_point_id_;                       // geometry point id -> merged node
  std::unordered_map<CoordKey, int, CoordKeyHash> by_coordinates_;  // boundary nodes of earlier regions
  std::vector<int> node_region_;                                    // merged node -> first region (index) that made it
  std::unordered_map<std::uint64_t, std::size_t> edge_slot_;        // merged edge -> index in boundary_edges
  std::map<int, std::string> group_names_;
  std::map<int, std::string> material_names_;
};

}  // namespace

Grid merge_region_meshes(const std::vector<RegionMesh>& meshes, const std::vector<std::string>& sources,
                         const MergeOptions& options, MergeStats* stats_out) {
  return RegionMerger(meshes, sources, options).run(stats_out);
}

Grid merge_region_meshes(std::vector<RegionMesh>&& meshes, const std::vector<std::string>& sources,
                         const MergeOptions& options, MergeStats* stats_out) {
  return RegionMerger(meshes, sources, options, &meshes).run(stats_out);
}

}  // namespace offsetmesh::post_process
