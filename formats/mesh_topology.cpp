#include "formats/mesh_topology.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "formats/json_io.hpp"
#include "libcommon/number_text.hpp"

namespace offsetmesh::format_io {

namespace {

std::string edge_text(const std::vector<Vec2>& nodes, int a, int b) {
  return "(" + std::to_string(a) + ", " + std::to_string(b) + ") from " + point_text(nodes[std::size_t(a)], 9) + " to " +
         point_text(nodes[std::size_t(b)], 9);
}

// One use of the edge {u, v} (u < v) by a triangle: the other node, the triangle, whether the
// triangle runs u -> v (8 bytes: the triangle and the direction share one word).
struct EdgeUse {
  int other;
  std::uint32_t code;  // 2 * triangle + (runs u -> v)
  int triangle() const { return int(code >> 1); }
  bool forward() const { return (code & 1U) != 0; }
};

// Signed twice-area, and whether its sign is certain (Shewchuk's orient2d error bound).
bool surely_clockwise(Vec2 a, Vec2 b, Vec2 c, double& det) {
  const double left = (b.x - a.x) * (c.y - a.y), right = (b.y - a.y) * (c.x - a.x);
  det = left - right;
  const double bound = 3.3306690738754716e-16 * (std::fabs(left) + std::fabs(right));
  return det < -bound;
}

void check_orientation(const std::string& file, const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles) {
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    double det = 0;
    if (surely_clockwise(nodes[std::size_t(t[0])], nodes[std::size_t(t[1])], nodes[std::size_t(t[2])], det)) {
      char area[32];
      std::snprintf(area, sizeof area, "%.3g", 0.5 * det);
      fail(file, item("triangles", i), "is clockwise (signed area " + std::string(area) + ", nodes " +
                                           std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) +
                                           " at " + point_text(nodes[std::size_t(t[0])], 9) + "); triangles are counter-clockwise");
    }
  }
}

// The uses of each edge, bucketed by its smaller node (a counting sort), then sorted by the other
// node within the bucket (a few entries: insertion sort). Bucket u is uses[start[u], start[u + 1]).
struct EdgeUses {
  std::vector<std::size_t> start;
  std::vector<EdgeUse> uses;
};

EdgeUses edge_uses(std::size_t n, const std::vector<Triangle>& triangles) {
  if (triangles.size() > std::size_t(std::numeric_limits<std::uint32_t>::max() / 2))
    throw InputError("check_mesh_topology: " + std::to_string(triangles.size()) + " triangles, more than 2^31");
  EdgeUses e;
  e.start.assign(n + 1, 0);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) ++e.start[std::size_t(std::min(t[k], t[(k + 1) % 3])) + 1];
  for (std::size_t i = 0; i < n; ++i) e.start[i + 1] += e.start[i];
  e.uses.resize(e.start[n]);
  // Filled through start[u] itself, which then holds the end of bucket u (the start of u + 1):
  // shifted back by one bucket afterwards.
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      e.uses[e.start[std::size_t(std::min(a, b))]++] = {std::max(a, b), std::uint32_t(2 * i + (a < b ? 1 : 0))};
    }
  }
  for (std::size_t u = n; u > 0; --u) e.start[u] = e.start[u - 1];
  e.start[0] = 0;
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t j = e.start[u] + 1; j < e.start[u + 1]; ++j)
      for (std::size_t k = j; k > e.start[u] && e.uses[k - 1].other > e.uses[k].other; --k) std::swap(e.uses[k - 1], e.uses[k]);
  return e;
}

