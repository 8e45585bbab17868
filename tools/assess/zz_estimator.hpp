// The Zienkiewicz-Zhu error estimate for P1 temperatures, and the size field that equidistributes
// it. Beyond the paper: the gradient rule of gradient_size.hpp refines wherever T is steep, even
// where T is linear and P1 is exact; ZZ measures how far the piecewise-constant gradient is from a
// recovered continuous one, which vanishes for a linear field.
#pragma once

#include <optional>
#include <vector>

#include "formats/grid_file.hpp"
#include "tools/assess/size_gradation.hpp"

namespace offsetmesh::assess {

struct ZzEstimate {
  std::vector<double> eta;     // #triangles: eta_K = || G(T_h) - grad T_h ||_{L2(K)}
  double total = 0;            // sqrt(sum eta_K^2), the estimate of the energy-norm error
  double gradient_norm = 0;    // || grad T_h ||_{L2(domain)}, the scale of a relative error
};

// Element errors below this fraction of the solution's gradient norm, scaled to the element's
// share of the area, are rounding noise of a field P1 represents exactly, and count as zero:
// otherwise a target node count would equidistribute the noise of a linear field.
inline constexpr double zz_noise_fraction = 1e-9;

// G is the area-weighted average of the element gradients at each node, taken separately per
// material (the gradient jumps across an interface where conductivities differ, so averaging across
// it would report an error that is not there), interpolated linearly over each triangle. eta_K is
// integrated exactly (the integrand is a quadratic). T: #nodes.
ZzEstimate zz_estimate(const Grid& grid, const std::vector<double>& T);

// What the equidistributed mesh should achieve: exactly one of the two.
struct ZzTarget {
  std::optional<double> relative_error;  // || e || / || grad T_h ||, e.g. 0.05
  std::optional<long> nodes;             // node count of the next mesh
};

// Triangles per node of a large 2D triangulation (Euler: T ~ 2N).
inline constexpr double triangles_per_node = 2.0;

// Nodal target sizes (#nodes) that equidistribute the estimated error for `target`, clamped to
// limits (no gradation here). Derivation, for P1 in the energy norm: on a triangle of size h the
// gradient error is ~ h |D^2 u| pointwise, and the triangle's area is ~ h^2, so
//   eta_K^2 ~ h^2 * (h |D^2 u|)^2,   i.e.   eta_K = c_K h_K^2.
// A new size h'_K inside K therefore gives eta' = eta_K (h'_K / h_K)^2 per new element, and K is
// covered by (h_K / h'_K)^2 new elements. Equidistribution asks every new element to carry the same
// eta*: h'_K = h_K (eta* / eta_K)^(1/2). The new element count is
//   N' = sum_K (h_K / h'_K)^2 = sum_K eta_K / eta*,
// and the new total error is E^2 = N' eta*^2 = eta* sum_K eta_K. Hence
//   target node count N:   eta* = sum_K eta_K / (triangles_per_node * N);
//   target error E:        eta* = E^2 / sum_K eta_K   (E = relative_error * || grad T_h ||).
// Element sizes are turned into nodal sizes by averaging the element densities 1/h'^2 (area
// weighted), which keeps the node count of the field. h_K is the equilateral edge of K's area.
std::vector<double> zz_size(const Grid& grid, const ZzEstimate& estimate, const ZzTarget& target,
                            const SizeLimits& limits);

}  // namespace offsetmesh::assess
