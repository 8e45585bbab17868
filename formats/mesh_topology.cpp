#include "formats/mesh_topology.hpp"

#include <algorithm>
#include <cmath>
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
// triangle runs u -> v.
struct EdgeUse {
  int other;
  int triangle;
  bool forward;
};

// Signed twice-area, and whether its sign is certain (Shewchuk's orient2d error bound).
bool surely_clockwise(Vec2 a, Vec2 b, Vec2 c, double& det) {
  const double left = (b.x - a.x) * (c.y - a.y), right = (b.y - a.y) * (c.x - a.x);
  det = left - right;
  const double bound = 3.3306690738754716e-16 * (std::fabs(left) + std::fabs(right));
  return det < -bound;
}

}  // namespace

void check_mesh_topology(const std::string& file, const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                         const std::vector<GroupedEdge>& boundary_edges, TopologyRules rules) {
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
  // The uses of each edge, bucketed by its smaller node (a counting sort), then sorted by the other
  // node within the bucket (a few entries: insertion sort).
  const std::size_t n = nodes.size();
  std::vector<std::size_t> start(n + 1, 0);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) ++start[std::size_t(std::min(t[k], t[(k + 1) % 3])) + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<EdgeUse> uses(start[n]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const Triangle& t = triangles[i];
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        uses[fill[std::size_t(std::min(a, b))]++] = {std::max(a, b), int(i), a < b};
      }
    }
  }
  for (std::size_t u = 0; u < n; ++u)
    for (std::size_t j = start[u] + 1; j < start[u + 1]; ++j)
      for (std::size_t k = j; k > start[u] && uses[k - 1].other > uses[k].other; --k) std::swap(uses[k - 1], uses[k]);
  // Runs of one edge: at most two uses, in opposite directions.
  for (std::size_t u = 0; u < n; ++u) {
    for (std::size_t j = start[u]; j < start[u + 1];) {
      std::size_t k = j + 1;
      while (k < start[u + 1] && uses[k].other == uses[j].other) ++k;
      const int v = uses[j].other;
      // The same triangle twice: two uses of the edge with the same third node.
      auto third = [&](std::size_t use) {
        const Triangle& t = triangles[std::size_t(uses[use].triangle)];
        return (long long)t[0] + t[1] + t[2] - (long long)u - v;
      };
      for (std::size_t a = j; a < k; ++a)
        for (std::size_t b = a + 1; b < k; ++b)
          if (third(a) == third(b)) {
            const std::size_t first = std::size_t(std::min(uses[a].triangle, uses[b].triangle));
            const std::size_t second = std::size_t(std::max(uses[a].triangle, uses[b].triangle));
            const Triangle& t = triangles[second];
            fail(file, item("triangles", second),
                 "repeats triangles[" + std::to_string(first) + "] (nodes " + std::to_string(t[0]) + ", " +
                     std::to_string(t[1]) + ", " + std::to_string(t[2]) + " at " + point_text(nodes[std::size_t(t[0])], 9) + ")");
          }
      if (k - j > 2)
        fail(file, item("triangles", std::size_t(uses[j + 2].triangle)),
             "edge " + edge_text(nodes, int(u), v) + " is on " + std::to_string(k - j) + " triangles (also triangles[" +
                 std::to_string(uses[j].triangle) + "] and [" + std::to_string(uses[j + 1].triangle) +
                 "]): triangles overlap there");
      if (k - j == 2 && uses[j].forward == uses[j + 1].forward)
        fail(file, item("triangles", std::size_t(uses[j + 1].triangle)),
             "overlaps triangles[" + std::to_string(uses[j].triangle) + "]: both run edge " + edge_text(nodes, int(u), v) +
                 " the same way");
      j = k;
    }
  }
  // Listed boundary edges: each an edge of a triangle. `listed` marks the first use of the edge.
  std::vector<char> listed(uses.size(), 0);
  for (std::size_t i = 0; i < boundary_edges.size(); ++i) {
    const GroupedEdge& e = boundary_edges[i];
    const int u = std::min(e.a, e.b), v = std::max(e.a, e.b);
    std::size_t j = start[std::size_t(u)];
    while (j < start[std::size_t(u) + 1] && uses[j].other != v) ++j;
    if (j == start[std::size_t(u) + 1])
      fail(file, item("boundary_edges", i), "edge " + edge_text(nodes, e.a, e.b) + " (group " + std::to_string(e.group) +
                                                ") is not an edge of any triangle");
    if (listed[j] && rules.edges_listed_once)
      fail(file, item("boundary_edges", i), "edge " + edge_text(nodes, e.a, e.b) + " is listed twice");
    listed[j] = 1;
  }
  // Border edges (one triangle): each listed.
  for (std::size_t u = 0; u < n; ++u) {
    for (std::size_t j = start[u]; j < start[u + 1];) {
      std::size_t k = j + 1;
      while (k < start[u + 1] && uses[k].other == uses[j].other) ++k;
      if (k - j == 1 && !listed[j])
        fail(file, "boundary_edges",
             "the border edge " + edge_text(nodes, int(u), uses[j].other) + " of triangles[" +
                 std::to_string(uses[j].triangle) + "] is not listed (every edge on one triangle only is a boundary edge)");
      j = k;
    }
  }
}

}  // namespace offsetmesh::format_io
