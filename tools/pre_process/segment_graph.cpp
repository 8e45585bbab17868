#include "tools/pre_process/segment_graph.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/pre_process/exact_predicates.hpp"
#include "tools/pre_process/geometry_validation.hpp"

namespace offsetmesh::pre_process {

namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

// Maps each point to the smallest index with bit-identical coordinates (exact merge, no tolerance:
// data_input already snapped shared vertices).
std::vector<int> merge_coincident(const std::vector<Vec2>& points) {
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    if (points[i].x != points[j].x) return points[i].x < points[j].x;
    if (points[i].y != points[j].y) return points[i].y < points[j].y;
    return i < j;
  });
  std::vector<int> rep(points.size());
  for (std::size_t k = 0; k < order.size();) {
    std::size_t m = k;
    while (m < order.size() && points[order[m]] == points[order[k]]) rep[order[m++]] = order[k];
    k = m;
  }
  return rep;
}

// Convex hull, counter-clockwise, keeping the points that lie on hull edges (monotone chain that
// pops only on strict right turns). Input: distinct points.
std::vector<int> convex_hull_with_collinear(const std::vector<Vec2>& points, std::vector<int> ids) {
  std::sort(ids.begin(), ids.end(), [&](int i, int j) {
    return points[i].x != points[j].x ? points[i].x < points[j].x : points[i].y < points[j].y;
  });
  if (ids.size() < 3) return {};
  std::vector<int> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = hull.size();
    for (int id : ids) {
      while (hull.size() >= start + 2 &&
             orientation_sign(points[hull[hull.size() - 2]], points[hull.back()], points[id]) < 0)
        hull.pop_back();
      hull.push_back(id);
    }
    hull.pop_back();  // the last point starts the other chain
    std::reverse(ids.begin(), ids.end());
  }
  return hull;
}

}  // namespace

GraphRules rules_for_source(const std::string& source) {
  std::string lower = source;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  GraphRules rules;
  if (lower.size() >= 5 && lower.compare(lower.size() - 5, 5, ".poly") == 0) {
    rules.split_at_vertices = true;
    rules.merge_duplicate_segments = true;
    rules.allow_dangling = true;
  }
  return rules;
}

