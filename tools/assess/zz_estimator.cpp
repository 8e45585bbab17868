#include "tools/assess/zz_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "libcommon/error.hpp"
#include "tools/assess/grid_fields.hpp"

namespace offsetmesh::assess {

ZzEstimate zz_estimate(const Grid& grid, const std::vector<double>& T) {
  const auto areas = triangle_areas(grid);
  const auto grad = element_gradients(grid, T);
  const auto adjacency = node_triangles(grid);
  const bool by_material = grid.triangle_material.size() == grid.triangles.size();
  auto material = [&](int k) { return by_material ? grid.triangle_material[k] : 0; };

  ZzEstimate estimate;
  estimate.eta.resize(grid.triangles.size());
  double sum_sq = 0, grad_sq = 0;
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const double area = std::fabs(areas[k]);
    grad_sq += area * dot(grad[k], grad[k]);
    // Recovered gradient at each vertex, from the vertex's triangles of K's material, minus grad T_h.
    Vec2 e[3];
    for (int v = 0; v < 3; ++v) {
      const int node = grid.triangles[k][v];
      Vec2 sum;
      double weight = 0;
      for (int a = adjacency.offset[node]; a < adjacency.offset[node + 1]; ++a) {
        const int other = adjacency.triangle[a];
        if (material(other) != material(static_cast<int>(k))) continue;
        const double w = std::fabs(areas[other]);
        sum += grad[other] * w;
        weight += w;
      }
      const Vec2 recovered = weight > 0 ? sum / weight : grad[k];
      e[v] = recovered - grad[k];
    }
    // e is linear on K: integral of |e|^2 = |K|/12 (sum |e_i|^2 + |sum e_i|^2)  (P1 mass matrix).
    const Vec2 s = e[0] + e[1] + e[2];
    const double integral = area / 12.0 * (dot(e[0], e[0]) + dot(e[1], e[1]) + dot(e[2], e[2]) + dot(s, s));
    estimate.eta[k] = std::sqrt(std::max(0.0, integral));
    sum_sq += integral;
  }
  estimate.gradient_norm = std::sqrt(grad_sq);
  double total_area = 0;
  for (double a : areas) total_area += std::fabs(a);
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const double noise = zz_noise_fraction * estimate.gradient_norm * std::sqrt(std::fabs(areas[k]) / total_area);
    if (estimate.eta[k] < noise) {
      sum_sq -= estimate.eta[k] * estimate.eta[k];
      estimate.eta[k] = 0;
    }
  }
  estimate.total = std::sqrt(std::max(0.0, sum_sq));
  return estimate;
}

std::vector<double> zz_size(const Grid& grid, const ZzEstimate& estimate, const ZzTarget& target,
                            const SizeLimits& limits) {
  require(target.relative_error.has_value() != target.nodes.has_value(),
          "zz criterion: give exactly one of a target error and a target node count");
  const double eta_sum = std::accumulate(estimate.eta.begin(), estimate.eta.end(), 0.0);
  double eta_star = 0;
  if (target.nodes) {
    require(*target.nodes >= 1, "zz criterion: the target node count must be >= 1 (got " +
                                    std::to_string(*target.nodes) + ")");
    eta_star = eta_sum / (triangles_per_node * static_cast<double>(*target.nodes));
  } else {
    require(*target.relative_error > 0, "zz criterion: the target error must be > 0 (got " +
                                            std::to_string(*target.relative_error) + ")");
    const double absolute = *target.relative_error * estimate.gradient_norm;
    eta_star = eta_sum > 0 ? absolute * absolute / eta_sum : 0;
  }

  const auto areas = triangle_areas(grid);
  std::vector<double> density_sum(grid.nodes.size(), 0.0), weight(grid.nodes.size(), 0.0);
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const double area = std::fabs(areas[k]);
    const double hk = equilateral_edge_for_area(area);
    // eta_K = 0 (P1 exact there) or eta* = 0 (nothing to do anywhere): as coarse as allowed.
    double h_new = limits.max_size;
    if (estimate.eta[k] > 0 && eta_star > 0) h_new = hk * std::sqrt(eta_star / estimate.eta[k]);
    h_new = std::clamp(h_new, limits.min_size, limits.max_size);
    for (int v : grid.triangles[k]) {
      density_sum[v] += area / (h_new * h_new);
      weight[v] += area;
    }
  }
  std::vector<double> h(grid.nodes.size(), limits.max_size);
  for (std::size_t i = 0; i < h.size(); ++i)
    if (weight[i] > 0 && density_sum[i] > 0)
      h[i] = std::clamp(std::sqrt(weight[i] / density_sum[i]), limits.min_size, limits.max_size);
  return h;
}

}  // namespace offsetmesh::assess
