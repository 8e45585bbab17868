#include "tools/post_process/rcm_ordering.hpp"

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/cuthill_mckee_ordering.hpp>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <iterator>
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

// The node graph's out-edges in CSR form, each node's targets sorted and unique: a counting sort
// of the directed triangle edges (each node gets the other two nodes of each of its triangles), then
// a sort + unique of each short list, compacted in place: O(#triangles), no edge list of pairs.
struct NodeNeighbours {
  std::vector<std::size_t> start;      // node v's targets are targets[start[v], start[v + 1])
  std::vector<std::uint32_t> targets;
};

NodeNeighbours node_neighbours(std::size_t node_count, const std::vector<Triangle>& triangles) {
  NodeNeighbours g;
  std::vector<std::size_t>& start = g.start;
  start.assign(node_count + 1, 0);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || std::size_t(t[k]) >= node_count)
        throw InputError("rcm_ordering: triangle refers to node " + std::to_string(t[k]) + " of " + std::to_string(node_count));
      start[std::size_t(t[k]) + 1] += 2;
    }
  for (std::size_t i = 0; i < node_count; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t>& targets = g.targets;
  targets.resize(start[node_count]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) {
        const auto v = std::size_t(t[k]);
        targets[fill[v]++] = std::uint32_t(t[(k + 1) % 3]);
        targets[fill[v]++] = std::uint32_t(t[(k + 2) % 3]);
      }
  }
  std::size_t kept = 0;
  for (std::size_t v = 0; v < node_count; ++v) {
    const auto first = targets.begin() + std::ptrdiff_t(start[v]), last = targets.begin() + std::ptrdiff_t(start[v + 1]);
    std::sort(first, last);
    start[v] = kept;
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) targets[kept++] = *it;
  }
  start[node_count] = kept;
  targets.resize(kept);
  targets.shrink_to_fit();
  return g;
}

// The (source, target) pairs of NodeNeighbours in order, made on the fly for Boost's
// edges_are_sorted constructor (a single pass).
class SortedEdgeIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = std::pair<std::uint32_t, std::uint32_t>;
  using difference_type = std::ptrdiff_t;
  using pointer = const value_type*;
  using reference = const value_type&;

  SortedEdgeIterator(const NodeNeighbours& g, std::size_t edge) : g_(&g), edge_(edge) { skip_to_source(); }
  const value_type& operator*() const { return current_; }
  const value_type* operator->() const { return &current_; }
  SortedEdgeIterator& operator++() {
    ++edge_;
    skip_to_source();
    return *this;
  }
  SortedEdgeIterator operator++(int) {
    SortedEdgeIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const SortedEdgeIterator& o) const { return edge_ == o.edge_; }
  bool operator!=(const SortedEdgeIterator& o) const { return edge_ != o.edge_; }

 private:
  void skip_to_source() {
    while (source_ + 1 < g_->start.size() && g_->start[source_ + 1] <= edge_) ++source_;
    if (edge_ < g_->targets.size()) current_ = {std::uint32_t(source_), g_->targets[edge_]};
  }
  const NodeNeighbours* g_;
  std::size_t edge_;
  std::size_t source_ = 0;
  value_type current_{0, 0};
};

// The smallest node of each connected component, ascending: the nodes Boost's
// cuthill_mckee_ordering(graph, permutation, colour, degree) starts its components from (it finds
// them by a depth-first search, whose stack of iterator pairs grows with the component's depth;
// see docs/decisions.md#rcm-own-components). The components are the same whatever the search;
// this one is a breadth-first search over a plain queue of node ids.
std::deque<std::uint32_t> component_representatives(const NodeNeighbours& g) {
  const std::size_t n = g.start.size() - 1;
  std::vector<char> seen(n, 0);
  std::vector<std::uint32_t> queue;
  queue.reserve(n);
  std::deque<std::uint32_t> reps;
  for (std::size_t s = 0; s < n; ++s) {
    if (seen[s]) continue;
    reps.push_back(std::uint32_t(s));
    seen[s] = 1;
    queue.clear();
    queue.push_back(std::uint32_t(s));
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t v = queue[head];
      for (std::size_t e = g.start[v]; e < g.start[v + 1]; ++e) {
        const std::uint32_t w = g.targets[e];
        if (!seen[w]) {
          seen[w] = 1;
          queue.push_back(w);
        }
      }
    }
  }
  return reps;
}

}  // namespace

long mesh_bandwidth(const std::vector<Triangle>& triangles) {
  long bandwidth = 0;
  for (const auto& t : triangles) bandwidth = std::max<long>(bandwidth, std::max({t[0], t[1], t[2]}) - std::min({t[0], t[1], t[2]}));
  return bandwidth;
}

std::vector<int> rcm_ordering(std::size_t node_count, const std::vector<Triangle>& triangles) {
  NodeGraph graph;
  std::deque<std::uint32_t> starts;
  {
    const NodeNeighbours neighbours = node_neighbours(node_count, triangles);
    starts = component_representatives(neighbours);
    graph = NodeGraph(boost::edges_are_sorted, SortedEdgeIterator(neighbours, 0),
                      SortedEdgeIterator(neighbours, neighbours.targets.size()), NodeGraph::vertices_size_type(node_count),
                      NodeGraph::edges_size_type(neighbours.targets.size()));
  }
  // Cuthill-McKee gives old indices in new order; written backwards it is the reverse ordering.
  // As Boost's cuthill_mckee_ordering(graph, permutation, colour, degree) does: each connected
  // component starts at a pseudo-peripheral node (find_starting_node from the component's smallest
  // node, by out-degree), and neighbours are visited by increasing degree. Only the search for
  // the components is ours (component_representatives); the ordering is Boost's, node for node.
  std::vector<boost::default_color_type> colour(node_count);
  const auto colour_map = boost::make_iterator_property_map(colour.begin(), boost::get(boost::vertex_index, graph));
  const auto degree = boost::make_out_degree_map(graph);
  for (std::uint32_t& s : starts) s = boost::find_starting_node(graph, s, colour_map, degree);
  std::vector<std::uint32_t> old_of_new(node_count);
  boost::cuthill_mckee_ordering(graph, std::move(starts), old_of_new.rbegin(), colour_map, degree);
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
