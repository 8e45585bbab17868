// The metric field of the anisotropic mode (--metric anisotropic): a symmetric positive definite
// tensor M(x) at every point of the region (libcommon/metric.hpp), the anisotropic generalisation
// of the size field h(x). An edge e is on size where its metric length sqrt(e^T M e) is 1.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "formats/density_file.hpp"
#include "libcommon/metric.hpp"
#include "tools/mesh2d/size_field.hpp"

namespace offsetmesh::mesh2d {

// M at any point: P1 per component on a density's triangulation (the tensor form; the scalar form
// as M = I / h^2 of its P1 h, as the isotropic mode interpolates it), located as mesh2d locates h
// (libcommon/size_field.hpp's TriangleLocator: the nearest point of the triangulation outside),
// or I / hg^2 from the geometric field alone. A cap on the
// spacing (the boundary file's max_size) raises the small eigenvalue to 1 / max_size^2.
class MetricField {
 public:
  // From a density file (scalar or tensor form).
  MetricField(const DensityField& density, std::optional<double> max_size);
  // Isotropic, from a size field (the geometric background when no density is given).
  MetricField(const SizeField& size, std::optional<double> max_size);

  Metric at(Vec2 p) const;

 private:
  Metric capped(Metric m) const;
  std::unique_ptr<P1SizeField> locator_;  // the density's triangulation (and h, for a scalar density)
  std::vector<Metric> nodal_;
  const SizeField* size_ = nullptr;       // the isotropic source, when no density
  std::optional<double> max_size_;
};

// M^(1/2) (symmetric): maps the metric's unit ball to the unit disc, so that Euclidean lengths and
// angles of mapped vectors are metric lengths and angles.
struct Mat2 {
  double a11 = 1, a12 = 0, a21 = 0, a22 = 1;
  Vec2 operator*(Vec2 v) const { return {a11 * v.x + a12 * v.y, a21 * v.x + a22 * v.y}; }
};
Mat2 metric_sqrt(const Metric& m);
// M^-1 v.
Vec2 metric_inverse_times(const Metric& m, Vec2 v);

// Interior angle at b of a -> b -> c on the unmeshed (right-hand) side, in degrees in [0, 360), as
// seen after mapping by M^(1/2): the angle tolerance in the metric.
double metric_interior_angle_deg(const Metric& m, Vec2 a, Vec2 b, Vec2 c);

// Estimated number of triangles of a unit mesh of the metric on the region: the integral of
// sqrt(det M) / (sqrt(3)/4) over the region's background triangles, the area of a unit equilateral
// triangle in the metric being sqrt(3)/4. Each triangle is cut into n x n sub-triangles, M at their
// centroids, n about half its longest edge's metric length (at least 4, within a budget of 4e6
// sub-triangles for the region), so a band of short edges across a long triangle is sampled.
double estimate_metric_triangle_count(const GeometricSizeField& background, const MetricField& metric);

}  // namespace offsetmesh::mesh2d
