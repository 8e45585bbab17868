// Exact orientation predicate (CGAL's filtered exact arithmetic): the topology of the segment graph
// (crossings, angular order around a vertex, side of a segment) must not depend on rounding.
#pragma once

#include "libcommon/geometry.hpp"

namespace offsetmesh::pre_process {

// Sign of the turn a -> b -> c: +1 counter-clockwise, -1 clockwise, 0 collinear. Exact.
int orientation_sign(Vec2 a, Vec2 b, Vec2 c);

// True when p lies on the closed segment ab (exact).
bool on_closed_segment(Vec2 p, Vec2 a, Vec2 b);

}  // namespace offsetmesh::pre_process
