// Multi-loop intersection (section 2.6.2): loops of the row that collide are combined by Boolean
// set operations: colliding loops around meshed space (holes expanding outward) are united; a loop
// around unmeshed space (the exterior front moving inward) minus the united holes gives the new
// loops. The doubly advanced areas (one loop's band
// past the other's front) are returned as overlaps, to be collapsed to their centre lines like a
// self-overlap (2.6.1).
#pragma once

#include <vector>

#include "tools/mesh2d/active_row.hpp"

namespace offsetmesh::mesh2d {

// Groups (each of >= 2 loop indices, ascending) of loops connected by segment crossings, found
// through one SegmentGrid of all segments. Loops that cross nothing are in no group.
std::vector<std::vector<int>> find_colliding_loops(const std::vector<RowLoop>& loops);

// The same grouping from known pairs of crossing loops (loop indices < loop_count).
std::vector<std::vector<int>> group_colliding_loops(std::size_t loop_count, const std::vector<std::pair<int, int>>& pairs);

struct LoopBooleanResult {
  bool ok = true;                            // false: a loop was not simple; nothing changed
  std::vector<RowLoop> loops;                // the new loops replacing the group
  std::vector<std::vector<Vec2>> overlaps;   // doubly advanced areas (outer boundaries)
};

// Combines one group of colliding, individually simple loops:
//   only loops around meshed space:      union of their insides -> loops around the union's
//                                        outer boundaries, plus islands (its holes);
//   with loops around unmeshed space U:  (union of U's insides) minus (union of the others).
// Computed as an arrangement of the loops (combine_loops_by_arrangement, linear in the group's
// size); when that declines, with CGAL's exact Booleans (combine_loops_exact).
LoopBooleanResult combine_loops(const std::vector<RowLoop>& group);

// The arrangement: all loops split at their crossings (found through one SegmentGrid, decided by
// exact orientation predicates), the insides counted on both sides of every piece (a ray count
// through the grid at one vertex of each loop, then +-1 at each crossing along the loop), the
// pieces that bound the result (and the doubly advanced areas) kept and joined at the crossings.
// Declines (false, `out` unspecified) on anything but loops in general position: a loop of fewer
// than 3 distinct points, with a self-crossing, a fold or the other orientation than its kind; two
// segments touching or overlapping (a vertex on a segment, a point repeated around a loop);
// crossings too close along a segment to be ordered by their parameters.
bool combine_loops_by_arrangement(const std::vector<RowLoop>& group, LoopBooleanResult& out);

// The same with CGAL's exact regularized Booleans (the result's points are the exact ones rounded).
LoopBooleanResult combine_loops_exact(const std::vector<RowLoop>& group);

}  // namespace offsetmesh::mesh2d
