#include "tools/post_process/rcm_ordering.hpp"

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/cuthill_mckee_ordering.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>

#include "libcommon/error.hpp"

namespace offsetmesh::post_process {
namespace {

// The node graph as Boost's compressed sparse row graph: every undirected edge stored in both
// directions, out-edges of a node contiguous, 4-byte vertex ids. Built in linear time from the
// triangles (no edge sort, no per-edge allocation), it is what Boost's RCM traverses fastest.
using NodeGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, boost::no_property,
                                                     boost::no_property, std::uint32_t, std::size_t>;

// Neighbour lists by a counting sort of the directed triangle edges (each node gets the other two
// nodes of each of its triangles), then a sort + unique of each short list: O(#triangles).
// Returns the (source, target) pairs of the graph sorted by source, sources ascending.
std::vector<std::pair<std::uint32_t, std::uint32_t>> sorted_directed_edges(std::size_t node_count,
                                                                         const std::vector<Triangle>& triangles) {
  std::vector<std::size_t> start(node_count + 1, 0);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || std::size_t(t[k]) >= node_count)
        throw InputError("rcm_ordering: triangle refers to node " + std::to_string(t[k]) + " of " + std::to_string(node_count));
      start[std::size_t(t[k]) + 1] += 2;
    }
  for (std::size_t i = 0; i < node_count; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> neighbours(start[node_count]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) {
        const auto v = std::size_t(t[k]);
        neighbours[fill[v]++] = std::uint32_t(t[(k + 1) % 3]);
        neighbours[fill[v]++] = std::uint32_t(t[(k + 2) % 3]);
      }
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(neighbours.size() / 2 + node_count);
  for (std::size_t v = 0; v < node_count; ++v) {
    const auto first = neighbours.begin() + std::ptrdiff_t(start[v]), last = neighbours.begin() + std::ptrdiff_t(start[v + 1]);
    std::sort(first, last);
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) edges.emplace_back(std::uint32_t(v), *it);
  }
  return edges;
}

}  // namespace

long mesh_bandwidth(const std::vector<Triangle>& triangles) {
  long bandwidth = 0;
  for (const auto& t : triangles) bandwidth = std::max<long>(bandwidth, std::max({t[0], t[1], t[2]}) - std::min({t[0], t[1], t[2]}));
  return bandwidth;
}

std::vector<int> rcm_ordering(std::size_t node_count, const std::vector<Triangle>& triangles) {
  NodeGraph graph;
  {
    const auto edges = sorted_directed_edges(node_count, triangles);
    graph = NodeGraph(boost::edges_are_sorted, edges.begin(), edges.end(), NodeGraph::vertices_size_type(node_count),
                      NodeGraph::edges_size_type(edges.size()));
  }
  // Cuthill-McKee gives old indices in new order; written backwards it is the reverse ordering.
  // Boost starts each connected component at a pseudo-peripheral node (pseudo_peripheral_pair
  // from a node of that component, by out-degree) and visits neighbours by increasing degree.
  std::vector<boost::default_color_type> colour(node_count);
  std::vector<std::uint32_t> old_of_new(node_count);
  boost::cuthill_mckee_ordering(graph, old_of_new.rbegin(),
                                boost::make_iterator_property_map(colour.begin(), boost::get(boost::vertex_index, graph)),
                                boost::make_out_degree_map(graph));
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

  // Triangles by their smallest node, stable: a counting sort on that node (linear, the same order
  // as a stable comparison sort).
  const std::size_t n = grid.nodes.size();
  std::vector<std::size_t> start(n + 1, 0);
  auto lowest = [&](std::size_t t) { return std::size_t(std::min({grid.triangles[t][0], grid.triangles[t][1], grid.triangles[t][2]})); };
  for (std::size_t t = 0; t < grid.triangles.size(); ++t) ++start[lowest(t) + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::size_t> order(grid.triangles.size());
  for (std::size_t t = 0; t < grid.triangles.size(); ++t) order[start[lowest(t)]++] = t;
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
