#include "tools/mesh2d/metric_field.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "libcommon/error.hpp"

namespace offsetmesh::mesh2d {

namespace {
// Sub-triangles per background triangle edge for the node estimate (4 x 4 = 16 per triangle).
constexpr int estimate_subdivisions = 4;
constexpr double max_estimate_subdivisions = 256;
// Sub-triangles sampled over the whole region at most (about a second of metric evaluations).
constexpr double max_estimate_samples = 4.0e6;
}  // namespace

MetricField::MetricField(const DensityField& density, std::optional<double> max_size) : max_size_(max_size) {
  require(!density.nodes.empty() && density.nodes.size() == density.h.size(), "density field: no nodes or no sizes");
  locator_ = std::make_unique<P1SizeField>(density.nodes, density.triangles, density.h);
  // A scalar density: h interpolated as the isotropic mode does, then I / h^2 (P1 on 1/h^2 would
  // pull the size towards the finest node of each triangle).
  if (!density.anisotropic()) {
    size_ = locator_.get();
    return;
  }
  nodal_ = density.metric;
}

MetricField::MetricField(const SizeField& size, std::optional<double> max_size) : size_(&size), max_size_(max_size) {}

Metric MetricField::capped(Metric m) const {
  if (!max_size_ || !(*max_size_ > 0)) return m;
  // Raise the smaller eigenvalue to 1 / max_size^2 along its own eigenvector.
  const double floor = 1 / (*max_size_ * *max_size_);
  const MetricEigenvalues e = eigenvalues(m);
  if (e.low >= floor) return m;
  if (e.high <= floor) return isotropic_metric(*max_size_);
  // Eigenvector of the smaller eigenvalue.
  Vec2 v = std::fabs(m.m12) > 0 ? Vec2{m.m12, e.low - m.m11} : (m.m11 <= m.m22 ? Vec2{1, 0} : Vec2{0, 1});
  const double len = norm(v);
  v = v / len;
  const double add = floor - e.low;
  return {m.m11 + add * v.x * v.x, m.m12 + add * v.x * v.y, m.m22 + add * v.y * v.y};
}

Metric MetricField::at(Vec2 p) const {
  if (size_ != nullptr) return capped(isotropic_metric(size_->size_at(p)));
  const FieldLocation at = locator_->field().locator().locate(p);
  const Triangle& tri = locator_->triangles()[at.triangle];
  Metric m;
  for (int k = 0; k < 3; ++k) {
    const Metric& n = nodal_[tri[k]];
    m.m11 += at.weight[k] * n.m11;
    m.m12 += at.weight[k] * n.m12;
    m.m22 += at.weight[k] * n.m22;
  }
  return capped(m);
}

Mat2 metric_sqrt(const Metric& m) {
  // For a 2x2 SPD matrix: sqrt(M) = (M + sqrt(det M) I) / sqrt(tr M + 2 sqrt(det M)).
  const double s = std::sqrt(std::max(0.0, determinant(m)));
  const double t = std::sqrt(m.m11 + m.m22 + 2 * s);
  return {(m.m11 + s) / t, m.m12 / t, m.m12 / t, (m.m22 + s) / t};
}

Vec2 metric_inverse_times(const Metric& m, Vec2 v) {
  const double det = determinant(m);
  return Vec2{m.m22 * v.x - m.m12 * v.y, -m.m12 * v.x + m.m11 * v.y} / det;
}

double metric_interior_angle_deg(const Metric& m, Vec2 a, Vec2 b, Vec2 c) {
  // cross(Su, Sv) = det(S) cross(u, v) and dot(Su, Sv) = u^T M v for S = M^(1/2).
  const Vec2 u = a - b, v = c - b;
  const double cr = std::sqrt(determinant(m)) * cross(u, v);
  const double dt = m.m11 * u.x * v.x + m.m12 * (u.x * v.y + u.y * v.x) + m.m22 * u.y * v.y;
  double t = std::atan2(cr, dt) * 180.0 / M_PI;
  if (t < 0) t += 360.0;
  if (t >= 360.0) t -= 360.0;
  return t;
}

double estimate_metric_triangle_count(const GeometricSizeField& background, const MetricField& metric) {
  const double unit_triangle_area = std::sqrt(3.0) / 4.0;
  const auto& nodes = background.nodes();
  const auto& triangles = background.triangles();
  // Subdivisions per triangle: about one per two unit lengths of its longest edge in the metric
  // at its corners and centroid (a band narrower than the triangle is sampled across), at least
  // estimate_subdivisions, within a budget of sub-triangles over the region.
  std::vector<double> wanted(triangles.size(), 0);
  double total_wanted = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!background.in_region()[t]) continue;
    const Vec2 a = nodes[triangles[t][0]], b = nodes[triangles[t][1]], c = nodes[triangles[t][2]];
    double longest = 0;
    for (const Vec2 p : {a, b, c, (a + b + c) / 3.0}) {
      const Metric m = metric.at(p);
      longest = std::max({longest, metric_length(m, b - a), metric_length(m, c - b), metric_length(m, a - c)});
    }
    wanted[t] = std::clamp(std::ceil(0.5 * longest), static_cast<double>(estimate_subdivisions), max_estimate_subdivisions);
    total_wanted += wanted[t] * wanted[t];
  }
  const double scale = total_wanted > max_estimate_samples ? std::sqrt(max_estimate_samples / total_wanted) : 1.0;
  double total = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!background.in_region()[t]) continue;
    const int n = std::max(estimate_subdivisions, static_cast<int>(wanted[t] * scale));
    const Triangle& tri = triangles[t];
    const Vec2 a = nodes[tri[0]], b = nodes[tri[1]], c = nodes[tri[2]];
    const double sub_area = std::fabs(cross(b - a, c - a)) * 0.5 / (static_cast<double>(n) * n);
    auto at = [&](double u, double v) { return a + (b - a) * (u / n) + (c - a) * (v / n); };
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        sum += std::sqrt(determinant(metric.at(at(i + 1.0 / 3, j + 1.0 / 3))));
        if (i + j < n - 1) sum += std::sqrt(determinant(metric.at(at(i + 2.0 / 3, j + 2.0 / 3))));
      }
    total += sum * sub_area / unit_triangle_area;
  }
  return total;
}

}  // namespace offsetmesh::mesh2d
