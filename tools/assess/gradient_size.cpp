#include "tools/assess/gradient_size.hpp"

#include <algorithm>
#include <cmath>

#include "libcommon/error.hpp"

namespace offsetmesh::assess {

double target_value_change(const std::vector<double>& T, int physics_resolution) {
  require(physics_resolution >= 1, "physics resolution must be >= 1 (got " + std::to_string(physics_resolution) +
                                       "); set physics_resolution in the problem or pass --physics-resolution");
  require(!T.empty(), "the solution has no nodal values");
  const auto [lo, hi] = std::minmax_element(T.begin(), T.end());
  return (*hi - *lo) / physics_resolution;
}

std::vector<double> gradient_size(const std::vector<Vec2>& grad, double target_change, const SizeLimits& limits) {
  std::vector<double> h(grad.size());
  for (std::size_t i = 0; i < grad.size(); ++i) {
    const double slope = norm(grad[i]);
    // target_change / slope overflows to +inf for a flat field: the clamp turns it into max_size.
    const double hp = slope > 0 ? target_change / slope : limits.max_size;
    h[i] = std::clamp(hp, limits.min_size, limits.max_size);
  }
  return h;
}

ValueChangeStatistics value_change_statistics(std::vector<double> change) {
  ValueChangeStatistics stats;
  if (change.empty()) return stats;
  const double n = static_cast<double>(change.size());
  double sum = 0, sum_sq = 0;
  for (double d : change) {
    sum += d;
    sum_sq += d * d;
    stats.max = std::max(stats.max, d);
  }
  stats.mean = sum / n;
  const double variance = std::max(0.0, sum_sq / n - stats.mean * stats.mean);
  stats.cv = stats.mean > 0 ? std::sqrt(variance) / stats.mean : 0.0;
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * n)) - 1;
  std::nth_element(change.begin(), change.begin() + rank, change.end());
  stats.p95 = change[rank];
  return stats;
}

}  // namespace offsetmesh::assess
