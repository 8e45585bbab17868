#include "tools/mesh2d/distance_tolerance.hpp"

#include <cmath>

namespace offsetmesh::mesh2d {

namespace {
// Recursion bound for midpoint insertion: 2^30 pieces per gap is far beyond any real mesh, so this
// only guards against a size field that returns a vanishing h.
constexpr int max_bisection_depth = 30;

bool too_close(Vec2 a, Vec2 b, const BlendedSize& size, int layer, double fraction) {
  const double h = size.at((a + b) * 0.5, layer);
  return distance(a, b) < fraction * h;
}

// One forward pass merging runs of close neighbours; returns the number of merges.
std::size_t snap_pass(std::vector<Vec2>& pts, bool closed, const BlendedSize& size, int layer, double fraction) {
  if (pts.size() < 2) return 0;
  std::vector<Vec2> out;
  out.reserve(pts.size());
  std::size_t merges = 0;
  for (const Vec2& p : pts) {
    if (!out.empty() && too_close(out.back(), p, size, layer, fraction)) {
      out.back() = (out.back() + p) * 0.5;
      ++merges;
    } else {
      out.push_back(p);
    }
  }
  if (closed && out.size() >= 2 && too_close(out.back(), out.front(), size, layer, fraction)) {
    out.front() = (out.back() + out.front()) * 0.5;
    out.pop_back();
    ++merges;
  }
  pts.swap(out);
  return merges;
}

void snap_points(std::vector<Vec2>& pts, bool closed, const BlendedSize& size, int layer, const DeploymentOptions& options) {
  // A merged point can come close to its next neighbour; passes repeat until none merges (each
  // pass removes at least one point, and in practice two or three passes suffice).
  for (int pass = 0; pass < 8; ++pass)
    if (snap_pass(pts, closed, size, layer, row_snap_fraction(options)) == 0) break;
}

void bisect(Vec2 a, Vec2 b, const BlendedSize& size, int layer, double fraction, int depth, std::vector<Vec2>& out) {
  const Vec2 m = (a + b) * 0.5;
  if (depth >= max_bisection_depth || distance(a, b) <= fraction * size.at(m, layer)) return;
  bisect(a, m, size, layer, fraction, depth + 1, out);
  out.push_back(m);
  bisect(m, b, size, layer, fraction, depth + 1, out);
}
}  // namespace

void snap_close_points(RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options) {
  snap_points(loop.points, true, size, layer, options);
}

void snap_close_points(std::vector<Vec2>& chain, const BlendedSize& size, int layer, const DeploymentOptions& options) {
  snap_points(chain, false, size, layer, options);
}

void insert_midpoints(RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options) {
  const std::size_t n = loop.size();
  if (n < 2) return;
  std::vector<Vec2> out;
  out.reserve(n + n / 8);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = loop.points[i], b = loop.points[(i + 1) % n];
    out.push_back(a);
    bisect(a, b, size, layer, options.insert_fraction, 0, out);
  }
  loop.points.swap(out);
}

void apply_distance_tolerance(RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options) {
  snap_close_points(loop, size, layer, options);
  insert_midpoints(loop, size, layer, options);
}

}  // namespace offsetmesh::mesh2d
