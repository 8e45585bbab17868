#include "tools/mesh2d/angle_tolerance.hpp"

#include <cmath>
#include <deque>

namespace offsetmesh::mesh2d {

double interior_angle_deg(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = a - b, v = c - b;
  double t = std::atan2(cross(u, v), dot(u, v)) * 180.0 / M_PI;
  if (t < 0) t += 360.0;
  if (t >= 360.0) t -= 360.0;
  return t;
}

std::size_t apply_angle_tolerance(RowLoop& loop, const DeploymentOptions& options, std::vector<Vec2>& secondary) {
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
    const double angle = interior_angle_deg(p[a], p[v], p[c]);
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