std::string format_point(Vec2 p) {
  std::ostringstream s;
  s.precision(12);
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

std::string SegmentGraph::entity_label(int entity) const {
  if (entity >= 0 && entity < static_cast<int>(entities.size()) && !entities[entity].empty())
    return "entity " + entities[entity];
  return "entity #" + std::to_string(entity);
}

namespace {

using EdgeIndex = std::unordered_map<std::uint64_t, int>;  // edge_key(a, b) -> index in graph.edges

// Basic sanity of indices and coordinates.
void check_indices(const GeometryFile& geometry, const std::string& path, const SegmentGraph& graph) {
  const int n_points = static_cast<int>(geometry.points.size());
  for (int i = 0; i < n_points; ++i)
    require(std::isfinite(geometry.points[i].x) && std::isfinite(geometry.points[i].y),
            path + ": points[" + std::to_string(i) + "] has a non-finite coordinate");
  require(geometry.spacing.empty() || static_cast<int>(geometry.spacing.size()) == n_points,
          path + ": spacing has " + std::to_string(geometry.spacing.size()) + " values for " +
              std::to_string(n_points) + " points; give one spacing per point");
  for (std::size_t s = 0; s < geometry.segments.size(); ++s) {
    const GeometrySegment& seg = geometry.segments[s];
    require(seg.a >= 0 && seg.a < n_points && seg.b >= 0 && seg.b < n_points,
            path + ": segments[" + std::to_string(s) + "] (" + graph.entity_label(seg.entity) +
                ") refers to a point index outside 0.." + std::to_string(n_points - 1));
  }
  for (int f : geometry.fixed_points)
    require(f >= 0 && f < n_points, path + ": fixed point index " + std::to_string(f) + " is outside 0.." +
                                        std::to_string(n_points - 1));
}

// Edges between the merged points; zero-length segments are refused, duplicate ones merged or
// refused by the rules.
EdgeIndex add_edges(const GeometryFile& geometry, const std::string& path, const GraphRules& rules, SegmentGraph& graph) {
  EdgeIndex edge_of_key;
  for (std::size_t s = 0; s < geometry.segments.size(); ++s) {
    const GeometrySegment& seg = geometry.segments[s];
    const int a = graph.representative[seg.a], b = graph.representative[seg.b];
    const Vec2 p = geometry.points[seg.a];
    if (a == b) {
      if (seg.a == seg.b)
        throw InputError(path + ": zero-length segment in " + graph.entity_label(seg.entity) + " at " +
                         format_point(p) + " (segments[" + std::to_string(s) + "] joins point " +
                         std::to_string(seg.a) + " to itself)");
      throw InputError(path + ": duplicate point in " + graph.entity_label(seg.entity) + ": points " +
                       std::to_string(seg.a) + " and " + std::to_string(seg.b) + " coincide at " +
                       format_point(p) + ", giving a zero-length segment; remove the repeated vertex");
    }
    const auto [it, inserted] = edge_of_key.emplace(edge_key(a, b), static_cast<int>(graph.edges.size()));
    if (!inserted) {
      const GraphEdge& first = graph.edges[it->second];
      if (rules.merge_duplicate_segments) {
        log_verbose(path + ": duplicate segment " + format_point(p) + " - " +
                    format_point(geometry.points[seg.b]) + " merged");
        continue;
      }
      throw InputError(path + ": duplicate segment from " + format_point(p) + " to " +
                       format_point(geometry.points[seg.b]) + " in " + graph.entity_label(seg.entity) +
                       (first.entity == seg.entity ? "" : " and " + graph.entity_label(first.entity)) +
                       "; each boundary piece must be given once");
    }
    graph.edges.push_back({a, b, seg.group, seg.entity, static_cast<int>(s)});
  }
  return edge_of_key;
}

// Fixed points that are not already segment end points; returns which points are on an edge
// or fixed.
std::vector<char> add_fixed_points(const GeometryFile& geometry, SegmentGraph& graph) {
  std::vector<char> on_edge(geometry.points.size(), 0);
  for (const GraphEdge& e : graph.edges) on_edge[e.a] = on_edge[e.b] = 1;
  for (int f : geometry.fixed_points) {
    const int r = graph.representative[f];
    if (!on_edge[r]) {
      on_edge[r] = 1;
      graph.fixed_points.push_back(r);
    }
  }
  return on_edge;
}

// A fixed point on a segment split it (check_intersections) and stops being a free vertex.
void drop_split_fixed_points(SegmentGraph& graph) {
  std::vector<char> endpoint(graph.points.size(), 0);
  for (const GraphEdge& e : graph.edges) endpoint[e.a] = endpoint[e.b] = 1;
  std::erase_if(graph.fixed_points, [&](int f) { return endpoint[f] != 0; });
}

// Convex hull (Triangle's -c): hull edges not already segments become boundary segments.
void add_convex_hull(const std::string& path, const std::vector<char>& on_edge, EdgeIndex& edge_of_key,
                     SegmentGraph& graph) {
  std::vector<int> used;
  for (int i = 0; i < static_cast<int>(on_edge.size()); ++i)
    if (on_edge[i]) used.push_back(i);
  const std::vector<int> hull = convex_hull_with_collinear(graph.points, used);
  std::vector<Vec2> hull_points;
  for (int h : hull) hull_points.push_back(graph.points[h]);
  if (hull.size() < 3 || signed_area(hull_points) <= 0) {
    log_warning(path + ": convex_hull is set but the points are collinear; no hull added");
    return;
  }
  int hull_group = 1;
  for (const BoundaryGroup& g : graph.groups) hull_group = std::max(hull_group, g.id + 1);
  const int hull_entity = static_cast<int>(graph.entities.size());
  bool added = false;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const int a = hull[i], b = hull[(i + 1) % hull.size()];
    if (edge_of_key.count(edge_key(a, b))) continue;
    edge_of_key.emplace(edge_key(a, b), static_cast<int>(graph.edges.size()));
    graph.edges.push_back({a, b, hull_group, hull_entity, -1});
    added = true;
  }
  if (added) {
    graph.entities.push_back("'convex hull'");
    graph.groups.push_back({hull_group, "convex_hull"});
  }
}

}  // namespace

SegmentGraph build_segment_graph(const GeometryFile& geometry, const std::string& path) {
  const GraphRules rules = rules_for_source(geometry.source);
  SegmentGraph graph;
  graph.path = path;
  graph.points = geometry.points;
  graph.entities = geometry.entities;
  graph.groups = geometry.groups;
  check_indices(geometry, path, graph);                                   // 1. indices and coordinates
  graph.representative = merge_coincident(geometry.points);               // 2. merged points, edges
  EdgeIndex edge_of_key = add_edges(geometry, path, rules, graph);
  const std::vector<char> on_edge = add_fixed_points(geometry, graph);    // 3. free fixed points
  // 4. Crossings, overlaps, T-junctions (splitting for .poly).
  check_intersections(graph, rules);
  drop_split_fixed_points(graph);
  if (geometry.convex_hull) add_convex_hull(path, on_edge, edge_of_key, graph);  // 5. convex hull
  check_loop_closure(graph, rules);
  return graph;
}

}  // namespace offsetmesh::pre_process
