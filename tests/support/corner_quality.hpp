// Element quality as the quality targets state it (docs/decisions.md#quality-targets): mean radius ratio 2r/R over all triangles, and the
// minimum angle over the triangles that do not sit in an input corner sharper than a bound (no
// mesher can do better inside such a corner). An input corner is a sector at a node: the triangles
// around the node split at boundary and interface edges, so at a vertex where three or more pieces
// meet each corner between neighbouring pieces is judged on its own. O(triangles log triangles).
#pragma once

#include <cstddef>

#include "formats/grid_file.hpp"

namespace offsetmesh::test {

struct CornerQuality {
  double mean_radius_ratio = 0;
  double min_angle_deg = 180;       // over triangles with no corner in a sector below the bound
  std::size_t excluded_triangles = 0;
};

CornerQuality quality_outside_sharp_corners(const Grid& grid, double sharp_corner_deg);

}  // namespace offsetmesh::test
