// Angle tolerance checking (section 2.5): sharp corners of the new layer.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d {

// Interior angle at b of the path a -> b -> c, measured on the unmeshed (right-hand) side, in
// degrees in [0, 360): 90 at a corner of a clockwise square, 270 at a corner of a square hole.
double interior_angle_deg(Vec2 a, Vec2 b, Vec2 c);

// A vertex with interior angle < options.secondary_angle_deg leaves the loop and is appended to
// `secondary` (it becomes a node but is not offset again); below options.snap_angle_deg its two
// neighbours are also snapped into their midpoint. Repeats on the neighbours of every change, so
// the loop has no such vertex left (unless it is down to 3 points, left to termination, 2.7).
// Returns the number of vertices removed.
std::size_t apply_angle_tolerance(RowLoop& loop, const DeploymentOptions& options, std::vector<Vec2>& secondary);

// The same with the interior angle at b given by angle_deg(a, b, c) (the metric's, in
// metric_deployment.cpp).
template <class AngleDeg>
std::size_t apply_angle_tolerance_with(RowLoop& loop, const DeploymentOptions& options, std::vector<Vec2>& secondary,
                                       AngleDeg&& angle_deg) {
  const int n = static_cast<int>(loop.size());
  if (n <= 3) return 0;
  std::vector<int> prev(n), next(n);
  std::vector<char> alive(n, 1);
  std::vector<Vec2>& p = loop.points;
  for (int i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  int count = n;
  std::deque<int> work;
  for (int i = 0; i < n; ++i) work.push_back(i);
  std::size_t removed = 0;
  auto unlink = [&](int v) {
    alive[v] = 0;
    next[prev[v]] = next[v];
    prev[next[v]] = prev[v];
    --count;
  };
  while (!work.empty() && count > 3) {
    const int v = work.front();
    work.pop_front();
    if (!alive[v]) continue;
    const int a = prev[v], c = next[v];
    const double angle = angle_deg(p[a], p[v], p[c]);
    if (angle >= options.secondary_angle_deg) continue;
    secondary.push_back(p[v]);
    unlink(v);
    ++removed;
    if (angle < options.snap_angle_deg && count > 3) {
      p[a] = (p[a] + p[c]) * 0.5;  // the two neighbours become one point
      unlink(c);
    }
    work.push_back(a);
    work.push_back(next[a]);
    work.push_back(prev[a]);
  }
  if (removed == 0) return 0;
  std::vector<Vec2> out;
  out.reserve(count);
  int start = 0;
  while (!alive[start]) ++start;
  int v = start;
  do {
    out.push_back(p[v]);
    v = next[v];
  } while (v != start);
  p.swap(out);
  return removed;
}

}  // namespace offsetmesh::mesh2d
