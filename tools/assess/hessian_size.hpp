// Size fields from the recovered Hessian (hessian_recovery.hpp): the `hessian` criterion's
// isotropic size and the anisotropic metric of `--metric anisotropic`, both scaled globally so that
// the next mesh has a target node count or a target error.
//
// The rule, for P1 in the H1 seminorm. On an element with spacings h_k along the eigenvectors of
// |H| = Q diag(lambda_1, lambda_2) Q^T (lambda_1 >= lambda_2 >= 0), the interpolation error of the
// gradient along axis k is about (sum_j h_j^2 lambda_j) / h_k, so its square per unit area is
//   e^2 = (sum_j h_j^2 lambda_j)^2 sum_k 1 / h_k^2,
// and the element count per unit area is proportional to sqrt(det M), M = Q diag(1/h_k^2) Q^T.
// Minimising the integral of e^2 for a given count, pointwise (one Lagrange multiplier):
//   isotropic (h_1 = h_2 = h): e^2 = 2 h^2 (lambda_1 + lambda_2)^2, optimal h^2 = 1 / (c (lambda_1 +
//     lambda_2)): M = c tr|H| I, the same c everywhere;
//   anisotropic: h_k^2 lambda_k equal on both axes (the shape of BAMG's metric c |H|), and then the
//     size M = c (lambda_1 / lambda_2)^(1/4) |H| (W. Huang's H1 metric): a stretched element is
//     refined more than c |H| alone would, since its short side carries the long side's error.
// The constant c is the only free number, from the target:
//   nodes:  N(c) = (2 / sqrt 3) integral sqrt(det M_c)   (unit equilateral triangles, two per node)
//   error:  E(c)^2 = K integral e^2(M_c),  K = eta_ZZ^2 / integral e^2(current mesh)
// (eta_ZZ the ZZ estimate; the current mesh read as isotropic elements of their equilateral edge h_K
// for the isotropic size, and with each element's own metric, the one in which it is the unit
// equilateral triangle, for the anisotropic one).
// The metric's eigenvalues are clamped to [1 / max_size^2, 1 / min_size^2], the ratio lambda_1 /
// lambda_2 to max_anisotropy^2 first (so that the factor stays finite), and c is solved (bisection
// on log c) for the clamped field.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "formats/grid_file.hpp"
#include "libcommon/metric.hpp"
#include "tools/assess/hessian_recovery.hpp"
#include "tools/assess/size_gradation.hpp"
#include "tools/assess/zz_estimator.hpp"

namespace offsetmesh::assess {

// Default largest ratio of the longest to the shortest spacing of a metric (see
// docs/decisions.md#hessian-size-rule: 100 against 20 lowered N e^2 by 0-25%, 1000 changed nothing).
inline constexpr double default_max_anisotropy = 100.0;

struct HessianTarget {
  std::optional<double> relative_error;  // || e || / || grad T_h ||, as the ZZ estimate measures it
  std::optional<long> nodes;
};

struct HessianSizing {
  SizeLimits limits;
  double max_anisotropy = default_max_anisotropy;  // 1: isotropic
  bool anisotropic = false;
};

// One node's metric for the scale c: eigenvalues clamped as above, along the Hessian's axes.
Metric scaled_metric(const HessianEigen& e, double c, const HessianSizing& sizing);

// The metric field (#nodes) for `target`. Throws InputError when the target node count needs
// spacings below min_size (naming --target-nodes and the most nodes min_size allows), or when the
// result is not a finite positive definite metric (the spacing underflows: naming --min-size). A
// target error below what min_size allows gives the finest field and a warning. `where` names the
// input in messages.
std::vector<Metric> hessian_metric(const Grid& grid, const std::vector<Hessian>& hessians, const ZzEstimate& estimate,
                                   const HessianTarget& target, const HessianSizing& sizing, const std::string& where);

// The intersection of two metrics: the largest ellipse inside both unit ellipses (simultaneous
// reduction); isotropic metrics give the smaller size.
Metric intersect_metrics(const Metric& a, const Metric& b);

// Gradation of a metric field along the grid's edges, with the scalar rule's meaning: from node i
// to a neighbour j at distance d, each spacing of M_i (along its eigenvectors) grows to h_k + s d,
// and M_j becomes its intersection with that grown metric. For isotropic metrics this is exactly
// limit_gradation (h_j <= h_i + s d). Spacings only shrink. A sweep from the finest metrics (a
// priority queue on the shortest spacing, a node re-queued only when its metric changes by more
// than 1e-9 relative). s <= 0: no limit. metric: #nodes, modified in place.
void limit_metric_gradation(const Grid& grid, std::vector<Metric>& metric, double gradation);

}  // namespace offsetmesh::assess
