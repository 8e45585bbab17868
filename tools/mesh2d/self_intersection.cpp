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

ThreadedLoops thread_loops(const std::vector<const std::vector<Vec2>*>& loops,
                           const std::vector<CrossingOccurrence>& occurrences, const std::vector<Vec2>& points) {
  ThreadedLoops out;
  out.first.reserve(loops.size());
  int n = 0;
  for (const auto* l : loops) {
    out.first.push_back(n);
    n += static_cast<int>(l->size());
  }
  out.vertex_count = n;
  const int total = n + static_cast<int>(occurrences.size());
  out.pos.resize(total);
  out.next.resize(total);
  out.loop.resize(total);
  out.partner.assign(total, -1);
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const auto& p = *loops[k];
    const int f = out.first[k], m = static_cast<int>(p.size());
    for (int i = 0; i < m; ++i) {
      out.pos[f + i] = p[i];
      out.next[f + i] = f + (i + 1) % m;
      out.loop[f + i] = static_cast<int>(k);
    }
  }
  std::vector<int> order(occurrences.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const CrossingOccurrence &x = occurrences[a], &y = occurrences[b];
    if (x.loop != y.loop) return x.loop < y.loop;
    return x.segment != y.segment ? x.segment < y.segment : x.t < y.t;
  });
  out.occurrence_element.resize(occurrences.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    const int e = n + static_cast<int>(r);
    out.occurrence_element[order[r]] = e;
    out.pos[e] = points[order[r] / 2];
    out.loop[e] = occurrences[order[r]].loop;
  }
  for (std::size_t o = 0; o < occurrences.size(); o += 2) {
    const int a = out.occurrence_element[o], b = out.occurrence_element[o + 1];
    out.partner[a] = b;
    out.partner[b] = a;
  }
  // Chain each segment's occurrences between its two vertices.
  for (std::size_t r = 0; r < order.size();) {
    const CrossingOccurrence& o = occurrences[order[r]];
    std::size_t r_end = r;
    while (r_end < order.size() && occurrences[order[r_end]].loop == o.loop && occurrences[order[r_end]].segment == o.segment)
      ++r_end;
    const int f = out.first[o.loop], m = static_cast<int>(loops[o.loop]->size());
    out.next[f + o.segment] = n + static_cast<int>(r);
    for (std::size_t q = r; q + 1 < r_end; ++q) out.next[n + q] = n + static_cast<int>(q) + 1;
    out.next[n + r_end - 1] = f + (o.segment + 1) % m;
    r = r_end;
  }
  return out;
}

namespace {

// The closed pieces of a successor list: from each element not yet seen, its cycle's positions
// (consecutive repeats dropped).
std::vector<std::vector<Vec2>> trace_pieces(const std::vector<int>& next, const std::vector<Vec2>& pos) {
  std::vector<std::vector<Vec2>> pieces;
  std::vector<char> seen(next.size(), 0);
  for (std::size_t start = 0; start < next.size(); ++start) {
    if (seen[start]) continue;
    std::vector<Vec2> piece;
    for (int e = static_cast<int>(start); !seen[e]; e = next[e]) {
      seen[e] = 1;
      if (piece.empty() || !(piece.back() == pos[e])) piece.push_back(pos[e]);
    }
    while (piece.size() > 1 && piece.back() == piece.front()) piece.pop_back();
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

// Winding number of `loop` just right of the piece's longest edge.
int winding_right_of(const std::vector<Vec2>& piece, const std::vector<Vec2>& loop) {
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
  return winding_number((a + b) * 0.5 + right * side_probe_fraction, loop);
}

}  // namespace

SelfIntersectionSplit split_at_crossings(const RowLoop& loop, const std::vector<LoopCrossing>& crossings) {
  SelfIntersectionSplit out;
  out.crossings = crossings.size();
  if (crossings.empty()) {
    out.loops.push_back(loop);
    return out;
  }
  std::vector<CrossingOccurrence> occurrences;
  std::vector<Vec2> points;
  occurrences.reserve(2 * crossings.size());
  points.reserve(crossings.size());
  for (const LoopCrossing& c : crossings) {
    occurrences.push_back({0, c.a, c.t_a});
    occurrences.push_back({0, c.b, c.t_b});
    points.push_back(c.point);
  }
  ThreadedLoops threaded = thread_loops({&loop.points}, occurrences, points);
  // Reconnect at each crossing: the two strands exchange their outgoing halves.
  for (std::size_t o = 0; o < occurrences.size(); o += 2)
    std::swap(threaded.next[threaded.occurrence_element[o]], threaded.next[threaded.occurrence_element[o + 1]]);

  const int valid_winding = unmeshed_winding(loop.encloses_unmeshed);
  for (std::vector<Vec2>& piece : trace_pieces(threaded.next, threaded.pos)) {
    if (piece.size() < 3) {
      if (!piece.empty()) out.overlaps.push_back(std::move(piece));
      continue;
    }
    if (winding_right_of(piece, loop.points) == valid_winding) {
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
  grid.for_each_in_box(p - Vec2{radius, radius}, p + Vec2{radius, radius}, [&](int s) {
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
