// Nodal gradients recovered from the P1 field by area-weighted averaging of the constant element
// gradients over the triangles around each node (what assess estimates the error from).
#pragma once

#include <vector>

#include "tools/fem2d/assembly.hpp"

namespace offsetmesh::fem2d {

// Element gradients of T: #triangles entries.
std::vector<Vec2> element_gradients(const Grid& grid, const Vector& T);

// T: #nodes. Returns #nodes gradients; a node in no triangle gets (0, 0).
std::vector<Vec2> recover_gradients(const Grid& grid, const Vector& T);

}  // namespace offsetmesh::fem2d
