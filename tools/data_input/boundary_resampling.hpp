// --boundary adaptive: every curve of the geometry follows the previous iteration's size field.
// The density mesh is the previous grid, so its nodes on a curve of the geometry are the nodes the
// previous discretisation put there: the boundary nodes (ends of the edges used by one triangle),
// and the interior nodes that lie on an interface between two materials or on an internal curve.
// Both become extra samples of data_input's spacing function, so every piece of the ORIGINAL
// geometry — outer boundary, holes and interfaces alike — is re-discretised at min(h0-based rules,
// density h there), graded like the feature-size samples (curves get points on the exact curve;
// straight pieces keep their ends and are split). An interface is one piece of the model, shared
// by the loops of both regions, so it is discretised once and both regions get the same nodes.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::data_input {

struct BoundaryModel;

using SpacingSample = std::pair<Vec2, double>;

struct DensityNodes {
  std::vector<SpacingSample> boundary;  // (p, h) of the density mesh's boundary nodes
  std::vector<SpacingSample> interior;  // every other node: the candidates for interfaces
};

// The density mesh in PATH (formats/density.md), its nodes split into boundary and interior;
// InputError naming the file when it cannot be read.
DensityNodes read_density_nodes(const std::string& path);

// (p, h) for every boundary node of the density mesh in PATH.
std::vector<SpacingSample> density_boundary_samples(const std::string& path);

// A density node lies on a piece when its distance to the exact curve is at most this fraction of
// its h: a node of the previous discretisation is on the curve to rounding, and every other node of
// a sound mesh is at least a fraction of an edge (about half its h) away from it.
inline constexpr double on_curve_fraction = 0.05;

// The candidates that lie on a piece of MODEL (within on_curve_fraction of their h), in their
// order. Candidates with h >= h0 are skipped: the spacing function ignores them.
std::vector<SpacingSample> samples_on_pieces(const BoundaryModel& model, const std::vector<SpacingSample>& candidates);

}  // namespace offsetmesh::data_input
