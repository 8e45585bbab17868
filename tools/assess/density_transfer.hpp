// Interpolating a P1 field given on one triangulation (the previous iteration's density) at the
// nodes of another (the current grid), with the shared size field's locator
// (libcommon/size_field.hpp): points outside the old mesh (curved boundaries re-discretised, a node
// a rounding error outside) take the value at the old mesh's nearest point.
#pragma once

#include <vector>

#include "formats/density_file.hpp"
#include "libcommon/geometry.hpp"

namespace offsetmesh::assess {

// The previous density's h at each of `points` (#points), interpolated linearly.
std::vector<double> transfer_density(const DensityField& previous, const std::vector<Vec2>& points);

}  // namespace offsetmesh::assess
