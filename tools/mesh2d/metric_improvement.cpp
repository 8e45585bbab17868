#include "tools/mesh2d/metric_improvement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_map>
#include <unordered_set>

namespace offsetmesh::mesh2d {

namespace {

const double quality_scale = 4.0 * std::sqrt(3.0);
// A flip or a move must raise the figure by more than this (relative), so the passes end.
constexpr double min_gain = 1e-9;
// A move keeps the star's smallest q at least min(before, this).
constexpr double move_guard_quality = 0.5;
// A safety bound on the flips of one pass, per triangle. A flip replaces two triangles by two whose
// smaller q (each triangle in M at its own centroid, a function of the triangle alone) is higher,
// so the ascending list of all q rises and no triangulation comes back: a pass ends by itself.
constexpr std::size_t max_flips_per_triangle = 20;

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

Vec2 centroid(Vec2 a, Vec2 b, Vec2 c) { return {(a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0}; }

double squared_metric_length(const Metric& m, Vec2 e) { return m.m11 * e.x * e.x + 2 * m.m12 * e.x * e.y + m.m22 * e.y * e.y; }

double radius_ratio_in_metric(const Metric& m, Vec2 a, Vec2 b, Vec2 c) {
  const Mat2 s = metric_sqrt(m);
  const Vec2 pa = s * a, pb = s * b, pc = s * c;
  const double la = distance(pb, pc), lb = distance(pc, pa), lc = distance(pa, pb);
  const double area = 0.5 * std::fabs(cross(pb - pa, pc - pa));
  const double semi = 0.5 * (la + lb + lc);
  const double denom = semi * la * lb * lc;
  return denom > 0 ? 8 * area * area / denom : 0;
}

struct Flipper {
  std::vector<Vec2>& nodes;
  std::vector<Triangle>& tris;
  const MetricField& metric;
  std::unordered_set<std::uint64_t> constraints;
  std::unordered_map<std::uint64_t, std::array<int, 2>> edges;  // the (up to) two triangles of an edge
  std::vector<double> quality;                                    // own_quality of each triangle

  Flipper(std::vector<Vec2>& n, std::vector<Triangle>& t, const MetricField& m, const std::vector<GroupedEdge>& boundary_edges)
      : nodes(n), tris(t), metric(m) {
    for (const GroupedEdge& e : boundary_edges) constraints.insert(edge_key(e.a, e.b));
    rebuild();
  }

  // q of a triangle in M at its own centroid: a function of the triangle alone.
  double own_quality(Vec2 a, Vec2 b, Vec2 c) const { return metric_triangle_quality(metric.at(centroid(a, b, c)), a, b, c); }

  void rebuild() {
    edges.clear();
    edges.reserve(tris.size() * 2);
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        auto [it, fresh] = edges.try_emplace(edge_key(tris[t][k], tris[t][(k + 1) % 3]), std::array<int, 2>{static_cast<int>(t), -1});
        if (!fresh) it->second[1] = static_cast<int>(t);
      }
  }

  void replace(std::uint64_t key, int old_t, int new_t) {
    auto& slots = edges[key];
    for (int& s : slots)
      if (s == old_t) {
        s = new_t;
        return;
      }
  }

  // The vertex of t opposite edge (u, v), and whether t runs u -> v.
  static int opposite(const Triangle& t, int u, int v, bool& forward) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] == u && t[(k + 1) % 3] == v) {
        forward = true;
        return t[(k + 2) % 3];
      }
      if (t[k] == v && t[(k + 1) % 3] == u) {
        forward = false;
        return t[(k + 2) % 3];
      }
    }
    forward = false;
    return -1;
  }

  // Flips edge `key` when that raises the smaller q of its two triangles (each in M at its own
  // centroid); pushes the quad's edges.
  bool try_flip(std::uint64_t key, std::vector<std::uint64_t>& work) {
    if (constraints.count(key)) return false;
    const auto it = edges.find(key);
    if (it == edges.end() || it->second[1] < 0) return false;
    int t1 = it->second[0], t2 = it->second[1];
    int u = static_cast<int>(key >> 32), v = static_cast<int>(key & 0xffffffffu);
    bool f1 = false, f2 = false;
    int c = opposite(tris[t1], u, v, f1);
    int d = opposite(tris[t2], u, v, f2);
    if (c < 0 || d < 0 || f1 == f2) return false;
    if (!f1) std::swap(t1, t2), std::swap(c, d);  // now t1 = (u, v, c), t2 = (v, u, d)
    const Vec2 pu = nodes[u], pv = nodes[v], pc = nodes[c], pd = nodes[d];
    if (orient2d(pu, pd, pc) <= 0 || orient2d(pd, pv, pc) <= 0) return false;  // not convex
    const double q1 = own_quality(pu, pd, pc), q2 = own_quality(pd, pv, pc);
    if (!(std::min(q1, q2) > std::min(quality[t1], quality[t2]) + min_gain)) return false;
    quality[t1] = q1;
    quality[t2] = q2;
    tris[t1] = {u, d, c};
    tris[t2] = {d, v, c};
    edges.erase(it);
    edges[edge_key(c, d)] = {t1, t2};
    replace(edge_key(d, u), t2, t1);
    replace(edge_key(v, c), t1, t2);
    for (std::uint64_t e : {edge_key(u, d), edge_key(d, v), edge_key(v, c), edge_key(c, u)}) work.push_back(e);
    return true;
  }

  std::size_t flip_all(std::size_t& cap_hits) {
    std::vector<std::uint64_t> work;
    work.reserve(edges.size());
    for (const auto& [key, slots] : edges)
      if (slots[1] >= 0) work.push_back(key);
    std::sort(work.begin(), work.end());  // a deterministic order
    quality.resize(tris.size());  // the nodes may have moved since the last pass
    for (std::size_t t = 0; t < tris.size(); ++t) quality[t] = own_quality(nodes[tris[t][0]], nodes[tris[t][1]], nodes[tris[t][2]]);
    std::size_t flips = 0;
    const std::size_t cap = max_flips_per_triangle * tris.size();
    while (!work.empty() && flips < cap) {
      const std::uint64_t key = work.back();
      work.pop_back();
      if (try_flip(key, work)) ++flips;
    }
    if (!work.empty()) ++cap_hits;  // stopped by the cap, not by running out of edges to try
    return flips;
  }
};

