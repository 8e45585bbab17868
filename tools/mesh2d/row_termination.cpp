#include "tools/mesh2d/row_termination.hpp"

#include <cmath>

namespace offsetmesh::mesh2d {

LoopFate classify_loop(const RowLoop& loop) {
  if (loop.size() < element_node_count) return LoopFate::too_few;
  if (loop.size() == element_node_count) return LoopFate::element;
  if (has_healthy_orientation(loop)) return LoopFate::advance;
  const double area = std::fabs(signed_area(loop.points));
  return area > loop.parent_area ? LoopFate::drop : LoopFate::collapse;
}

const char* to_string(LoopFate fate) {
  switch (fate) {
    case LoopFate::advance: return "advance";
    case LoopFate::too_few: return "too few points";
    case LoopFate::element: return "one element";
    case LoopFate::drop: return "dropped (overlapped beyond its parent)";
    case LoopFate::collapse: return "collapsed (overlapped inside its parent)";
  }
  return "?";
}

}  // namespace offsetmesh::mesh2d
