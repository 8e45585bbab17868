#include "tools/assess/size_gradation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "libcommon/error.hpp"

namespace offsetmesh::assess {

SizeLimits resolve_size_limits(double extent, std::optional<double> min_size, std::optional<double> max_size,
                               std::optional<double> gradation) {
  SizeLimits limits;
  limits.min_size = min_size.value_or(extent * default_min_size_fraction);
  limits.max_size = max_size.value_or(extent * default_max_size_fraction);
  limits.gradation = gradation.value_or(default_gradation);
  // An explicit minimum above the default maximum (or the reverse) moves the other default along.
  if (min_size && !max_size) limits.max_size = std::max(limits.max_size, limits.min_size);
  if (max_size && !min_size) limits.min_size = std::min(limits.min_size, limits.max_size);
  require(std::isfinite(limits.min_size) && limits.min_size > 0,
          "size limits: the minimum size must be > 0 (got " + std::to_string(limits.min_size) + "); pass --min-size");
  require(std::isfinite(limits.max_size) && limits.max_size >= limits.min_size,
          "size limits: the maximum size " + std::to_string(limits.max_size) + " is below the minimum size " +
              std::to_string(limits.min_size) + "; fix --min-size / --max-size");
  require(std::isfinite(limits.gradation) && limits.gradation >= 0,
          "size limits: the gradation must be >= 0 (got " + std::to_string(limits.gradation) + ")");
  return limits;
}

}  // namespace offsetmesh::assess