// Star quality of node i at position p: sum and minimum of q over its triangles (M at each
// centroid); min < 0 when a triangle inverts.
void star_quality(const std::vector<Vec2>& nodes, const std::vector<Triangle>& tris, const std::vector<int>& star, int i, Vec2 p,
                  const MetricField& metric, double& sum, double& min) {
  sum = 0;
  min = INFINITY;
  for (int t : star) {
    Vec2 v[3];
    for (int k = 0; k < 3; ++k) v[k] = tris[t][k] == i ? p : nodes[tris[t][k]];
    const double q = metric_triangle_quality(metric.at(centroid(v[0], v[1], v[2])), v[0], v[1], v[2]);
    sum += q;
    min = std::min(min, q);
  }
}

std::size_t smooth_sweep(std::vector<Vec2>& nodes, const std::vector<Triangle>& tris, const std::vector<char>& movable,
                         const MetricField& metric) {
  std::vector<std::vector<int>> stars(nodes.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) stars[tris[t][k]].push_back(static_cast<int>(t));
  const double half_sqrt3 = std::sqrt(3.0) / 2.0;
  std::size_t moves = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!movable[i] || stars[i].empty()) continue;
    const int node = static_cast<int>(i);
    const Vec2 p = nodes[i];
    const Metric m = metric.at(p);
    const Mat2 s = metric_sqrt(m);
    const double det = s.a11 * s.a22 - s.a12 * s.a21;
    const Mat2 s_inv{s.a22 / det, -s.a12 / det, -s.a21 / det, s.a11 / det};
    Vec2 target{0, 0};
    for (int t : stars[i]) {
      int k = 0;
      while (tris[t][k] != node) ++k;
      const Vec2 q1 = nodes[tris[t][(k + 1) % 3]], q2 = nodes[tris[t][(k + 2) % 3]];
      const Vec2 e = s * (q2 - q1);
      target = target + (q1 + q2) * 0.5 + s_inv * (Vec2{-e.y, e.x} * half_sqrt3);
    }
    target = target / static_cast<double>(stars[i].size());
    double sum0, min0;
    star_quality(nodes, tris, stars[i], node, p, metric, sum0, min0);
    for (double step : {1.0, 0.5, 0.25}) {
      const Vec2 candidate = p + (target - p) * step;
      double sum1, min1;
      star_quality(nodes, tris, stars[i], node, candidate, metric, sum1, min1);
      if (min1 > 0 && sum1 > sum0 * (1 + min_gain) && min1 >= std::min(min0, move_guard_quality)) {
        nodes[i] = candidate;
        ++moves;
        break;
      }
    }
  }
  return moves;
}

}  // namespace

