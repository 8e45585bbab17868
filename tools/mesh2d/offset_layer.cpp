#include "tools/mesh2d/offset_layer.hpp"

#include <algorithm>
#include <cmath>

namespace offsetmesh::mesh2d {

namespace {
// Bounds of edge length / h in the staggered height (rows keep their gaps within the snap and
// insert fractions, 0.7-1.5; the bounds only guard a degenerate edge).
constexpr double min_edge_ratio = 0.5;
constexpr double max_edge_ratio = 2.0;
// The edge weight acts from this layer on: the first rows follow the boundary's own spacing and
// are near-perfect there (2r/R 0.999); weighting them too moved the rows in skimage-horse's
// narrow wedges enough to leave a 24.4 degree triangle the quality pass could not lift.
constexpr int first_weighted_layer = 3;
}  // namespace

Vec2 segment_normal(Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len = norm(d);
  if (len == 0) return {0, 0};
  return Vec2{d.y, -d.x} / len;
}

Vec2 node_normal(Vec2 prev, Vec2 cur, Vec2 next) {
  const Vec2 sum = segment_normal(prev, cur) + segment_normal(cur, next);
  const double len = norm(sum);
  if (len > cancelled_normal) return sum / len;
  const Vec2 along = cur - prev;
  const double l = norm(along);
  return l > 0 ? along / l : Vec2{0, 0};
}

Vec2 offset_point(Vec2 origin, Vec2 direction, double factor, const BlendedSize& size, int layer,
                  const DeploymentOptions& options, double* size_out) {
  double h = size.at(origin, layer);
  Vec2 p = origin + direction * (factor * h);
  for (int it = 0; it < options.offset_max_iterations; ++it) {
    const double h_new = size.at(p, layer);
    const bool converged = std::fabs(h_new - h) < options.offset_convergence * h;
    h = h_new;
    p = origin + direction * (factor * h);
    if (converged) break;
  }
  if (size_out) *size_out = h;
  return p;
}

RowLoop offset_loop(const RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options) {
  RowLoop out = offspring_loop(loop);
  const std::size_t n = loop.size();
  if (n == 0) return out;
  if (options.placement == Placement::paper) {
    out.points.clear();
    out.points.reserve(n + 4);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 prev = loop.points[(i + n - 1) % n], cur = loop.points[i], next = loop.points[(i + 1) % n];
      const Vec2 n0 = segment_normal(prev, cur), n1 = segment_normal(cur, next);
      if (norm(n0 + n1) <= cancelled_normal && norm(n0) > 0) {
        // A spike (a slit's end): one point on each side and one beyond the tip, so that the
        // two sides of the slit are offset as well as its end.
        out.points.push_back(offset_point(cur, n0, 1.0, size, layer, options));
        out.points.push_back(offset_point(cur, node_normal(prev, cur, next), 1.0, size, layer, options));
        out.points.push_back(offset_point(cur, n1, 1.0, size, layer, options));
      } else {
        out.points.push_back(offset_point(cur, node_normal(prev, cur, next), 1.0, size, layer, options));
      }
    }
  } else {
    out.points.clear();
    out.points.reserve(n + n / 4);
    const double fan_step = options.staggered_fan_angle_deg * M_PI / 180.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 prev = loop.points[(i + n - 1) % n], a = loop.points[i], b = loop.points[(i + 1) % n];
      // Fan points around a reflex vertex (the normals diverge by phi): without them the gap
      // between the two edge points would be bridged by a chord passing over the vertex itself.
      const Vec2 n0 = segment_normal(prev, a), n1 = segment_normal(a, b);
      if (cross(a - prev, b - a) > 0 || (dot(n0, n1) < 0 && cross(a - prev, b - a) == 0)) {
        double phi = std::atan2(cross(n0, n1), dot(n0, n1));
        if (phi < 0) phi += 2 * M_PI;
        const int k = std::max(0, static_cast<int>(std::floor(phi / fan_step + 0.5)) - 1);
        for (int j = 1; j <= k; ++j) {
          const double t = phi * j / (k + 1);
          const Vec2 dir{n0.x * std::cos(t) - n0.y * std::sin(t), n0.x * std::sin(t) + n0.y * std::cos(t)};
          out.points.push_back(offset_point(a, dir, 1.0, size, layer, options));
        }
      }
      const Vec2 m = (a + b) * 0.5;
      double height = equilateral_height;
      if (options.staggered_edge_weight > 0 && layer >= first_weighted_layer) {
        // sqrt(3)/2 h^(1-w) s^w: the edge's own length s weighs in, so that a row widened or
        // narrowed by the front's curvature is offset closer to the equilateral height over it.
        const double ratio = std::clamp(distance(a, b) / size.at(m, layer), min_edge_ratio, max_edge_ratio);
        height *= std::pow(ratio, options.staggered_edge_weight);
      }
      out.points.push_back(offset_point(m, n1, height, size, layer, options));
    }
  }
  return out;
}

}  // namespace offsetmesh::mesh2d
