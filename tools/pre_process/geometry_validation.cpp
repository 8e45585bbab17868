#include "tools/pre_process/geometry_validation.hpp"

#include <algorithm>
#include <unordered_map>
#include <utility>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/pre_process/exact_predicates.hpp"
#include "libcommon/segment_grid.hpp"

namespace offsetmesh::pre_process {

namespace {

std::string segment_text(const SegmentGraph& g, const GraphEdge& e) {
  return format_point(g.points[e.a]) + " - " + format_point(g.points[e.b]);
}

// Vertex `v` lies on the interior of edge `e` (an end point of another edge `other`).
[[noreturn]] void fail_touch(const SegmentGraph& g, int v, const GraphEdge& e, const GraphEdge& other) {
  if (e.entity == other.entity)
    throw InputError(g.path + ": self-intersecting loop: " + g.entity_label(e.entity) + " touches itself at " +
                     format_point(g.points[v]) + ", a vertex lying on its own segment " + segment_text(g, e));
  throw InputError(g.path + ": " + g.entity_label(other.entity) + " touches " + g.entity_label(e.entity) +
                   " at " + format_point(g.points[v]) + " in the interior of the segment " + segment_text(g, e) +
                   " (a T-junction or overlap); boundary pieces may only meet at shared vertices");
}

// Segments e and f cross properly at x.
[[noreturn]] void fail_crossing(const SegmentGraph& g, const GraphEdge& e, const GraphEdge& f, Vec2 x) {
  if (e.entity == f.entity)
    throw InputError(g.path + ": self-intersecting loop: " + g.entity_label(e.entity) + " crosses itself at " +
                     format_point(x) + " (segments " + segment_text(g, e) + " and " + segment_text(g, f) + ")");
  throw InputError(g.path + ": crossing loops: " + g.entity_label(e.entity) + " and " + g.entity_label(f.entity) +
                   " cross at " + format_point(x) + " (segments " + segment_text(g, e) + " and " + segment_text(g, f) +
                   "); boundaries may only meet at shared vertices");
}

// Edges i and j, candidates of the grid: an end point of one on the other's interior (a
// T-junction or collinear overlap) is a split of that edge, or refused by the rules; a proper
// crossing is refused.
void check_pair(const SegmentGraph& graph, const GraphRules& rules, int i, int j, std::vector<std::vector<int>>& splits) {
  const std::vector<Vec2>& P = graph.points;
  auto vertex_on_edge = [&](int v, int edge, int other_edge) {
    if (!rules.split_at_vertices) fail_touch(graph, v, graph.edges[edge], graph.edges[other_edge]);
    splits[edge].push_back(v);
  };
  const GraphEdge& e = graph.edges[i];
  const GraphEdge& f = graph.edges[j];
  const int a = e.a, b = e.b, c = f.a, d = f.b;
  bool touching = false;
  for (int v : {c, d})
    if (v != a && v != b && on_closed_segment(P[v], P[a], P[b])) vertex_on_edge(v, i, j), touching = true;
  for (int v : {a, b})
    if (v != c && v != d && on_closed_segment(P[v], P[c], P[d])) vertex_on_edge(v, j, i), touching = true;
  if (touching || a == c || a == d || b == c || b == d) return;
  const int o1 = orientation_sign(P[a], P[b], P[c]), o2 = orientation_sign(P[a], P[b], P[d]);
  const int o3 = orientation_sign(P[c], P[d], P[a]), o4 = orientation_sign(P[c], P[d], P[b]);
  if (o1 * o2 < 0 && o3 * o4 < 0) {
    const Vec2 r = P[b] - P[a], s = P[d] - P[c];
    const double t = cross(P[c] - P[a], s) / cross(r, s);
    fail_crossing(graph, e, f, P[a] + r * t);
  }
}

// Replaces each split edge by its pieces, in order along it; merges repeated pieces.
void split_edges(SegmentGraph& graph, std::vector<std::vector<int>>& splits) {
  const std::vector<Vec2>& P = graph.points;
  std::vector<GraphEdge> edges;
  std::unordered_map<std::uint64_t, int> seen;
  int n_split = 0;
  auto add = [&](GraphEdge e) {
    const auto lo = static_cast<std::uint64_t>(std::min(e.a, e.b)), hi = static_cast<std::uint64_t>(std::max(e.a, e.b));
    if (seen.emplace((lo << 32) | hi, static_cast<int>(edges.size())).second) edges.push_back(e);
  };
  for (std::size_t i = 0; i < graph.edges.size(); ++i) {
    const GraphEdge& e = graph.edges[i];
    std::vector<int>& s = splits[i];
    if (s.empty()) {
      add(e);
      continue;
    }
    ++n_split;
    const Vec2 origin = P[e.a];
    std::sort(s.begin(), s.end(), [&](int u, int v) { return distance(P[u], origin) < distance(P[v], origin); });
    s.erase(std::unique(s.begin(), s.end()), s.end());
    int from = e.a;
    for (int v : s) {
      add({from, v, e.group, e.entity, e.segment});
      from = v;
    }
    add({from, e.b, e.group, e.entity, e.segment});
  }
  log_verbose(graph.path + ": " + std::to_string(n_split) + " segment(s) split at vertices on their interior");
  graph.edges = std::move(edges);
}

}  // namespace

void check_intersections(SegmentGraph& graph, const GraphRules& rules) {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(graph.edges.size());
  for (const GraphEdge& e : graph.edges) pairs.emplace_back(e.a, e.b);
  const SegmentGrid grid(graph.points, pairs);
  const std::vector<Vec2>& P = graph.points;

  std::vector<std::vector<int>> splits(graph.edges.size());  // vertices on an edge's interior
  grid.for_each_overlapping_pair([&](int i, int j) { check_pair(graph, rules, i, j, splits); });

  // Free vertices on a segment: split there (they must be mesh nodes anyway).
  for (int v : graph.fixed_points)
    grid.for_each_in_box(P[v], P[v], [&](int i) {
      const GraphEdge& e = graph.edges[i];
      if (v != e.a && v != e.b && on_closed_segment(P[v], P[e.a], P[e.b])) splits[i].push_back(v);
    });

  bool any_split = false;
  for (const auto& s : splits) any_split = any_split || !s.empty();
  if (any_split) split_edges(graph, splits);
}

void check_loop_closure(const SegmentGraph& graph, const GraphRules& rules) {
  std::vector<int> degree(graph.points.size(), 0);
  std::vector<std::pair<int, int>> vertex_entity;  // (vertex, entity) per edge end
  vertex_entity.reserve(2 * graph.edges.size());
  for (const GraphEdge& e : graph.edges) {
    ++degree[e.a];
    ++degree[e.b];
    vertex_entity.emplace_back(e.a, e.entity);
    vertex_entity.emplace_back(e.b, e.entity);
  }
  if (!rules.allow_dangling)
    for (const GraphEdge& e : graph.edges)
      for (int v : {e.a, e.b})
        if (degree[v] == 1)
          throw InputError(graph.path + ": open loop: " + graph.entity_label(e.entity) + " ends at " +
                           format_point(graph.points[v]) +
                           " without meeting another segment; close the loop or join it to another boundary");
  // A .poly names every segment on its own; the "same loop twice through a point" check is for
  // native loops only.
  if (rules.allow_dangling) return;
  std::sort(vertex_entity.begin(), vertex_entity.end());
  for (std::size_t k = 0; k < vertex_entity.size();) {
    std::size_t m = k;
    while (m < vertex_entity.size() && vertex_entity[m] == vertex_entity[k]) ++m;
    if (m - k > 2)
      throw InputError(graph.path + ": self-intersecting loop: " + graph.entity_label(vertex_entity[k].second) +
                       " passes more than once through " + format_point(graph.points[vertex_entity[k].first]) +
                       " (a duplicate point); a loop must be simple");
    k = m;
  }
}

}  // namespace offsetmesh::pre_process
