#include "tools/data_input/metric_resampling.hpp"

#include <algorithm>
#include <cstdint>
#include <map>

#include "formats/density_file.hpp"
#include "libcommon/metric.hpp"

namespace offsetmesh::data_input {

DensityNodes read_density_nodes_in_metric(const std::string& path) {
  const DensityField density = read_density_file(path);
  // Edges of one triangle lie on the boundary; each boundary node's boundary neighbours.
  std::map<std::pair<int, int>, int> uses;
  for (const Triangle& t : density.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  std::vector<std::vector<int>> neighbours(density.nodes.size());
  for (const auto& [edge, count] : uses)
    if (count == 1) {
      neighbours[edge.first].push_back(edge.second);
      neighbours[edge.second].push_back(edge.first);
    }
  DensityNodes nodes;
  for (std::size_t i = 0; i < density.nodes.size(); ++i) {
    const Vec2 p = density.nodes[i];
    if (neighbours[i].empty()) {
      nodes.interior.push_back({p, density.h[i]});
      continue;
    }
    double h = density.h[i];
    if (density.anisotropic()) {
      // The boundary's direction at the node: unit directions to its neighbours, the second
      // (and any further) reversed so that both point along the boundary the same way.
      Vec2 tangent{0, 0};
      const Vec2 first = p - density.nodes[neighbours[i][0]];
      for (int j : neighbours[i]) {
        Vec2 d = p - density.nodes[j];
        const double len = norm(d);
        if (!(len > 0)) continue;
        d = d / len;
        tangent = tangent + (dot(d, first) >= 0 ? d : d * -1.0);
      }
      const double len = norm(tangent);
      if (len > 0) h = 1 / metric_length(density.metric[i], tangent / len);
    }
    nodes.boundary.push_back({p, h});
  }
  return nodes;
}

}  // namespace offsetmesh::data_input
