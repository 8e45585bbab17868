// Gradients of a P1 (linear triangle) field on a grid, shared by fem2d (which writes the recovered
// nodal gradients into the solution file) and assess (which recovers them when a solution file has
// none, and measures the element gradients against the recovered ones).
#pragma once

#include <span>
#include <vector>

#include "formats/grid_file.hpp"
#include "libcommon/geometry.hpp"

namespace offsetmesh {

// The constant gradient of the P1 interpolant of nodal values `T` (#nodes) on each triangle,
// #triangles entries; a degenerate (zero-area) triangle gets (0, 0).
std::vector<Vec2> element_gradients(const Grid& grid, std::span<const double> T);

// Nodal gradients recovered by area-weighted averaging of the element gradients over the
// triangles around each node (#nodes entries); a node in no triangle gets (0, 0). The triangles
// are counter-clockwise, as the grid file requires.
std::vector<Vec2> recovered_gradients(const Grid& grid, std::span<const double> T);

}  // namespace offsetmesh
