// The boundary file (pre_process -> mesh2d): one per material region. Spec: formats/boundary.md.
//
// Orientation as in the paper: the outer loop is clockwise, hole loops are counter-clockwise, so
// the region lies to the right of every directed segment and the right-hand normal points into it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/encoding.hpp"

namespace offsetmesh {

struct BoundaryLoop {
  bool outer = false;              // true for the (single) outer loop, false for holes
  std::vector<Vec2> points;        // closed: segment i joins points[i] and points[(i+1) % n]
  std::vector<long> point_ids;     // per point: index in the geometry file, shared across regions
  std::vector<double> spacing;     // per point: local boundary spacing
  std::vector<int> groups;         // per segment i: boundary group id (0 = interface between regions)
};

// An internal constraint (slit) or an open chain of them, inside the region.
struct BoundarySlit {
  std::vector<Vec2> points;        // open polyline
  std::vector<long> point_ids;
  std::vector<int> groups;         // per segment
};

struct BoundaryFile {
  int region_id = 0;
  std::string region_name;
  MaterialRef material;
  double h0 = 0;                       // the problem's base spacing
  std::optional<double> max_size;      // region's size cap (from a .poly area constraint)
  std::vector<BoundaryLoop> loops;     // loops[0] is the outer loop
  std::vector<BoundarySlit> slits;
  std::vector<Vec2> fixed_nodes;       // nodes that must appear in the mesh
  std::vector<long> fixed_ids;
  std::vector<BoundaryGroup> groups;   // the groups referenced above, with names
  double area = 0;                     // region area: outer area minus holes
};

BoundaryFile read_boundary_file(const std::string& path);
// Encoding: text, binary (raw-le blocks) or automatic by size; the default follows
// OFFSETMESH_ENCODING (formats/encoding.hpp). Readers accept either.
void write_boundary_file(const std::string& path, const BoundaryFile& boundary, Encoding encoding = Encoding::from_environment);

}  // namespace offsetmesh
