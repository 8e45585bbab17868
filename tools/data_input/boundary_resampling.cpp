#include "tools/data_input/boundary_resampling.hpp"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "formats/density_file.hpp"

namespace offsetmesh::data_input {

std::vector<std::pair<Vec2, double>> density_boundary_samples(const std::string& path) {
  const DensityField density = read_density_file(path);
  // Edge use counts keyed by (min, max) node index: an edge of one triangle lies on the boundary.
  std::unordered_map<std::uint64_t, int> uses;
  uses.reserve(density.triangles.size() * 3);
  for (const Triangle& t : density.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = static_cast<std::uint64_t>(t[k]), b = static_cast<std::uint64_t>(t[(k + 1) % 3]);
      ++uses[(std::min(a, b) << 32) | std::max(a, b)];
    }
  std::vector<bool> on_boundary(density.nodes.size(), false);
  for (const auto& [key, count] : uses)
    if (count == 1) on_boundary[key >> 32] = on_boundary[key & 0xffffffffu] = true;
  std::vector<std::pair<Vec2, double>> samples;
  for (std::size_t i = 0; i < density.nodes.size(); ++i)
    if (on_boundary[i]) samples.push_back({density.nodes[i], density.h[i]});
  return samples;
}

}  // namespace offsetmesh::data_input
