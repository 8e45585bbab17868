#include "tools/mesh2d/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace offsetmesh::mesh2d {

namespace {
constexpr double edge_histogram_max_ratio = 2.5;

double max_angle_deg(Vec2 a, Vec2 b, Vec2 c) {
  auto angle = [](Vec2 p, Vec2 q, Vec2 r) { return std::atan2(std::fabs(cross(q - p, r - p)), dot(q - p, r - p)); };
  return std::max({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180.0 / M_PI;
}
}  // namespace

MeshQuality compute_mesh_quality(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                                 const std::function<double(Vec2)>& size) {
  MeshQuality q;
  q.nodes = nodes.size();
  q.triangles = triangles.size();
  if (triangles.empty()) return q;
  q.min_angle_deg = 180;
  q.min_radius_ratio = 1;
  double rr_sum = 0;
  std::vector<std::uint64_t> edges;
  edges.reserve(triangles.size() * 3);
  for (const Triangle& t : triangles) {
    const Vec2 a = nodes[t[0]], b = nodes[t[1]], c = nodes[t[2]];
    const double rr = radius_ratio(a, b, c), ang = min_angle_deg(a, b, c);
    rr_sum += rr;
    q.min_radius_ratio = std::min(q.min_radius_ratio, rr);
    q.min_angle_deg = std::min(q.min_angle_deg, ang);
    q.max_angle_deg = std::max(q.max_angle_deg, max_angle_deg(a, b, c));
    q.area += 0.5 * orient2d(a, b, c);
    ++q.radius_ratio_histogram[std::min<std::size_t>(9, static_cast<std::size_t>(rr * 10))];
    ++q.min_angle_histogram[std::min<std::size_t>(5, static_cast<std::size_t>(ang / 10))];
    for (int e = 0; e < 3; ++e) {
      std::uint32_t u = t[e], v = t[(e + 1) % 3];
      if (u > v) std::swap(u, v);
      edges.push_back((static_cast<std::uint64_t>(u) << 32) | v);
    }
  }
  q.mean_radius_ratio = rr_sum / triangles.size();
  std::sort(edges.begin(), edges.end());
  std::size_t in_band = 0;
  double ratio_sum = 0;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    ++q.edges;
    if (j - i >= 2) {
      ++q.interior_edges;
      if (size) {
        const Vec2 a = nodes[edges[i] >> 32], b = nodes[edges[i] & 0xffffffffu];
        const double ratio = distance(a, b) / size((a + b) * 0.5);
        ratio_sum += ratio;
        if (ratio >= edge_ratio_low && ratio <= edge_ratio_high) ++in_band;
        ++q.edge_ratio_histogram[std::min<std::size_t>(9, static_cast<std::size_t>(ratio / edge_histogram_max_ratio * 10))];
      }
    }
    i = j;
  }
  if (size && q.interior_edges > 0) {
    q.edge_share_in_band = static_cast<double>(in_band) / q.interior_edges;
    q.mean_edge_ratio = ratio_sum / q.interior_edges;
  }
  return q;
}

std::string MeshQuality::summary() const {
  char line[256];
  std::snprintf(line, sizeof line, "%zu nodes, %zu triangles, min angle %.2f deg, mean radius ratio %.4f", nodes,
                triangles, min_angle_deg, mean_radius_ratio);
  std::string s = line;
  if (edge_share_in_band >= 0) {
    std::snprintf(line, sizeof line, ", %.1f%% of interior edges within [%.2f, %.2f] h", 100 * edge_share_in_band,
                  edge_ratio_low, edge_ratio_high);
    s += line;
  }
  return s;
}

}  // namespace offsetmesh::mesh2d
