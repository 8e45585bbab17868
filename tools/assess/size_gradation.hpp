// The bounds every size field from assess respects: minimum and maximum target edge length, with
// defaults relative to the domain so that they scale with the geometry, and the gradation slope
// (the rule and its sweep: libcommon/size_field.hpp; assess is the stage that grades the density).
#pragma once

#include <optional>
#include <vector>

#include "libcommon/size_field.hpp"

namespace offsetmesh::assess {

// Default minimum size: extent / 1000. Below that a mesh of the domain would need ~10^6 nodes per
// unit of refinement zone; it only stops a singular gradient (a re-entrant corner) from asking for
// a node at every rounding error.
inline constexpr double default_min_size_fraction = 1.0 / 1000.0;
// Default maximum size: extent / 4. Where the field is flat the physics asks for nothing; a quarter
// of the domain still leaves a few elements across it so the next solve can see a gradient appear.
inline constexpr double default_max_size_fraction = 1.0 / 4.0;

struct SizeLimits {
  double min_size = 0;   // absolute length, > 0
  double max_size = 0;   // absolute length, >= min_size
  // The gradation slope s of libcommon/size_field.hpp (h_j <= h_i + s |x_i - x_j|), >= 0; 0: no limit.
  double gradation = default_gradation;
};

// Fills the defaults from the domain extent; explicit values win. Throws InputError when the
// resulting bounds are not 0 < min <= max or gradation is negative.
SizeLimits resolve_size_limits(double extent, std::optional<double> min_size, std::optional<double> max_size,
                               std::optional<double> gradation);

}  // namespace offsetmesh::assess
