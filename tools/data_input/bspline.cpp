#include "tools/data_input/bspline.hpp"

#include <algorithm>
#include <array>

namespace offsetmesh::data_input {

namespace {
// Arc-length table resolution: intervals per knot span. With 5-point Gauss-Legendre on each, the
// table is accurate far below the 10% spacing tolerance; Newton steps then make the inverse exact.
constexpr int table_intervals_per_span = 32;
constexpr int newton_steps = 8;
constexpr double newton_tolerance_rel = 1e-14;

constexpr std::array<double, 5> gauss_x{-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                        0.9061798459386640};
constexpr std::array<double, 5> gauss_w{0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                        0.4786286704993665, 0.2369268850561891};
}  // namespace

BSplineCurve::BSplineCurve(std::vector<Vec2> control, int degree, bool closed)
    : control_(std::move(control)), degree_(degree) {
  const int p = degree_;
  if (closed) {
    for (int i = 0; i < p; ++i) control_.push_back(control_[i]);
    const int m = int(control_.size()) + p + 1;
    for (int i = 0; i < m; ++i) knots_.push_back(double(i));
  } else {
    const int n = int(control_.size());
    const int interior = n - p - 1;
    for (int i = 0; i <= p; ++i) knots_.push_back(0.0);
    for (int i = 1; i <= interior; ++i) knots_.push_back(double(i));
    for (int i = 0; i <= p; ++i) knots_.push_back(double(interior + 1));
  }
  // Arc-length table over the parameter domain.
  const double u0 = u_begin(), u1 = u_end();
  const int intervals = int(std::lround(u1 - u0)) * table_intervals_per_span;
  table_u_.push_back(u0);
  table_s_.push_back(0.0);
  for (int i = 1; i <= intervals; ++i) {
    const double u = i == intervals ? u1 : u0 + (u1 - u0) * double(i) / intervals;
    table_s_.push_back(table_s_.back() + arc_length_between(table_u_.back(), u));
    table_u_.push_back(u);
  }
}

int BSplineCurve::span_of(double u) const {
  const int lo = degree_, hi = int(knots_.size()) - degree_ - 2;
  if (u >= knots_[hi + 1]) return hi;
  const auto it = std::upper_bound(knots_.begin() + lo, knots_.begin() + hi + 1, u);
  return std::max(lo, int(it - knots_.begin()) - 1);
}

Vec2 BSplineCurve::evaluate(double u) const {
  // de Boor's algorithm.
  const int p = degree_, k = span_of(u);
  std::array<Vec2, max_bspline_degree + 1> d;
  for (int j = 0; j <= p; ++j) d[j] = control_[j + k - p];
  for (int r = 1; r <= p; ++r)
    for (int j = p; j >= r; --j) {
      const double a0 = knots_[j + k - p], a1 = knots_[j + 1 + k - r];
      const double alpha = (u - a0) / (a1 - a0);
      d[j] = d[j - 1] * (1.0 - alpha) + d[j] * alpha;
    }
  return d[p];
}

Vec2 BSplineCurve::derivative(double u) const {
  // The derivative is a degree p-1 spline with control points p (P_{i+1} - P_i) / (t_{i+p+1} - t_{i+1}).
  const int p = degree_, k = span_of(u);
  std::array<Vec2, max_bspline_degree> q;
  for (int j = 0; j < p; ++j) {
    const int i = j + k - p;
    q[j] = (control_[i + 1] - control_[i]) * (double(p) / (knots_[i + p + 1] - knots_[i + 1]));
  }
  // de Boor on the derivative's control points with the same knots (degree p-1, same span).
  for (int r = 1; r <= p - 1; ++r)
    for (int j = p - 1; j >= r; --j) {
      const double a0 = knots_[j + k - p + 1], a1 = knots_[j + 1 + k - r];
      const double alpha = (u - a0) / (a1 - a0);
      q[j] = q[j - 1] * (1.0 - alpha) + q[j] * alpha;
    }
  return q[p - 1];
}

double BSplineCurve::arc_length_between(double u0, double u1) const {
  const double half = 0.5 * (u1 - u0), mid = 0.5 * (u0 + u1);
  double sum = 0;
  for (std::size_t i = 0; i < gauss_x.size(); ++i) sum += gauss_w[i] * norm(derivative(mid + half * gauss_x[i]));
  return sum * half;
}

Vec2 BSplineCurve::point_at(double s) const {
  if (s <= 0) return evaluate(u_begin());
  if (s >= length()) return evaluate(u_end());
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s);
  const std::size_t j = std::size_t(it - table_s_.begin()) - 1;
  const double ua = table_u_[j], ub = table_u_[j + 1];
  const double sa = table_s_[j], sb = table_s_[j + 1];
  // Newton on s(u) = sa + integral_{ua}^{u} |C'|, safeguarded by the interval [ua, ub].
  double u = sb > sa ? ua + (ub - ua) * (s - sa) / (sb - sa) : ua;
  for (int step = 0; step < newton_steps; ++step) {
    const double f = sa + arc_length_between(ua, u) - s;
    const double speed = norm(derivative(u));
    if (std::fabs(f) <= newton_tolerance_rel * length() || speed <= 0) break;
    u = std::clamp(u - f / speed, ua, ub);
  }
  return evaluate(u);
}

std::vector<Vec2> BSplineCurve::extent_points() const {
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < table_u_.size(); ++i) points.push_back(evaluate(table_u_[i]));
  return points;
}

}  // namespace offsetmesh::data_input