// One edge (u, v), used by uses[j, k): at most two uses, in opposite directions, of two triangles.
void check_edge_run(const std::string& file, const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                    const std::vector<EdgeUse>& uses, std::size_t u, std::size_t j, std::size_t k) {
  const int v = uses[j].other;
  // The same triangle twice: two uses of the edge with the same third node.
  auto third = [&](std::size_t use) {
    const Triangle& t = triangles[std::size_t(uses[use].triangle())];
    return (long long)t[0] + t[1] + t[2] - (long long)u - v;
  };
  for (std::size_t a = j; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b)
      if (third(a) == third(b)) {
        const std::size_t first = std::size_t(std::min(uses[a].triangle(), uses[b].triangle()));
        const std::size_t second = std::size_t(std::max(uses[a].triangle(), uses[b].triangle()));
        const Triangle& t = triangles[second];
        fail(file, item("triangles", second),
             "repeats triangles[" + std::to_string(first) + "] (nodes " + std::to_string(t[0]) + ", " +
                 std::to_string(t[1]) + ", " + std::to_string(t[2]) + " at " + point_text(nodes[std::size_t(t[0])], 9) + ")");
      }
  if (k - j > 2)
    fail(file, item("triangles", std::size_t(uses[j + 2].triangle())),
         "edge " + edge_text(nodes, int(u), v) + " is on " + std::to_string(k - j) + " triangles (also triangles[" +
             std::to_string(uses[j].triangle()) + "] and [" + std::to_string(uses[j + 1].triangle()) +
             "]): triangles overlap there");
  if (k - j == 2 && uses[j].forward() == uses[j + 1].forward())
    fail(file, item("triangles", std::size_t(uses[j + 1].triangle())),
         "overlaps triangles[" + std::to_string(uses[j].triangle()) + "]: both run edge " + edge_text(nodes, int(u), v) +
             " the same way");
}

// Calls f(u, j, k) for each run uses[j, k) of one edge (u, uses[j].other).
template <class F>
void for_each_edge_run(const EdgeUses& e, F&& f) {
  for (std::size_t u = 0; u + 1 < e.start.size(); ++u) {
    for (std::size_t j = e.start[u]; j < e.start[u + 1];) {
      std::size_t k = j + 1;
      while (k < e.start[u + 1] && e.uses[k].other == e.uses[j].other) ++k;
      f(u, j, k);
      j = k;
    }
  }
}

// Listed boundary edges: each an edge of a triangle. Returns `listed`, marking the first use of
// each listed edge.
std::vector<char> check_listed_edges(const std::string& file, const std::vector<Vec2>& nodes, const EdgeUses& e,
                                     const std::vector<GroupedEdge>& boundary_edges, TopologyRules rules) {
  std::vector<char> listed(e.uses.size(), 0);
  for (std::size_t i = 0; i < boundary_edges.size(); ++i) {
    const GroupedEdge& edge = boundary_edges[i];
    const int u = std::min(edge.a, edge.b), v = std::max(edge.a, edge.b);
    std::size_t j = e.start[std::size_t(u)];
    while (j < e.start[std::size_t(u) + 1] && e.uses[j].other != v) ++j;
    if (j == e.start[std::size_t(u) + 1])
      fail(file, item("boundary_edges", i), "edge " + edge_text(nodes, edge.a, edge.b) + " (group " +
                                                std::to_string(edge.group) + ") is not an edge of any triangle");
    if (listed[j] && rules.edges_listed_once)
      fail(file, item("boundary_edges", i), "edge " + edge_text(nodes, edge.a, edge.b) + " is listed twice");
    listed[j] = 1;
  }
  return listed;
}

}  // namespace

void check_mesh_topology(const std::string& file, const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                         const std::vector<GroupedEdge>& boundary_edges, TopologyRules rules) {
  check_orientation(file, nodes, triangles);
  const EdgeUses e = edge_uses(nodes.size(), triangles);
  for_each_edge_run(e, [&](std::size_t u, std::size_t j, std::size_t k) {
    check_edge_run(file, nodes, triangles, e.uses, u, j, k);
  });
  const std::vector<char> listed = check_listed_edges(file, nodes, e, boundary_edges, rules);
  // Border edges (one triangle): each listed.
  for_each_edge_run(e, [&](std::size_t u, std::size_t j, std::size_t k) {
    if (k - j == 1 && !listed[j])
      fail(file, "boundary_edges",
           "the border edge " + edge_text(nodes, int(u), e.uses[j].other) + " of triangles[" +
               std::to_string(e.uses[j].triangle()) + "] is not listed (every edge on one triangle only is a boundary edge)");
  });
}

}  // namespace offsetmesh::format_io
