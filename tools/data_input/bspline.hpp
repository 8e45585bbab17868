// Uniform B-spline curves of degree 1..3, open (clamped: the curve starts at the first control point
// and ends at the last) or closed (periodic: the control polygon wraps around), parametrised by arc
// length through a table of Gauss-Legendre arc-length integrals refined by Newton steps.
#pragma once

#include <vector>

#include "tools/data_input/curves.hpp"

namespace offsetmesh::data_input {

constexpr int max_bspline_degree = 3;

class BSplineCurve final : public Curve {
 public:
  // control: #control by 2; needs at least degree+1 control points (checked by the caller).
  BSplineCurve(std::vector<Vec2> control, int degree, bool closed);

  double length() const override { return table_s_.back(); }
  Vec2 point_at(double s) const override;
  std::vector<Vec2> extent_points() const override;

  // The curve and its derivative at spline parameter u in [u_begin(), u_end()].
  Vec2 evaluate(double u) const;
  Vec2 derivative(double u) const;
  double u_begin() const { return knots_[degree_]; }
  double u_end() const { return knots_[knots_.size() - 1 - degree_]; }

 private:
  int span_of(double u) const;
  double arc_length_between(double u0, double u1) const;  // Gauss-Legendre on one table interval

  std::vector<Vec2> control_;        // periodic case: the first `degree` points repeated at the end
  std::vector<double> knots_;
  int degree_;
  std::vector<double> table_u_, table_s_;  // arc length s(u) at table_u_, table_s_[0] = 0
};

}  // namespace offsetmesh::data_input