double metric_triangle_quality(const Metric& m, Vec2 a, Vec2 b, Vec2 c) {
  const double area = 0.5 * cross(b - a, c - a) * std::sqrt(determinant(m));
  const double sum = squared_metric_length(m, b - a) + squared_metric_length(m, c - b) + squared_metric_length(m, a - c);
  return sum > 0 ? quality_scale * area / sum : 0;
}

MetricQuality compute_metric_quality(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles, const MetricField& metric) {
  MetricQuality r;
  r.triangles = triangles.size();
  if (triangles.empty()) return r;
  r.min_quality = INFINITY;
  r.min_radius_ratio = INFINITY;
  std::unordered_map<std::uint64_t, int> edge_uses;
  for (const Triangle& t : triangles) {
    const Vec2 a = nodes[t[0]], b = nodes[t[1]], c = nodes[t[2]];
    const Metric m = metric.at(centroid(a, b, c));
    const double q = metric_triangle_quality(m, a, b, c), rr = radius_ratio_in_metric(m, a, b, c);
    r.mean_quality += q;
    r.min_quality = std::min(r.min_quality, q);
    r.mean_radius_ratio += rr;
    r.min_radius_ratio = std::min(r.min_radius_ratio, rr);
    for (int k = 0; k < 3; ++k) ++edge_uses[edge_key(t[k], t[(k + 1) % 3])];
  }
  r.mean_quality /= static_cast<double>(triangles.size());
  r.mean_radius_ratio /= static_cast<double>(triangles.size());
  std::size_t interior = 0;
  for (const auto& [key, uses] : edge_uses) {
    if (uses != 2) continue;
    const Vec2 a = nodes[key >> 32], b = nodes[key & 0xffffffffu];
    r.mean_edge_length += metric_length(metric.at((a + b) * 0.5), b - a);
    ++interior;
  }
  if (interior > 0) r.mean_edge_length /= static_cast<double>(interior);
  return r;
}

std::string MetricQuality::summary() const {
  char line[256];
  std::snprintf(line, sizeof line,
                "in the metric: %zu triangles, quality q mean %.3f min %.3f, radius ratio 2r/R mean %.3f min %.3f, "
                "mean interior edge length %.3f",
                triangles, mean_quality, min_quality, mean_radius_ratio, min_radius_ratio, mean_edge_length);
  return line;
}

MetricImprovementStats improve_in_metric(RegionMesh& mesh, const MetricField& metric, const MetricImprovementOptions& options) {
  MetricImprovementStats stats;
  std::vector<char> movable(mesh.nodes.size(), 0);
  for (std::size_t i = 0; i < movable.size(); ++i)
    movable[i] = mesh.origin[i] != NodeOrigin::boundary && mesh.origin[i] != NodeOrigin::fixed;
  if (options.sweeps <= 0) return stats;
  Flipper flipper(mesh.nodes, mesh.triangles, metric, mesh.boundary_edges);
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    stats.flips += flipper.flip_all(stats.flip_cap_hits);
    const std::size_t moves = smooth_sweep(mesh.nodes, mesh.triangles, movable, metric);
    stats.moves += moves;
    if (moves == 0) break;
  }
  stats.flips += flipper.flip_all(stats.flip_cap_hits);
  return stats;
}

}  // namespace offsetmesh::mesh2d
