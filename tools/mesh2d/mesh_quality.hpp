// Per-mesh quality figures: what the tests assert, the benchmark prints and the driver reports.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "formats/common_types.hpp"

namespace offsetmesh::mesh2d {

// Edges whose length is within [edge_ratio_low, edge_ratio_high] x h(midpoint) count as "on size"
// (a factor sqrt(2) either way, 0.71 .. 1.41: docs/decisions.md#quality-targets).
inline constexpr double edge_ratio_low = 0.71;
inline constexpr double edge_ratio_high = 1.41;

struct MeshQuality {
  std::size_t nodes = 0, triangles = 0;
  std::size_t edges = 0, interior_edges = 0;
  double min_angle_deg = 0;          // smallest angle of any triangle
  double max_angle_deg = 0;          // largest angle of any triangle
  double mean_radius_ratio = 0;      // mean of 2r/R over triangles (1 = equilateral)
  double min_radius_ratio = 0;
  double area = 0;                   // sum of triangle areas
  // With a size function: share of interior edges with length / h(midpoint) in the band, and the
  // mean of that ratio. -1 when no size function was given.
  double edge_share_in_band = -1;
  double mean_edge_ratio = -1;
  // Histograms: radius ratio in 10 bins over [0, 1]; minimum angle per triangle in 6 bins of 10
  // degrees over [0, 60]; interior edge ratio length/h in 10 bins over [0, 2.5] (last bin open).
  std::array<std::size_t, 10> radius_ratio_histogram{};
  std::array<std::size_t, 6> min_angle_histogram{};
  std::array<std::size_t, 10> edge_ratio_histogram{};

  std::string summary() const;  // one line: nodes, triangles, min angle, mean radius ratio, edge share
};

// Computes the figures. `size` (optional) gives the target edge length at a point. O(T log T).
MeshQuality compute_mesh_quality(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                                 const std::function<double(Vec2)>& size = {});

}  // namespace offsetmesh::mesh2d
