// The active row of the normal-offsetting method: a set of closed loops of points.
//
// Orientation invariant (as the boundary file): the unmeshed region lies to the RIGHT of every
// directed segment points[i] -> points[(i+1) % n], so the right-hand normal points into it. A loop
// that encloses unmeshed space (the outer loop, a crescent, an island) is clockwise; a loop around
// meshed space (a hole, a slit, merged holes) is counter-clockwise. The kind is carried explicitly
// because a loop that has completely overlapped (2.7) shows the opposite orientation.
#pragma once

#include <cstddef>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::mesh2d {

struct RowLoop {
  std::vector<Vec2> points;        // closed: segment i joins points[i] and points[(i+1) % n]
  bool encloses_unmeshed = true;   // true: clockwise loop around unmeshed space; false: around meshed space
  double parent_area = 0;          // |area| of the loop this one was offset from (2.7); 0 = unknown

  std::size_t size() const { return points.size(); }
  Vec2 at(std::size_t i) const { return points[i % points.size()]; }
};

// Winding number of the unmeshed side of a loop of the given kind, in this module's sign
// convention (a counter-clockwise loop winds +1 around its inside): -1 for a clockwise loop
// around unmeshed space, 0 for a counter-clockwise loop around meshed space.
inline int unmeshed_winding(bool encloses_unmeshed) { return encloses_unmeshed ? -1 : 0; }

// Signed area with the right orientation for the loop's kind is "healthy": negative (clockwise)
// for a loop around unmeshed space, positive for one around meshed space.
inline bool has_healthy_orientation(const RowLoop& loop) {
  const double a = signed_area(loop.points);
  return loop.encloses_unmeshed ? a < 0 : a > 0;
}

struct ActiveRow {
  std::vector<RowLoop> loops;
  std::size_t point_count() const {
    std::size_t n = 0;
    for (const RowLoop& l : loops) n += l.size();
    return n;
  }
};

// Winding number of closed polygon `polygon` around p (+1 inside a counter-clockwise polygon).
int winding_number(Vec2 p, const std::vector<Vec2>& polygon);

}  // namespace offsetmesh::mesh2d
