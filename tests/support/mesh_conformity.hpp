// Mesh conformity checks that every mesh test uses (the user's definition of a valid mesh):
// every input segment present as a mesh edge or a chain of collinear mesh edges, no triangle
// crossing a constraint, every triangle positively oriented, holes empty, area equal to the domain's.
// Holes and area: the caller compares mesh_area with the domain's area (a meshed hole or a missing
// piece shows there); a crack or a T-junction shows as open_edges.
// Tolerances (mesh_conformity.cpp): a node is on a segment within 1e-9 of the segment's length; a
// triangle is crossed when a segment runs deeper than 1e-9 of its longest edge inside it; nodes
// closer than 1e-12 of the bounding-box extent are duplicates. Cost: O(nodes + triangles) plus
// sorting the 3 T triangle sides; about 0.5 s of CPU for a million triangles.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"

namespace offsetmesh {
struct BoundaryFile;
struct GeometryFile;
}  // namespace offsetmesh

namespace offsetmesh::test {

struct ConformityReport {
  std::size_t triangles = 0, nodes = 0;
  std::size_t inverted_triangles = 0;       // orientation <= 0
  std::size_t missing_segments = 0;         // input segments not covered by a chain of mesh edges
  std::size_t crossing_triangles = 0;       // triangles whose interior meets an input segment
  std::size_t duplicate_nodes = 0;          // distinct nodes at the same coordinates
  // Added: a directed edge used by two triangles (overlapping or folded triangles, an edge shared
  // by three), and mesh-boundary edges (one triangle) that lie on no input segment (a crack, a
  // T-junction, a missing triangle). So `segments` must be ALL of the domain's boundary, interface
  // and slit segments, as segments_of() below returns them.
  std::size_t overlapping_edges = 0;
  std::size_t open_edges = 0;
  double mesh_area = 0;                     // sum of signed triangle areas
  double min_angle_deg = 0, mean_radius_ratio = 0;
  std::vector<std::string> problems;        // first few, human-readable
  bool ok() const {
    return inverted_triangles == 0 && missing_segments == 0 && crossing_triangles == 0 && duplicate_nodes == 0 &&
           overlapping_edges == 0 && open_edges == 0;
  }
};

struct InputSegment { Vec2 a, b; };

// Checks `triangles` on `nodes` against the input segments. Uses a uniform grid over the segments:
// O(N) expected, no pairwise scans.
ConformityReport check_conformity(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                                  const std::vector<InputSegment>& segments);

// The input segments of a boundary file (closed loops, then slits) or of a geometry file.
std::vector<InputSegment> segments_of(const BoundaryFile& boundary);
std::vector<InputSegment> segments_of(const GeometryFile& geometry);

// One line of counts and quality, then the problems: a message for EXPECT_TRUE(r.ok()) << summary(r).
std::string summary(const ConformityReport& report);

}  // namespace offsetmesh::test
