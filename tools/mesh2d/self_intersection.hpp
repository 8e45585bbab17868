// Self-intersection checking (section 2.6.1): terminal loops and overlaps of one loop.
//
// The crossings of a loop with itself are found through a SegmentGrid. The loop is then split at
// every crossing into simple loops by reconnecting the two strands at each crossing (each incoming
// strand leaves along the other's outgoing half: the loops touch at the crossing but no longer
// cross). Each piece is classified by the winding number of the original loop just to the right
// of one of its edges: a piece whose right side has the loop's unmeshed winding (-1 for a loop
// around unmeshed space, 0 for one around meshed space) is a valid independent loop of the new row;
// any other piece is a terminal loop or an overlap (the row advanced over itself there) and is
// collapsed to points along its centre line.
#pragma once

#include <vector>

#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/node_deployment.hpp"
#include "libcommon/segment_grid.hpp"
#include "tools/mesh2d/size_field.hpp"

namespace offsetmesh::mesh2d {

struct SelfIntersectionSplit {
  std::vector<RowLoop> loops;                  // valid simple loops (the loop itself when it has no crossing)
  std::vector<std::vector<Vec2>> overlaps;     // terminal loops and overlaps, as closed polygons
  std::size_t crossings = 0;
};

// Splits `loop` at its self-crossings and classifies the pieces (see above). Linear in the loop
// size plus the number of crossings (times the number of pieces for the classification).
SelfIntersectionSplit split_self_intersections(const RowLoop& loop);

// A crossing of segments a < b of one loop (segment i joins points[i] and points[i + 1]).
struct LoopCrossing {
  int a = 0, b = 0;
  double t_a = 0, t_b = 0;
  Vec2 point;
};

// The same with the crossings already found (e.g. through one grid of the whole row).
SelfIntersectionSplit split_at_crossings(const RowLoop& loop, const std::vector<LoopCrossing>& crossings);

// A crossing of segment `segment` of loop `loop` at parameter t; two occurrences make a crossing.
struct CrossingOccurrence {
  int loop = 0, segment = 0;
  double t = 0;
};

// Closed loops threaded through their crossing points, as one successor list over "elements":
// the loops' vertices (loop 0's in order, then loop 1's, ...), then the crossing occurrences in
// (loop, segment, t) order. next[e] follows the element's own loop; partner[e] is the other
// occurrence of the same crossing (-1 for a vertex). Exchanging next[] of the two occurrences of
// a crossing reconnects the strands there (they then touch instead of crossing).
struct ThreadedLoops {
  std::vector<Vec2> pos;
  std::vector<int> next, partner, loop;
  std::vector<int> first;   // element of vertex 0 of each loop
  int vertex_count = 0;     // elements below this are vertices
  std::vector<int> occurrence_element;  // element of occurrence 2c and 2c + 1 of crossing c
};

// Threads `loops` (point lists) through `crossings`: occurrences 2c and 2c + 1 are the two sides
// of crossing c, at points[c].
ThreadedLoops thread_loops(const std::vector<const std::vector<Vec2>*>& loops,
                           const std::vector<CrossingOccurrence>& occurrences, const std::vector<Vec2>& points);

// Centre line of a thin closed region (a terminal loop, an overlap lens): the polygon is cut at
// its two extreme vertices along its principal axis into two chains, and the midpoints of points
// at equal relative arc length on the two chains are sampled at about the local size h.
std::vector<Vec2> centre_line(const std::vector<Vec2>& polygon, const BlendedSize& size, int layer);

// The collapse of 2.6.1: centre line points of `polygon`, minus those within
// options.collapse_tolerance * h of the previous row (segments in `previous_row`, may be null),
// then snapped with the distance tolerance. The result becomes secondary nodes.
std::vector<Vec2> collapse_overlap(const std::vector<Vec2>& polygon, const BlendedSize& size, int layer,
                                   const DeploymentOptions& options, const SegmentGrid* previous_row);

// Distance from p to the nearest segment of `grid` within `radius` (radius when none is nearer).
double distance_to_segments(const SegmentGrid& grid, Vec2 p, double radius);

}  // namespace offsetmesh::mesh2d
