#include "tools/assess/density_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "libcommon/error.hpp"

namespace offsetmesh::assess {

namespace {

// Barycentric weights of p with respect to abc; false for a degenerate triangle.
bool barycentric(Vec2 p, Vec2 a, Vec2 b, Vec2 c, double w[3]) {
  const double total = orient2d(a, b, c);
  if (total == 0) return false;
  w[0] = orient2d(p, b, c) / total;
  w[1] = orient2d(a, p, c) / total;
  w[2] = 1.0 - w[0] - w[1];
  return true;
}

// The point of triangle abc nearest to p, as barycentric weights, and its distance.
double closest_point_weights(Vec2 p, Vec2 a, Vec2 b, Vec2 c, double w[3]) {
  if (barycentric(p, a, b, c, w) && w[0] >= 0 && w[1] >= 0 && w[2] >= 0) return 0.0;
  // Outside: the nearest point lies on one of the three edges.
  const Vec2 v[3] = {a, b, c};
  double best = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const Vec2 s = v[e], t = v[(e + 1) % 3];
    const Vec2 d = t - s;
    const double len_sq = dot(d, d);
    const double u = len_sq > 0 ? std::clamp(dot(p - s, d) / len_sq, 0.0, 1.0) : 0.0;
    const double dist = distance(p, s + d * u);
    if (dist < best) {
      best = dist;
      w[0] = w[1] = w[2] = 0;
      w[e] = 1.0 - u;
      w[(e + 1) % 3] = u;
    }
  }
  return best;
}

}  // namespace

TriangleLocator::TriangleLocator(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles)
    : nodes_(nodes), triangles_(triangles) {
  require(!triangles.empty(), "density transfer: the previous density has no triangles");
  for (const Triangle& t : triangles)
    for (int v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= nodes.size())  // the message built only on failure
        throw InputError("density transfer: a triangle of the previous density refers to node " + std::to_string(v) +
                         ", which does not exist");
      box_.add(nodes[v]);
    }
  // About one triangle per cell.
  const double w = std::max(box_.width(), 1e-300), h = std::max(box_.height(), 1e-300);
  cell_ = std::sqrt(w * h / static_cast<double>(triangles.size()));
  if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = std::max(w, h);
  nx_ = std::clamp(static_cast<int>(std::ceil(w / cell_)), 1, 4096);
  ny_ = std::clamp(static_cast<int>(std::ceil(h / cell_)), 1, 4096);
  cell_ = std::max(w / nx_, h / ny_);

  std::vector<int> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  auto for_cells = [&](const Triangle& t, auto&& visit) {
    BoundingBox tb;
    for (int v : t) tb.add(nodes[v]);
    for (int iy = clamp_y(tb.min.y); iy <= clamp_y(tb.max.y); ++iy)
      for (int ix = clamp_x(tb.min.x); ix <= clamp_x(tb.max.x); ++ix) visit(cell_index(ix, iy));
  };
  for (const Triangle& t : triangles) for_cells(t, [&](int c) { ++count[c + 1]; });
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  cell_offset_ = count;
  cell_triangle_.resize(count.back());
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (std::size_t k = 0; k < triangles.size(); ++k)
    for_cells(triangles[k], [&](int c) { cell_triangle_[fill[c]++] = static_cast<int>(k); });
}

int TriangleLocator::clamp_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - box_.min.x) / cell_)), 0, nx_ - 1);
}
int TriangleLocator::clamp_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - box_.min.y) / cell_)), 0, ny_ - 1);
}

Location TriangleLocator::locate(Vec2 p) const {
  Location best;
  best.distance = std::numeric_limits<double>::infinity();
  const int cx = clamp_x(p.x), cy = clamp_y(p.y);
  const int max_ring = std::max(nx_, ny_);
  for (int ring = 0; ring <= max_ring; ++ring) {
    // The nearest point of any triangle not seen yet lies in a cell of this ring or beyond (a
    // triangle is listed in every cell its box touches), at least (ring - 1) cells from p, also when
    // p is outside the grid and (cx, cy) is the clamped cell.
    if (best.triangle >= 0 && (ring - 1) * cell_ > best.distance) break;
    for (int iy = cy - ring; iy <= cy + ring; ++iy) {
      if (iy < 0 || iy >= ny_) continue;
      const bool edge_row = iy == cy - ring || iy == cy + ring;
      for (int ix = cx - ring; ix <= cx + ring; ix += (edge_row || ring == 0) ? 1 : 2 * ring) {
        if (ix < 0 || ix >= nx_) continue;
        const int c = cell_index(ix, iy);
        for (int a = cell_offset_[c]; a < cell_offset_[c + 1]; ++a) {
          const int k = cell_triangle_[a];
          const Triangle& t = triangles_[k];
          double w[3];
          const Vec2 A = nodes_[t[0]], B = nodes_[t[1]], C = nodes_[t[2]];
          if (barycentric(p, A, B, C, w) && w[0] >= -inside_tolerance && w[1] >= -inside_tolerance &&
              w[2] >= -inside_tolerance) {
            Location inside;
            inside.triangle = k;
            for (int i = 0; i < 3; ++i) inside.weight[i] = std::max(0.0, w[i]);
            const double s = inside.weight[0] + inside.weight[1] + inside.weight[2];
            for (double& wi : inside.weight) wi /= s;
            return inside;
          }
          const double d = closest_point_weights(p, A, B, C, w);
          if (d < best.distance) {
            best.triangle = k;
            best.distance = d;
            std::copy(w, w + 3, best.weight);
          }
        }
      }
    }
  }
  return best;
}

std::vector<double> transfer_density(const DensityField& previous, const std::vector<Vec2>& points) {
  require(previous.h.size() == previous.nodes.size(),
          "density transfer: the previous density has " + std::to_string(previous.h.size()) + " sizes for " +
              std::to_string(previous.nodes.size()) + " nodes");
  const TriangleLocator locator(previous.nodes, previous.triangles);
  std::vector<double> values(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Location at = locator.locate(points[i]);
    const Triangle& t = previous.triangles[at.triangle];
    values[i] = at.weight[0] * previous.h[t[0]] + at.weight[1] * previous.h[t[1]] + at.weight[2] * previous.h[t[2]];
  }
  return values;
}

}  // namespace offsetmesh::assess
