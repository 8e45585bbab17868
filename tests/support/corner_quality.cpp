#include "tests/support/corner_quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::test {

namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

}  // namespace

CornerQuality quality_outside_sharp_corners(const Grid& g, double sharp_corner_deg) {
  CornerQuality q;
  const std::size_t n = g.triangles.size();
  if (n == 0) return q;
  std::vector<std::array<double, 3>> angle(n);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = g.nodes[g.triangles[t][k]];
      const Vec2 u = g.nodes[g.triangles[t][(k + 1) % 3]] - p, w = g.nodes[g.triangles[t][(k + 2) % 3]] - p;
      angle[t][k] = std::atan2(std::fabs(cross(u, w)), dot(u, w)) * 180.0 / M_PI;
    }
  std::unordered_set<std::uint64_t> constrained;
  for (const auto& e : g.boundary_edges) constrained.insert(edge_key(e.a, e.b));
  // Union-find over the 3n triangle corners: the two corners at a node on either side of an
  // unconstrained edge belong to one sector.
  std::vector<std::size_t> parent(3 * n);
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto corner = [&](std::size_t t, int node) {
    for (int k = 0; k < 3; ++k)
      if (g.triangles[t][k] == node) return 3 * t + std::size_t(k);
    return 3 * t;
  };
  std::unordered_map<std::uint64_t, std::size_t> first_triangle;  // an unconstrained edge's first triangle
  first_triangle.reserve(3 * n / 2 + 1);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = g.triangles[t][k], b = g.triangles[t][(k + 1) % 3];
      const std::uint64_t key = edge_key(a, b);
      if (constrained.count(key)) continue;
      const auto [it, fresh] = first_triangle.emplace(key, t);
      if (fresh) continue;
      for (const int node : {a, b}) parent[find(corner(t, node))] = find(corner(it->second, node));
    }
  std::vector<double> sector(3 * n, 0.0);
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) sector[find(3 * t + std::size_t(k))] += angle[t][k];
  double sum = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = g.triangles[t];
    sum += radius_ratio(g.nodes[tri[0]], g.nodes[tri[1]], g.nodes[tri[2]]);
    bool sharp = false;
    for (int k = 0; k < 3; ++k) sharp = sharp || sector[find(3 * t + std::size_t(k))] < sharp_corner_deg;
    if (sharp) {
      ++q.excluded_triangles;
      continue;
    }
    q.min_angle_deg = std::min(q.min_angle_deg, *std::min_element(angle[t].begin(), angle[t].end()));
  }
  q.mean_radius_ratio = sum / double(n);
  return q;
}

}  // namespace offsetmesh::test
