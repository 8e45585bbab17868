#include "tools/mesh2d/self_intersection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tools/mesh2d/distance_tolerance.hpp"

namespace offsetmesh::mesh2d {

namespace {
// Test point for a piece's right side: this fraction of the edge length off the edge midpoint.
constexpr double side_probe_fraction = 1e-6;

// Point at arc length s along an open chain with cumulative lengths `cum`.
Vec2 point_at(const std::vector<Vec2>& chain, const std::vector<double>& cum, double s) {
  if (chain.size() == 1) return chain[0];
  auto it = std::upper_bound(cum.begin(), cum.end(), s);
  std::size_t i = it == cum.begin() ? 0 : static_cast<std::size_t>(it - cum.begin()) - 1;
  if (i + 1 >= chain.size()) return chain.back();
  const double len = cum[i + 1] - cum[i];
  const double t = len > 0 ? (s - cum[i]) / len : 0.0;
  return chain[i] + (chain[i + 1] - chain[i]) * t;
}

std::vector<double> cumulative_length(const std::vector<Vec2>& chain) {
  std::vector<double> cum(chain.size(), 0.0);
  for (std::size_t i = 1; i < chain.size(); ++i) cum[i] = cum[i - 1] + distance(chain[i - 1], chain[i]);
  return cum;
}
}  // namespace

int winding_number(Vec2 p, const std::vector<Vec2>& polygon) {
  int w = 0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = polygon[i], b = polygon[(i + 1) % n];
    if (a.y <= p.y) {
      if (b.y > p.y && orient2d(a, b, p) > 0) ++w;
    } else if (b.y <= p.y && orient2d(a, b, p) < 0) {
      --w;
    }
  }
  return w;
}

SelfIntersectionSplit split_self_intersections(const RowLoop& loop) {
  const int n = static_cast<int>(loop.size());
  std::vector<LoopCrossing> found;
  if (n >= 4) {  // a triangle cannot cross itself
    std::vector<GridSegment> segs(n);
    for (int i = 0; i < n; ++i) segs[i] = {loop.points[i], loop.points[(i + 1) % n], 0, i};
    const SegmentGrid grid(std::move(segs));
    for (const SegmentCrossing& c : grid.crossings([n](const GridSegment& s, const GridSegment& u) {
           const int d = std::abs(s.index - u.index);
           return d == 1 || d == n - 1;  // neighbours share a vertex
         }))
      found.push_back({c.first, c.second, c.t_first, c.t_second, c.point});
  }
  return split_at_crossings(loop, found);
}

SelfIntersectionSplit split_at_crossings(const RowLoop& loop, const std::vector<LoopCrossing>& crossings) {
  SelfIntersectionSplit out;
  const int n = static_cast<int>(loop.size());
  out.crossings = crossings.size();
  if (crossings.empty()) {
    out.loops.push_back(loop);
    return out;
  }

  // Elements: vertices 0..n-1, then two occurrences per crossing (one on each segment).
  const int k = static_cast<int>(crossings.size());
  struct Occurrence {
    int segment;
    double t;
    int crossing;
  };
  std::vector<Occurrence> occ;
  occ.reserve(2 * k);
  for (int c = 0; c < k; ++c) {
    occ.push_back({crossings[c].a, crossings[c].t_a, c});
    occ.push_back({crossings[c].b, crossings[c].t_b, c});
  }
  std::vector<int> order(occ.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return occ[a].segment != occ[b].segment ? occ[a].segment < occ[b].segment : occ[a].t < occ[b].t;
  });
  const int total = n + 2 * k;
  std::vector<int> next(total);
  std::vector<Vec2> pos(total);
  for (int i = 0; i < n; ++i) {
    next[i] = (i + 1) % n;
    pos[i] = loop.points[i];
  }
  std::vector<int> element_of_occ(occ.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    const int e = n + static_cast<int>(r);
    element_of_occ[order[r]] = e;
    pos[e] = crossings[occ[order[r]].crossing].point;
  }
  // Chain each segment's occurrences between its two vertices.
  for (std::size_t r = 0; r < order.size();) {
    const int seg = occ[order[r]].segment;
    std::size_t r_end = r;
    while (r_end < order.size() && occ[order[r_end]].segment == seg) ++r_end;
    next[seg] = n + static_cast<int>(r);
    for (std::size_t q = r; q + 1 < r_end; ++q) next[n + q] = n + static_cast<int>(q) + 1;
    next[n + r_end - 1] = (seg + 1) % n;
    r = r_end;
  }
  // Reconnect at each crossing: the two strands exchange their outgoing halves.
  for (int c = 0; c < k; ++c) std::swap(next[element_of_occ[2 * c]], next[element_of_occ[2 * c + 1]]);

  std::vector<char> seen(total, 0);
  const int valid_winding = unmeshed_winding(loop.encloses_unmeshed);
  for (int start = 0; start < total; ++start) {
    if (seen[start]) continue;
    std::vector<Vec2> piece;
    for (int e = start; !seen[e]; e = next[e]) {
      seen[e] = 1;
      if (piece.empty() || !(piece.back() == pos[e])) piece.push_back(pos[e]);
    }
    while (piece.size() > 1 && piece.back() == piece.front()) piece.pop_back();
    if (piece.size() < 3) {
      if (!piece.empty()) out.overlaps.push_back(std::move(piece));
      continue;
    }
    // Classify by the original loop's winding just right of the piece's longest edge.
    std::size_t best = 0;
    double best_len = -1;
    for (std::size_t i = 0; i < piece.size(); ++i) {
      const double l = distance(piece[i], piece[(i + 1) % piece.size()]);
      if (l > best_len) {
        best_len = l;
        best = i;
      }
    }
    const Vec2 a = piece[best], b = piece[(best + 1) % piece.size()];
    const Vec2 right{(b - a).y, -(b - a).x};
    const Vec2 probe = (a + b) * 0.5 + right * side_probe_fraction;
    if (winding_number(probe, loop.points) == valid_winding) {
      RowLoop piece_loop;
      piece_loop.encloses_unmeshed = signed_area(piece) < 0;
      piece_loop.parent_area = loop.parent_area;
      piece_loop.points = std::move(piece);
      out.loops.push_back(std::move(piece_loop));
    } else {
      out.overlaps.push_back(std::move(piece));
    }
  }
  return out;
}

