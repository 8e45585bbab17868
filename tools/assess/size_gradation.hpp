// The bounds every size field from assess respects: minimum and maximum target edge length and the
// gradation limit, with defaults relative to the domain so that they scale with the geometry; and
// the gradation itself, which keeps neighbouring sizes from jumping.
#pragma once

#include <optional>
#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::assess {

// Default minimum size: extent / 1000. Below that a mesh of the domain would need ~10^6 nodes per
// unit of refinement zone; it only stops a singular gradient (a re-entrant corner) from asking for
// a node at every rounding error.
inline constexpr double default_min_size_fraction = 1.0 / 1000.0;
// Default maximum size: extent / 4. Where the field is flat the physics asks for nothing; a quarter
// of the domain still leaves a few elements across it so the next solve can see a gradient appear.
inline constexpr double default_max_size_fraction = 1.0 / 4.0;
// Default gradation: h may grow by at most 0.5 x the distance travelled (h_j <= h_i + g |x_i - x_j|),
// so two neighbours an edge apart differ by a factor of at most 1.5, which keeps Delaunay triangles
// from the offsetting well shaped across a refinement front.
inline constexpr double default_gradation = 0.5;

struct SizeLimits {
  double min_size = 0;   // absolute length, > 0
  double max_size = 0;   // absolute length, >= min_size
  double gradation = default_gradation;  // dimensionless slope, > 0; 0 or less: no gradation limit
};

// Fills the defaults from the domain extent; explicit values win. Throws InputError when the
// resulting bounds are not 0 < min <= max or gradation is negative.
SizeLimits resolve_size_limits(double extent, std::optional<double> min_size, std::optional<double> max_size,
                               std::optional<double> gradation);

// Limits the growth of a nodal size field along the grid's edges: afterwards every edge ij has
// h_j <= h_i + gradation * |x_i - x_j|, so neighbours an edge of length ~h apart differ by a factor
// of at most (1 + gradation). Sizes only decrease. Computes h_j = min over nodes i of
// (h_i + gradation * graph distance(i, j)) with a Dijkstra sweep from the smallest sizes:
// O(E log N). h: #nodes, modified in place.
void limit_gradation(const Grid& grid, std::vector<double>& h, double gradation);

}  // namespace offsetmesh::assess
