// Discretisation of a BoundaryModel into the geometry file: every piece is split at the boundary
// resolution h0 = largest bounding-box extent / boundary_resolution, then the local feature size is
// measured and the pieces that face a narrow gap are re-discretised at the reduced, graded spacing,
// until the sizes settle. Curves get points on the exact curve, evenly spaced in arc length where
// the spacing is uniform; straight pieces keep their ends and are split evenly.
#pragma once

#include <utility>
#include <vector>

#include "tools/data_input/boundary_model.hpp"
#include "tools/data_input/feature_size.hpp"

namespace offsetmesh::data_input {

// Resource guard: a boundary resolution (or a size field) that would put more points on the
// boundary than this is refused with the estimate, unless the user raises the limit
// (data_input --max-boundary-nodes). 10^7 points is a geometry.json of about 1 GB.
inline constexpr double default_max_boundary_nodes = 10e6;

struct DiscretisationOptions {
  double max_boundary_nodes = default_max_boundary_nodes;
  FeatureSizeOptions feature;
  // A curved open piece gets at least this many segments (two arcs between the same two corners
  // must not collapse onto one chord); a closed piece at least min_segments_closed.
  int min_segments_curve = 2;
  int min_segments_closed = 3;
  // Marching step along a piece when integrating 1/h, as a fraction of the local spacing.
  double march_fraction = 0.25;
  // Extra samples (p, h) of the spacing function, e.g. the previous iteration's size field along
  // the boundary (--density, boundary_resampling.hpp); graded like the feature-size samples.
  std::vector<std::pair<Vec2, double>> spacing_samples;
};

struct DiscretisationReport {
  int iterations = 0;          // discretisation rounds (1: no gap needed a smaller spacing)
  std::size_t reduced_samples = 0;
  double min_spacing = 0;      // smallest target spacing used
};

GeometryFile discretise(const BoundaryModel& model, const DiscretisationOptions& options = {},
                        DiscretisationReport* report = nullptr);

}  // namespace offsetmesh::data_input
