#include "tools/post_process/rcm_ordering.hpp"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/cuthill_mckee_ordering.hpp>
#include <boost/graph/properties.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "libcommon/error.hpp"

namespace offsetmesh::post_process {
namespace {

using NodeGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS,
                                        boost::property<boost::vertex_color_t, boost::default_color_type,
                                                        boost::property<boost::vertex_degree_t, int>>>;

}  // namespace

long mesh_bandwidth(const std::vector<Triangle>& triangles) {
  long bandwidth = 0;
  for (const auto& t : triangles) bandwidth = std::max<long>(bandwidth, std::max({t[0], t[1], t[2]}) - std::min({t[0], t[1], t[2]}));
  return bandwidth;
}

std::vector<int> rcm_ordering(std::size_t node_count, const std::vector<Triangle>& triangles) {
  // Unique undirected edges (each interior edge is in two triangles).
  std::vector<std::uint64_t> edges;
  edges.reserve(triangles.size() * 3);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(std::min(t[k], t[(k + 1) % 3]));
      const auto b = static_cast<std::uint64_t>(std::max(t[k], t[(k + 1) % 3]));
      if (b >= node_count) throw InputError("rcm_ordering: triangle refers to node " + std::to_string(b) + " of " + std::to_string(node_count));
      edges.push_back((a << 32) | b);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  NodeGraph graph(node_count);
  for (const auto e : edges) boost::add_edge(static_cast<std::size_t>(e >> 32), static_cast<std::size_t>(e & 0xffffffffu), graph);

  // Cuthill-McKee gives old indices in new order; written backwards it is the reverse ordering.
  std::vector<NodeGraph::vertex_descriptor> old_of_new(node_count);
  boost::cuthill_mckee_ordering(graph, old_of_new.rbegin(), boost::get(boost::vertex_color, graph),
                                boost::make_degree_map(graph));
  std::vector<int> new_index(node_count, -1);
  for (std::size_t k = 0; k < node_count; ++k) new_index[old_of_new[k]] = static_cast<int>(k);
  return new_index;
}

void renumber_nodes(Grid& grid, const std::vector<int>& new_index) {
  if (new_index.size() != grid.nodes.size()) throw InputError("renumber_nodes: permutation size does not match the node count");
  std::vector<Vec2> nodes(grid.nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) nodes[std::size_t(new_index[i])] = grid.nodes[i];
  grid.nodes = std::move(nodes);
  for (auto& t : grid.triangles)
    for (int& v : t) v = new_index[std::size_t(v)];
  for (auto& e : grid.boundary_edges) e.a = new_index[std::size_t(e.a)], e.b = new_index[std::size_t(e.b)];

  std::vector<std::size_t> order(grid.triangles.size());
  std::iota(order.begin(), order.end(), 0);
  auto lowest = [&](std::size_t t) { return std::min({grid.triangles[t][0], grid.triangles[t][1], grid.triangles[t][2]}); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return lowest(a) < lowest(b); });
  auto permute = [&](auto& v) {
    if (v.size() != order.size()) return;
    std::remove_reference_t<decltype(v)> out;
    out.reserve(v.size());
    for (auto k : order) out.push_back(v[k]);
    v = std::move(out);
  };
  permute(grid.triangles);
  permute(grid.triangle_material);
  permute(grid.triangle_region);
}

void reduce_bandwidth(Grid& grid) {
  grid.bandwidth_before = mesh_bandwidth(grid.triangles);
  const std::vector<int> new_index = rcm_ordering(grid.nodes.size(), grid.triangles);
  long rcm_bandwidth = 0;
  for (const auto& t : grid.triangles) {
    const int a = new_index[std::size_t(t[0])], b = new_index[std::size_t(t[1])], c = new_index[std::size_t(t[2])];
    rcm_bandwidth = std::max<long>(rcm_bandwidth, std::max({a, b, c}) - std::min({a, b, c}));
  }
  // RCM is a heuristic: a numbering that is already better (rare, tiny meshes) is kept.
  if (rcm_bandwidth <= grid.bandwidth_before) renumber_nodes(grid, new_index);
  grid.bandwidth_after = mesh_bandwidth(grid.triangles);
}

}  // namespace offsetmesh::post_process
