// --boundary adaptive: the boundary spacing follows the previous iteration's size field.
// The density file's boundary nodes (ends of the edges used by one triangle) become extra samples
// of data_input's spacing function, so every piece of the ORIGINAL geometry is re-discretised at
// min(h0-based rules, density h there), graded like the feature-size samples (curves get points on
// the exact curve; straight pieces keep their ends and are split).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::data_input {

// (p, h) for every boundary node of the density mesh in PATH (formats/density.md); InputError
// naming the file when it cannot be read.
std::vector<std::pair<Vec2, double>> density_boundary_samples(const std::string& path);

}  // namespace offsetmesh::data_input
