// The region's boundary (loops and slits) for "is p inside, and clear of the boundary" queries,
// shared by the isotropic and the metric node deployment.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "libcommon/geometry.hpp"
#include "libcommon/segment_grid.hpp"

namespace offsetmesh::mesh2d {

class RegionGuard {
 public:
  RegionGuard(const std::vector<std::vector<Vec2>>& loops, const std::vector<std::vector<Vec2>>& slits)
      : loops_(loops), loop_count_(static_cast<int>(loops.size())) {
    std::vector<GridSegment> segs;
    for (std::size_t k = 0; k < loops.size(); ++k)
      for (std::size_t i = 0; i < loops[k].size(); ++i)
        segs.push_back({loops[k][i], loops[k][(i + 1) % loops[k].size()], static_cast<int>(k), static_cast<int>(i)});
    for (std::size_t k = 0; k < slits.size(); ++k)
      for (std::size_t i = 0; i + 1 < slits[k].size(); ++i)
        segs.push_back({slits[k][i], slits[k][i + 1], loop_count_ + static_cast<int>(k), static_cast<int>(i)});
    grid_ = std::make_unique<SegmentGrid>(std::move(segs));
    for (const auto& l : loops)
      for (const Vec2& p : l) box_.add(p);
    cell_inside_.assign(grid_->cell_count(), -1);
  }

  // True when p lies inside the region and at least `clearance` from every boundary and slit segment.
  bool accepts(Vec2 p, double clearance, double search_radius) const {
    const double r = std::max(search_radius, clearance);
    double best = INFINITY, best_loop = INFINITY;
    int best_seg = -1;
    grid_->for_each_in_box(p - Vec2{r, r}, p + Vec2{r, r}, [&](int s) {
      const GridSegment& g = grid_->segments()[s];
      const double d = point_segment_distance(p, g.a, g.b);
      best = std::min(best, d);
      if (g.loop < loop_count_ && d < best_loop) {
        best_loop = d;
        best_seg = s;
      }
    });
    if (best < clearance) return false;
    if (best_seg < 0) return inside_far_from_boundary(p);
    // Side of the nearest loop segment (the region is to its right); at a shared vertex the
    // corner decides: convex -> right of both segments, reflex -> right of either.
    const GridSegment& g = grid_->segments()[best_seg];
    const auto& pts = loops_[g.loop];
    const std::size_t n = pts.size(), i = static_cast<std::size_t>(g.index);
    const Vec2 ab = g.b - g.a;
    const double len2 = dot(ab, ab);
    const double t = len2 > 0 ? dot(p - g.a, ab) / len2 : 0.0;
    auto right_of = [&](Vec2 a, Vec2 b) { return orient2d(a, b, p) < 0; };
    if (t > 0 && t < 1) return right_of(g.a, g.b);
    Vec2 u, v, w;  // corner v between segments u->v and v->w
    if (t <= 0) {
      u = pts[(i + n - 1) % n], v = g.a, w = g.b;
    } else {
      u = g.a, v = g.b, w = pts[(i + 2) % n];
    }
    const bool convex = cross(v - u, w - v) < 0;
    return convex ? (right_of(u, v) && right_of(v, w)) : (right_of(u, v) || right_of(v, w));
  }

 private:
  // Even-odd ray test through the grid; memoised per segment-free cell (uniformly in or out).
  bool inside_far_from_boundary(Vec2 p) const {
    if (!(p.x >= box_.min.x && p.x <= box_.max.x && p.y >= box_.min.y && p.y <= box_.max.y)) return false;
    const std::size_t c = grid_->cell_of(p);
    const bool memo = grid_->cell_empty(c);
    if (memo && cell_inside_[c] >= 0) return cell_inside_[c] == 1;
    const int crossings = grid_->ray_crossings(p, [&](int s) { return grid_->segments()[s].loop < loop_count_; });
    const bool inside = crossings % 2 == 1;
    if (memo) cell_inside_[c] = inside ? 1 : 0;
    return inside;
  }

  const std::vector<std::vector<Vec2>>& loops_;
  BoundingBox box_;
  mutable std::vector<signed char> cell_inside_;  // -1 unknown, 0 outside, 1 inside
  int loop_count_;
  std::unique_ptr<SegmentGrid> grid_;
};

}  // namespace offsetmesh::mesh2d
