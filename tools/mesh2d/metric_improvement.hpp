// Triangulating in the metric (--metric anisotropic): the CDT of the deployed nodes is improved by
// metric-aware edge flips and smoothing, and its quality measured in the metric.
//   - Quality of a triangle in the metric M (at its centroid): q = 4 sqrt(3) A_M / sum e_i^T M e_i,
//     A_M = sqrt(det M) A its area in the metric (1 for a unit equilateral triangle of the metric,
//     0 for a flat one), and its radius ratio 2r/R after mapping by M^(1/2).
//   - Flips: an interior edge that is no boundary, interface or slit segment is swapped when the
//     smaller q of its two triangles rises (each triangle measured in M at its own centroid, as
//     the quality is reported), until no flip raises it; each flip raises the ascending list of
//     all q, so the flips cannot cycle.
//   - Smoothing: each interior node (never a boundary or fixed node) moves towards the mean of the
//     apexes of the unit equilateral triangles of the metric on its link edges, when that keeps its
//     star valid, raises the star's sum of q and keeps its smallest q at least min(before, 0.5).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/region_mesh_file.hpp"
#include "tools/mesh2d/metric_field.hpp"

namespace offsetmesh::mesh2d {

struct MetricQuality {
  std::size_t triangles = 0;
  double mean_quality = 0, min_quality = 0;            // q = 4 sqrt(3) A_M / sum e^T M e
  double mean_radius_ratio = 0, min_radius_ratio = 0;  // 2r/R in the metric
  double mean_edge_length = 0;                         // mean metric length of the interior edges
  std::string summary() const;
};

// q of triangle a, b, c (counter-clockwise; clockwise gives q < 0) in metric m.
double metric_triangle_quality(const Metric& m, Vec2 a, Vec2 b, Vec2 c);

MetricQuality compute_metric_quality(const std::vector<Vec2>& nodes, const std::vector<Triangle>& triangles,
                                     const MetricField& metric);

struct MetricImprovementOptions {
  int sweeps = 6;  // rounds of (flips until none improves, one smoothing sweep), then flips again;
                   // 0: the CDT as it is
};

struct MetricImprovementStats {
  std::size_t flips = 0, moves = 0;
  std::size_t flip_cap_hits = 0;  // flip passes stopped by the cap (max_flips_per_triangle x triangles)
};

// Improves `mesh` (its triangles and interior node positions) in the metric; boundary edges and
// the nodes of origin boundary and fixed stay.
MetricImprovementStats improve_in_metric(RegionMesh& mesh, const MetricField& metric, const MetricImprovementOptions& options = {});

}  // namespace offsetmesh::mesh2d