std::vector<Vec2> centre_line(const std::vector<Vec2>& polygon, const BlendedSize& size, int layer) {
  const std::size_t m = polygon.size();
  if (m == 0) return {};
  Vec2 mean{0, 0};
  for (const Vec2& p : polygon) mean += p;
  mean = mean / static_cast<double>(m);
  if (m < 3) return {mean};
  double sxx = 0, sxy = 0, syy = 0;
  for (const Vec2& p : polygon) {
    const Vec2 d = p - mean;
    sxx += d.x * d.x;
    sxy += d.x * d.y;
    syy += d.y * d.y;
  }
  // Principal axis of the 2x2 covariance.
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  const Vec2 axis{std::cos(angle), std::sin(angle)};
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 1; i < m; ++i) {
    if (dot(polygon[i], axis) < dot(polygon[lo], axis)) lo = i;
    if (dot(polygon[i], axis) > dot(polygon[hi], axis)) hi = i;
  }
  std::vector<Vec2> forward, backward;
  for (std::size_t i = lo;; i = (i + 1) % m) {
    forward.push_back(polygon[i]);
    if (i == hi) break;
  }
  for (std::size_t i = lo;; i = (i + m - 1) % m) {
    backward.push_back(polygon[i]);
    if (i == hi) break;
  }
  const auto cum_f = cumulative_length(forward), cum_b = cumulative_length(backward);
  const double h = size.at(mean, layer);
  const double chord = distance(polygon[lo], polygon[hi]);
  const int pieces = std::max(1, static_cast<int>(std::ceil(chord / h - 0.25)));
  std::vector<Vec2> out;
  out.reserve(pieces + 1);
  for (int i = 0; i <= pieces; ++i) {
    const double t = static_cast<double>(i) / pieces;
    out.push_back((point_at(forward, cum_f, t * cum_f.back()) + point_at(backward, cum_b, t * cum_b.back())) * 0.5);
  }
  return out;
}

double distance_to_segments(const SegmentGrid& grid, Vec2 p, double radius) {
  double best = radius;
  grid.for_each_near(p - Vec2{radius, radius}, p + Vec2{radius, radius}, [&](int s) {
    const GridSegment& g = grid.segments()[s];
    best = std::min(best, point_segment_distance(p, g.a, g.b));
  });
  return best;
}

std::vector<Vec2> collapse_overlap(const std::vector<Vec2>& polygon, const BlendedSize& size, int layer,
                                   const DeploymentOptions& options, const SegmentGrid* previous_row) {
  std::vector<Vec2> line = centre_line(polygon, size, layer);
  if (previous_row) {
    std::vector<Vec2> kept;
    kept.reserve(line.size());
    for (const Vec2& p : line) {
      const double r = options.collapse_tolerance * size.at(p, layer);
      if (distance_to_segments(*previous_row, p, r) >= r) kept.push_back(p);
    }
    line.swap(kept);
  }
  snap_close_points(line, size, layer, options);
  return line;
}

}  // namespace offsetmesh::mesh2d
