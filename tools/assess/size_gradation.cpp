#include "tools/assess/size_gradation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <string>

#include "libcommon/error.hpp"
#include "tools/assess/grid_fields.hpp"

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

void limit_gradation(const Grid& grid, std::vector<double>& h, double gradation) {
  if (gradation <= 0 || h.empty()) return;
  // Node -> neighbours in compressed-row form, from the unique edges.
  const auto edges = unique_edges(grid);
  std::vector<int> offset(grid.nodes.size() + 1, 0);
  for (const auto& e : edges) {
    ++offset[e[0] + 1];
    ++offset[e[1] + 1];
  }
  for (std::size_t i = 0; i < grid.nodes.size(); ++i) offset[i + 1] += offset[i];
  std::vector<int> neighbour(offset.back());
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (const auto& e : edges) {
    neighbour[fill[e[0]]++] = e[1];
    neighbour[fill[e[1]]++] = e[0];
  }
  using Entry = std::pair<double, int>;  // (size, node), smallest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::size_t i = 0; i < h.size(); ++i) queue.push({h[i], static_cast<int>(i)});
  while (!queue.empty()) {
    const auto [hi, i] = queue.top();
    queue.pop();
    if (hi > h[i]) continue;  // stale entry: i was lowered after this was queued
    for (int k = offset[i]; k < offset[i + 1]; ++k) {
      const int j = neighbour[k];
      const double bound = hi + gradation * distance(grid.nodes[i], grid.nodes[j]);
      if (h[j] > bound) {
        h[j] = bound;
        queue.push({bound, j});
      }
    }
  }
}

}  // namespace offsetmesh::assess
