// Checks on the segment graph that make it a planar straight-line graph: no two segments cross or
// touch away from their shared end points, no loop is left open, no loop passes twice through a
// point. Uses a SegmentGrid: candidate pairs only, never all pairs.
#pragma once

#include "tools/pre_process/segment_graph.hpp"

namespace offsetmesh::pre_process {

// Finds crossings, overlaps and vertices on segment interiors. With rules.split_at_vertices a vertex
// (or a fixed point) on a segment's interior splits the segment, as `triangle -p` does; otherwise
// it is an error (a T-junction). Crossings and collinear overlaps are always errors.
void check_intersections(SegmentGraph& graph, const GraphRules& rules);

// Open loops (a vertex with one segment, unless rules.allow_dangling) and loops passing twice
// through a point (a vertex where one entity has more than two segments).
void check_loop_closure(const SegmentGraph& graph, const GraphRules& rules);

}  // namespace offsetmesh::pre_process
