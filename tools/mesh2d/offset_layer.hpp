// Offset of the active row (section 2.3): the new layer's points, before any rectification.
#pragma once

#include <cmath>

#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/node_deployment.hpp"
#include "tools/mesh2d/size_field.hpp"

namespace offsetmesh::mesh2d {

// Height of an equilateral triangle over its edge, in units of the edge length.
inline const double equilateral_height = std::sqrt(3.0) / 2.0;
// Below this length (relative to the two segments) a normal sum counts as cancelled (a spike).
inline constexpr double cancelled_normal = 1e-9;

// The loop to be offset from `parent`: no points yet, its kind and its parent's |area| (2.7).
inline RowLoop offspring_loop(const RowLoop& parent) {
  RowLoop out;
  out.encloses_unmeshed = parent.encloses_unmeshed;
  out.parent_area = std::fabs(signed_area(parent.points));
  return out;
}

// Unit right-hand normal of the directed segment a -> b (points into the unmeshed region).
Vec2 segment_normal(Vec2 a, Vec2 b);

// Node normal at `cur` from its two attached segments prev -> cur -> next: the normalised sum of
// the two segment normals (their bisector). At a spike where the normals cancel (a slit's tip),
// the direction prev -> cur, continuing beyond the tip.
Vec2 node_normal(Vec2 prev, Vec2 cur, Vec2 next);

// Point at distance `factor * h` from `origin` along unit `direction`, h the local size at the
// point itself: h is re-evaluated at the new point and the step repeated until it changes by less
// than options.offset_convergence (relative), at most options.offset_max_iterations times.
// Returns the point; *size_out (optional) receives the h used.
Vec2 offset_point(Vec2 origin, Vec2 direction, double factor, const BlendedSize& size, int layer,
                  const DeploymentOptions& options, double* size_out = nullptr);

// The new loop offset from `loop` as layer `layer` (1 = first offset layer):
//  - Placement::paper: each node moved along its node normal by h (one new point per node);
//  - Placement::staggered: one new point per edge, above the edge midpoint along the edge normal
//    at sqrt(3)/2 h^(1-w) s^w, s the edge's length, w = options.staggered_edge_weight.
// The result keeps the loop's kind; parent_area is set to |area(loop)|.
RowLoop offset_loop(const RowLoop& loop, const BlendedSize& size, int layer, const DeploymentOptions& options);

}  // namespace offsetmesh::mesh2d
