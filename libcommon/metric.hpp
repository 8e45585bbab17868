// The metric of anisotropic sizing: a symmetric positive definite 2x2 tensor M. An edge e is unit
// in the metric when its metric length sqrt(e^T M e) is 1, so the unit ball of M is the ellipse
// whose semi-axes are the wanted edge lengths along M's eigenvectors. M = I / h^2 is the isotropic
// size h. Spec of its file form: formats/density.md.
#pragma once

#include <cmath>

#include "libcommon/geometry.hpp"

namespace offsetmesh {

struct Metric {
  double m11 = 0, m12 = 0, m22 = 0;  // [[m11, m12], [m12, m22]]
};

inline Metric isotropic_metric(double h) { return {1 / (h * h), 0, 1 / (h * h)}; }

inline double determinant(const Metric& m) { return m.m11 * m.m22 - m.m12 * m.m12; }

// Eigenvalues, smaller first (stable for nearly isotropic tensors).
struct MetricEigenvalues {
  double low = 0, high = 0;
};
inline MetricEigenvalues eigenvalues(const Metric& m) {
  const double mean = 0.5 * (m.m11 + m.m22);
  const double radius = std::hypot(0.5 * (m.m11 - m.m22), m.m12);
  return {mean - radius, mean + radius};
}

// Positive definite with both eigenvalues finite and > 0, and the smaller one not lost to
// rounding against the larger (relative 1e-14), so the spacings 1/sqrt(lambda) are meaningful.
inline bool is_positive_definite(const Metric& m) {
  if (!std::isfinite(m.m11) || !std::isfinite(m.m12) || !std::isfinite(m.m22)) return false;
  const MetricEigenvalues e = eigenvalues(m);
  return e.low > 0 && e.high > 0 && std::isfinite(e.high) && e.low > 1e-14 * e.high;
}

// The shortest edge length the metric asks for (along the eigenvector of the larger eigenvalue):
// an isotropic mesh of this size meets the metric everywhere.
inline double shortest_spacing(const Metric& m) { return 1 / std::sqrt(eigenvalues(m).high); }

// The longest edge length the metric asks for (along the eigenvector of the smaller eigenvalue).
inline double longest_spacing(const Metric& m) { return 1 / std::sqrt(eigenvalues(m).low); }

// The metric of eigenvalues `high` along the unit vector (cos, sin) and `low` across it:
// high a a^T + low b b^T, b = a turned by 90 degrees.
inline Metric metric_from_eigen(double high, double low, double cos, double sin) {
  return {high * cos * cos + low * sin * sin, (high - low) * cos * sin, high * sin * sin + low * cos * cos};
}

// Metric length of the vector e: sqrt(e^T M e).
inline double metric_length(const Metric& m, Vec2 e) {
  return std::sqrt(m.m11 * e.x * e.x + 2 * m.m12 * e.x * e.y + m.m22 * e.y * e.y);
}

}  // namespace offsetmesh
