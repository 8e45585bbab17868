// What a boundary file promises about its loops beyond what its reader checks one loop at a time
// (formats/boundary.md): the loops are disjoint (no segment crosses another, of the same loop or
// of another), every hole lies inside the outer loop, and no hole lies inside another hole.
#pragma once

#include <string>

#include "formats/boundary_file.hpp"

namespace offsetmesh::mesh2d {

// Throws InputError naming `file`, the loop (loops[k], as in the file) and a point, when the
// loops cross or a hole lies outside the outer loop or inside another hole. One SegmentGrid of
// all loop segments: linear in the number of segments (plus a ray walk per hole).
void check_loop_layout(const BoundaryFile& boundary, const std::string& file);

}  // namespace offsetmesh::mesh2d
