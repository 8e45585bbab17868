// Convergence and termination (section 2.7): what becomes of a loop of the new row.
#pragma once

#include "tools/mesh2d/active_row.hpp"

namespace offsetmesh::mesh2d {

enum class LoopFate {
  advance,     // a healthy loop: offset again next step
  too_few,     // fewer than 3 points: cannot bound an element; its points become nodes, the loop ends
  element,     // exactly 3 points: they are an element's nodes; the loop ends
  drop,        // completely overlapped and larger than its parent: it ran back into meshed space;
               // none of its points are kept
  collapse,    // completely overlapped but smaller than its parent: collapsed as an overlap (2.6.1)
};

// Triangles have 3 nodes; a loop needs at least one more to be offset again (2.7).
inline constexpr std::size_t element_node_count = 3;

// Fate of `loop` after the distance and angle checks. "Completely overlapped" = its oriented area
// has the wrong sign for its kind (see active_row.hpp); compared with loop.parent_area.
LoopFate classify_loop(const RowLoop& loop);

const char* to_string(LoopFate fate);

}  // namespace offsetmesh::mesh2d
