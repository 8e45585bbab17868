#include "tools/mesh2d/laplacian_smoothing.hpp"

namespace offsetmesh::mesh2d {

void smooth_deployed_nodes(std::vector<DeployedNode>& nodes, const std::vector<Triangle>& triangles,
                           const SmoothingOptions& options) {
  const std::size_t n = nodes.size();
  // CSR node -> incident triangles.
  std::vector<int> start(n + 1, 0), incident(triangles.size() * 3);
  for (const Triangle& t : triangles)
    for (int v : t) ++start[v + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < triangles.size(); ++k)
    for (int v : triangles[k]) incident[fill[v]++] = static_cast<int>(k);

  std::vector<Vec2> pos(n);
  for (std::size_t i = 0; i < n; ++i) pos[i] = nodes[i].position;
  for (int it = 0; it < options.iterations; ++it) {
    for (std::size_t i = 0; i < n; ++i) {
      if (nodes[i].origin == NodeOrigin::boundary || nodes[i].origin == NodeOrigin::fixed) continue;
      if (start[i] == start[i + 1]) continue;
      // Centroid of the neighbours: each neighbour appears in two incident triangles of an
      // interior node, so summing the other two corners of every triangle weighs them equally.
      Vec2 sum{0, 0};
      int count = 0;
      for (int k = start[i]; k < start[i + 1]; ++k)
        for (int v : triangles[incident[k]])
          if (v != static_cast<int>(i)) {
            sum += pos[v];
            ++count;
          }
      const Vec2 target = pos[i] + (sum / count - pos[i]) * options.relaxation;
      bool valid = true;
      for (int k = start[i]; k < start[i + 1] && valid; ++k) {
        const Triangle& t = triangles[incident[k]];
        Vec2 c[3];
        for (int j = 0; j < 3; ++j) c[j] = t[j] == static_cast<int>(i) ? target : pos[t[j]];
        valid = orient2d(c[0], c[1], c[2]) > 0;
      }
      if (valid) pos[i] = target;
    }
  }
  for (std::size_t i = 0; i < n; ++i) nodes[i].position = pos[i];
}

}  // namespace offsetmesh::mesh2d
