// An independent, brute-force check of the local feature size of a discretised boundary (test
// only, O(segments^2)): for every segment s of length L, every segment t whose closest point q is
// nearer than G L to s's midpoint m (G = gap_spacings, data_input's --gap-spacings) must be
// reachable from m along the boundary within path_ratio * |m q| (the same feature bending);
// otherwise the gap m-q is less than G spacings wide. Segments at the spacing floor (wedges: 0.1 h0,
// whose sides are joined within path_ratio * G h0, data_input's search cutoff; separate features:
// 0.01 h0) are exempt.
#pragma once

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>
#include <unordered_map>
#include <vector>

#include "formats/geometry_file.hpp"
#include "tools/data_input/feature_size.hpp"

namespace offsetmesh::data_input::test {

struct GapViolation {
  int segment = 0;
  double length = 0, gap = 0;
};

inline std::vector<GapViolation> find_gap_violations(const GeometryFile& g,
                                                     double gap_spacings = FeatureSizeOptions{}.gap_spacings,
                                                     double path_ratio = 2.5) {
  const std::size_t n = g.points.size();
  std::vector<std::vector<std::pair<int, double>>> adjacency(n);
  for (const auto& s : g.segments) {
    const double len = distance(g.points[s.a], g.points[s.b]);
    adjacency[s.a].push_back({s.b, len});
    adjacency[s.b].push_back({s.a, len});
  }
  auto dijkstra = [&](int source, double cutoff) {
    std::unordered_map<int, double> dist{{source, 0.0}};
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    queue.push({0, source});
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist[u]) continue;
      for (const auto& [w, len] : adjacency[u]) {
        const double nd = d + len;
        if (nd > cutoff) continue;
        const auto it = dist.find(w);
        if (it == dist.end() || nd < it->second) {
          dist[w] = nd;
          queue.push({nd, w});
        }
      }
    }
    return dist;
  };
  // Segments that meet another at one end at less than this angle: data_input lets one segment
  // span the tip of such a wedge (FeatureSizeOptions::wedge_tip_angle_deg), so those are exempt.
  constexpr double wedge_tip_deg = 40.0;
  std::vector<std::vector<int>> at_point(n);
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    at_point[g.segments[k].a].push_back(int(k));
    at_point[g.segments[k].b].push_back(int(k));
  }
  std::vector<bool> tip_segment(g.segments.size(), false);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t i = 0; i < at_point[p].size(); ++i)
      for (std::size_t j = i + 1; j < at_point[p].size(); ++j) {
        auto other = [&](int k) { return g.segments[k].a == int(p) ? g.segments[k].b : g.segments[k].a; };
        const Vec2 u = g.points[other(at_point[p][i])] - g.points[p], w = g.points[other(at_point[p][j])] - g.points[p];
        if (std::atan2(std::fabs(cross(u, w)), dot(u, w)) < wedge_tip_deg * 3.14159265358979323846 / 180)
          tip_segment[at_point[p][i]] = tip_segment[at_point[p][j]] = true;
      }
  std::vector<GapViolation> violations;
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    const auto& s = g.segments[i];
    if (tip_segment[i]) continue;
    const Vec2 a = g.points[s.a], b = g.points[s.b], m = (a + b) * 0.5;
    const double len = distance(a, b);
    const double wedge_floor = 0.1 * g.h0 * 1.05, gap_floor = 0.01 * g.h0 * 1.05;
    if (len <= gap_floor) continue;
    std::unordered_map<int, double> from_a, from_b;
    bool searched = false;
    for (std::size_t j = 0; j < g.segments.size(); ++j) {
      if (j == i) continue;
      const auto& t = g.segments[j];
      const Vec2 c = g.points[t.a], d = g.points[t.b];
      const double gap = point_segment_distance(m, c, d);
      if (!(gap < gap_spacings * len * (1 - 1e-6))) continue;
      if (!searched) {
        // As data_input: sides joined within path_ratio * G h0 are one feature (the wedge floor).
        const double cutoff = path_ratio * gap_spacings * g.h0;
        from_a = dijkstra(s.a, cutoff);
        from_b = dijkstra(s.b, cutoff);
        searched = true;
      }
      // The closest point q on t and the path m -> q through the ends of s and t.
      const Vec2 cd = d - c;
      const double tq = std::clamp(dot(m - c, cd) / dot(cd, cd), 0.0, 1.0);
      const Vec2 q = c + cd * tq;
      double path = INFINITY;
      for (const auto* from : {&from_a, &from_b})
        for (const int e : {t.a, t.b}) {
          const auto it = from->find(e);
          if (it != from->end()) path = std::min(path, 0.5 * len + it->second + distance(g.points[e], q));
        }
      if (path <= path_ratio * gap * (1 + 1e-9)) continue;
      if (path <= path_ratio * gap_spacings * g.h0 && len <= wedge_floor) continue;
      violations.push_back({int(i), len, gap});
    }
  }
  return violations;
}

}  // namespace offsetmesh::data_input::test
