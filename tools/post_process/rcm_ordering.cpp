#include "tools/post_process/rcm_ordering.hpp"

#include <algorithm>
#include <cstdint>

#include "libcommon/error.hpp"

namespace offsetmesh::post_process {
namespace {

// The node graph in compressed sparse row form: node v's neighbours are
// targets[start[v], start[v + 1]), ascending and unique; 4-byte offsets and ids (a mesh of up to
// 2^32 node-to-node entries: 700M triangles). Built in linear time from the triangles: a counting
// sort of the directed triangle edges (each node gets the other two nodes of each of its
// triangles), then a sort + unique of each short list, compacted in place.
struct NodeGraph {
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> targets;
};

NodeGraph node_graph(std::size_t node_count, const std::vector<Triangle>& triangles) {
  if (6 * triangles.size() > std::size_t(UINT32_MAX))
    throw InputError("rcm_ordering: " + std::to_string(triangles.size()) + " triangles are more than the node graph's 4-byte offsets hold");
  NodeGraph g;
  std::vector<std::uint32_t>& start = g.start;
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
  // start[v] moves to the end of v's list as it fills (the beginning of v + 1's).
  for (const auto& t : triangles) {
    const auto a = std::uint32_t(t[0]), b = std::uint32_t(t[1]), c = std::uint32_t(t[2]);
    std::uint32_t* to_a = &targets[start[a]];
    to_a[0] = b, to_a[1] = c, start[a] += 2;
    std::uint32_t* to_b = &targets[start[b]];
    to_b[0] = c, to_b[1] = a, start[b] += 2;
    std::uint32_t* to_c = &targets[start[c]];
    to_c[0] = a, to_c[1] = b, start[c] += 2;
  }
  std::uint32_t kept = 0, begin = 0;
  for (std::size_t v = 0; v < node_count; ++v) {
    const std::uint32_t end = start[v];
    std::uint32_t* const first = targets.data() + begin;
    std::uint32_t* const last = targets.data() + end;
    std::sort(first, last);
    start[v] = kept;
    for (std::uint32_t* it = first; it != last; ++it)
      if (it == first || *it != it[-1]) targets[kept++] = *it;
    begin = end;
  }
  start[node_count] = kept;
  targets.resize(kept);
  return g;
}

// Breadth-first searches over the node graph, each over the component of its source only (a
// stamp per search marks the nodes found: no reset of all nodes between searches).
class NodeSearch {
 public:
  explicit NodeSearch(const NodeGraph& graph)
      : graph_(graph), degree_(graph.start.size() - 1), stamp_of_(graph.start.size() - 1, 0) {
    for (std::size_t v = 0; v + 1 < graph.start.size(); ++v) degree_[v] = graph.start[v + 1] - graph.start[v];
    queue_.reserve(degree_.size());
  }

  std::uint32_t degree(std::uint32_t v) const { return degree_[v]; }
  // The nodes the last search found, in the order it found them.
  const std::vector<std::uint32_t>& found() const { return queue_; }

  // Boost's pseudo_peripheral_pair: a search from u by levels; returns the first node of least
  // degree in the last level, and the number of levels less one (the eccentricity of u).
  std::uint32_t farthest_least_degree(std::uint32_t u, int& eccentricity) {
    ++stamp_;
    queue_.clear();
    queue_.push_back(u);
    stamp_of_[u] = stamp_;
    eccentricity = -1;
    std::uint32_t best = u;
    for (std::size_t level = 0; level < queue_.size();) {
      const std::size_t level_end = queue_.size();
      best = queue_[level];
      for (std::size_t h = level; h < level_end; ++h) {
        const std::uint32_t v = queue_[h];
        if (degree_[v] < degree_[best]) best = v;
        for (std::uint32_t e = graph_.start[v], end = graph_.start[v + 1]; e < end; ++e) {
          const std::uint32_t w = graph_.targets[e];
          if (stamp_of_[w] != stamp_) stamp_of_[w] = stamp_, queue_.push_back(w);
        }
      }
      ++eccentricity;
      level = level_end;
    }
    return best;
  }

 private:
  const NodeGraph& graph_;
  std::vector<std::uint32_t> degree_;
  std::vector<std::uint32_t> stamp_of_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> queue_;
};

// Boost's find_starting_node from node r, whose search has given x (its farthest node of least
// degree) at eccentricity eccentricity_r: searches from the far end until the eccentricity stops
// growing; a pseudo-peripheral node.
std::uint32_t pseudo_peripheral_node(NodeSearch& search, std::uint32_t x, int eccentricity_r) {
  int eccentricity_x = 0;
  std::uint32_t y = search.farthest_least_degree(x, eccentricity_x);
  while (eccentricity_x > eccentricity_r) {
    eccentricity_r = eccentricity_x;
    x = y;
    y = search.farthest_least_degree(x, eccentricity_x);
  }
  return x;
}

}  // namespace

long mesh_bandwidth(const std::vector<Triangle>& triangles) {
  long bandwidth = 0;
  for (const auto& t : triangles) bandwidth = std::max<long>(bandwidth, std::max({t[0], t[1], t[2]}) - std::min({t[0], t[1], t[2]}));
  return bandwidth;
}

std::vector<int> rcm_ordering(std::size_t node_count, const std::vector<Triangle>& triangles) {
  // Boost.Graph's cuthill_mckee_ordering(graph, permutation, colour, degree), node for node
  // (docs/decisions.md#rcm-own-search; RcmOrdering.NumberingIsBoostsCuthillMcKeeNodeForNode checks
  // it against Boost's call): the components in the order of their smallest node; each starts at
  // a pseudo-peripheral node (find_starting_node from its smallest node, by degree); a node's
  // neighbours not numbered yet join the queue in ascending id, then are sorted by degree with
  // std::sort (Boost's bfs_rcm_visitor: the same sort on the same sequence, so the same order in
  // every tie). Cuthill-McKee numbers written from the last: the reverse ordering.
  const NodeGraph graph = node_graph(node_count, triangles);
  NodeSearch search(graph);
  const auto by_degree = [&search](std::uint32_t a, std::uint32_t b) { return search.degree(a) < search.degree(b); };
  std::vector<char> reached(node_count, 0), queued(node_count, 0);
  std::vector<std::uint32_t> queue;
  queue.reserve(node_count);
  std::vector<int> new_index(node_count, -1);
  std::size_t numbered = 0;
  for (std::size_t smallest = 0; smallest < node_count; ++smallest) {
    if (reached[smallest]) continue;
    int eccentricity = 0;
    const std::uint32_t far = search.farthest_least_degree(std::uint32_t(smallest), eccentricity);
    for (const std::uint32_t v : search.found()) reached[v] = 1;
    const std::uint32_t first = pseudo_peripheral_node(search, far, eccentricity);
    queue.clear();
    queue.push_back(first);
    queued[first] = 1;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t v = queue[head];
      new_index[v] = static_cast<int>(node_count - 1 - numbered++);
      const std::size_t children = queue.size();
      for (std::uint32_t e = graph.start[v], end = graph.start[v + 1]; e < end; ++e) {
        const std::uint32_t w = graph.targets[e];
        if (!queued[w]) queued[w] = 1, queue.push_back(w);
      }
      std::sort(queue.begin() + std::ptrdiff_t(children), queue.end(), by_degree);
    }
  }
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
