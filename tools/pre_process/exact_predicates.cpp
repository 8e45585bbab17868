#include "tools/pre_process/exact_predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>

namespace offsetmesh::pre_process {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using KPoint = Kernel::Point_2;

int orientation_sign(Vec2 a, Vec2 b, Vec2 c) {
  const auto o = CGAL::orientation(KPoint(a.x, a.y), KPoint(b.x, b.y), KPoint(c.x, c.y));
  return o == CGAL::LEFT_TURN ? 1 : o == CGAL::RIGHT_TURN ? -1 : 0;
}

bool on_closed_segment(Vec2 p, Vec2 a, Vec2 b) {
  if (orientation_sign(a, b, p) != 0) return false;
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

}  // namespace offsetmesh::pre_process
