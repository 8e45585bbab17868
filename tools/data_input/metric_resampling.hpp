// --boundary adaptive with a tensor density and --metric anisotropic: the curves are discretised
// by metric length. Each boundary node of the density mesh samples the spacing function with the
// metric's spacing along the boundary there, 1 / sqrt(t^T M t), t the unit tangent of the density
// mesh's boundary at the node (the sum of the unit directions of its two boundary edges), instead
// of the isotropic view h = the shortest spacing; the interior nodes (the interface candidates)
// keep the isotropic view. Spacing samples at unit metric length along the tangent is the scalar
// rule with h replaced by the tangent's metric length (docs/tools/data_input.md). A scalar density
// gives the same samples as read_density_nodes.
#pragma once

#include <string>

#include "tools/data_input/boundary_resampling.hpp"

namespace offsetmesh::data_input {

DensityNodes read_density_nodes_in_metric(const std::string& path);

}  // namespace offsetmesh::data_input
