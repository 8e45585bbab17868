#include "tools/mesh2d/loop_layout.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "libcommon/error.hpp"
#include "libcommon/number_text.hpp"
#include "libcommon/segment_grid.hpp"

namespace offsetmesh::mesh2d {

namespace {

std::string loop_name(std::size_t k) { return "loops[" + std::to_string(k) + "]"; }

}  // namespace

void check_loop_layout(const BoundaryFile& boundary, const std::string& file) {
  const auto& loops = boundary.loops;
  if (loops.empty()) return;
  const SegmentGrid grid(closed_loop_segments(loops));
  const auto crossings = grid.crossings([&](const GridSegment& s, const GridSegment& u) {
    if (s.loop != u.loop) return false;
    const int d = std::abs(s.index - u.index), n = static_cast<int>(loops[s.loop].points.size());
    return d == 1 || d == n - 1;  // neighbours share a vertex
  });
  if (!crossings.empty()) {
    const SegmentCrossing& c = crossings.front();
    const GridSegment &s = grid.segments()[c.first], &u = grid.segments()[c.second];
    const std::string where = " at " + point_text(c.point, 9) + " (segments " + std::to_string(s.index) + " and " +
                              std::to_string(u.index) + ")";
    if (s.loop == u.loop)
      throw InputError(file + ": " + loop_name(s.loop) + " crosses itself" + where +
                       ": a loop must be simple (remake the boundary files with pre_process)");
    throw InputError(file + ": " + loop_name(s.loop) + " and " + loop_name(u.loop) + " cross" + where +
                     ": the loops of a region must be disjoint (remake the boundary files with pre_process)");
  }
  // The loops are disjoint, so a point just inside a hole (left of its first segment: holes are
  // counter-clockwise) is inside a loop exactly when the whole hole is.
  const auto probe_of = [&](std::size_t k) {
    const auto& p = loops[k].points;
    const Vec2 a = p[0], b = p[1], along = b - a;
    return (a + b) * 0.5 + Vec2{-along.y, along.x} * 1e-7;
  };
  // The common case first, without counting every crossing of the hole's ray (the rest of its grid
  // row and every hole there: quadratic in the holes of a row): a hole is only inside the outer
  // loop when the ray from its probe towards +x first crosses the outer loop leaving it (the region
  // lies to the right of every segment, the reader checked that), or first enters a hole that is
  // (then both lie in the same loops). A hole that this does not settle (a near tie, a crossing at
  // a vertex, a cycle of holes entered) is counted as below.
  enum : signed char { unknown, on_chain, inside_outer_only, counted };
  std::vector<signed char> state(loops.size(), unknown);
  std::vector<std::size_t> chain;
  const double tie = 1e-9 * grid.cell_size();
  for (std::size_t k = 1; k < loops.size(); ++k) {
    if (loops[k].points.size() < 2 || state[k] != unknown) continue;
    chain.clear();
    signed char answer = counted;
    for (std::size_t at = k;;) {
      state[at] = on_chain;
      chain.push_back(at);
      const Vec2 probe = probe_of(at);
      const auto hit = grid.first_ray_crossing(probe, [&](int s) { return grid.segments()[s].loop != static_cast<int>(at); });
      if (hit.segment < 0 || !(hit.next_x - hit.x > tie)) break;
      const GridSegment& g = grid.segments()[hit.segment];
      if (g.a.y == probe.y || g.b.y == probe.y) break;
      const bool upwards = g.b.y > g.a.y;
      if (g.loop == 0) {
        if (!upwards) answer = inside_outer_only;  // leaves the clockwise outer loop
        break;
      }
      if (upwards || loops[static_cast<std::size_t>(g.loop)].points.size() < 2) break;  // leaves a hole: inside it
      const std::size_t next = static_cast<std::size_t>(g.loop);  // enters that hole from outside
      if (state[next] != unknown) {
        if (state[next] == inside_outer_only) answer = inside_outer_only;
        break;
      }
      at = next;
    }
    for (std::size_t h : chain) state[h] = answer;
  }
  std::vector<int> hits;  // the loops the probe's ray crosses, once per crossing
  for (std::size_t k = 1; k < loops.size(); ++k) {
    const auto& p = loops[k].points;
    if (p.size() < 2 || state[k] == inside_outer_only) continue;
    const Vec2 a = p[0];
    const Vec2 probe = probe_of(k);
    hits.clear();
    grid.ray_crossings(probe, [&](int s) {
      const int loop = grid.segments()[s].loop;
      if (loop != static_cast<int>(k)) hits.push_back(loop);
      return true;
    });
    std::sort(hits.begin(), hits.end());
    bool inside_outer = false;
    for (std::size_t i = 0; i < hits.size();) {
      std::size_t j = i;
      while (j < hits.size() && hits[j] == hits[i]) ++j;
      const bool odd = (j - i) % 2 == 1;
      if (hits[i] == 0) {
        inside_outer = odd;
      } else if (odd) {
        throw InputError(file + ": " + loop_name(k) + " (a hole, first point " + point_text(a, 9) +
                         ") lies inside the hole " + loop_name(static_cast<std::size_t>(hits[i])) +
                         ": holes must not nest");
      }
      i = j;
    }
    if (!inside_outer)
      throw InputError(file + ": " + loop_name(k) + " (a hole, first point " + point_text(a, 9) +
                       ") lies outside the outer loop loops[0]: every hole must lie inside the outer loop");
  }
}

}  // namespace offsetmesh::mesh2d
