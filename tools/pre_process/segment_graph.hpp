// The planar straight-line graph of a geometry file: coincident points merged exactly, segments
// validated (no zero-length or duplicate segment, no two segments crossing or touching in their
// interiors), the convex hull added when the geometry asks for it.
#pragma once

#include <string>
#include <vector>

#include "formats/geometry_file.hpp"

namespace offsetmesh::pre_process {

struct GraphEdge {
  int a = 0, b = 0;   // representative point indices (see SegmentGraph::representative)
  int group = 0;
  int entity = 0;     // index into SegmentGraph::entities
  int segment = -1;   // index of the geometry segment it comes from; -1 for an added hull segment
};

// How strictly the graph is read. A Triangle .poly means what `triangle -p` makes of it: a vertex
// on a segment's interior splits it, repeated segments are merged, dangling segments are allowed
// (internal constraints). A native problem or contours file must be made of closed simple loops.
struct GraphRules {
  bool split_at_vertices = false;
  bool merge_duplicate_segments = false;
  bool allow_dangling = false;
};

GraphRules rules_for_source(const std::string& source);

struct SegmentGraph {
  std::string path;                    // the geometry file, for messages
  std::vector<Vec2> points;            // all geometry points, original indices
  std::vector<int> representative;     // per point: smallest index with exactly the same coordinates
  std::vector<GraphEdge> edges;        // between representatives, validated
  std::vector<std::string> entities;   // the geometry's entities, plus "convex hull" when added
  std::vector<BoundaryGroup> groups;   // the geometry's groups, plus the hull group when added
  std::vector<int> fixed_points;       // representatives of fixed points that no edge touches

  // "'circle hole' " style name of an entity for messages.
  std::string entity_label(int entity) const;
};

// Builds and validates the graph. Throws InputError naming `path`, the entity and the coordinates.
SegmentGraph build_segment_graph(const GeometryFile& geometry, const std::string& path);

// "(x, y)" for messages.
std::string format_point(Vec2 p);

}  // namespace offsetmesh::pre_process
