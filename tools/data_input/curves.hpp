// Boundary curves parametrised by arc length: a straight segment, a circular arc (a full circle is
// an arc of sweep 2*pi) and a B-spline. Discretisation asks a curve only for its length and for the
// point at arc length s, so every point it places lies on the exact curve (to rounding).
#pragma once

#include <memory>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::data_input {

class Curve {
 public:
  virtual ~Curve() = default;
  virtual double length() const = 0;
  // Point at arc length s in [0, length()]; point_at(0) and point_at(length()) are the ends.
  virtual Vec2 point_at(double s) const = 0;
  // Straight segments keep no interior shape: their discretisation may use as few as one segment.
  virtual bool is_straight() const { return false; }
  // Points that bound the curve's extent (ends and axis extremes), for the bounding box.
  virtual std::vector<Vec2> extent_points() const = 0;
};

class LineCurve final : public Curve {
 public:
  LineCurve(Vec2 a, Vec2 b) : a_(a), b_(b), length_(distance(a, b)) {}
  double length() const override { return length_; }
  Vec2 point_at(double s) const override;
  bool is_straight() const override { return true; }
  std::vector<Vec2> extent_points() const override { return {a_, b_}; }

 private:
  Vec2 a_, b_;
  double length_;
};

// Arc of the circle (center, radius) from angle start_rad sweeping sweep_rad (> 0 counter-clockwise,
// < 0 clockwise); |sweep_rad| <= 2*pi.
class ArcCurve final : public Curve {
 public:
  ArcCurve(Vec2 center, double radius, double start_rad, double sweep_rad)
      : center_(center), radius_(radius), start_(start_rad), sweep_(sweep_rad) {}
  double length() const override { return radius_ * std::fabs(sweep_); }
  Vec2 point_at(double s) const override;
  std::vector<Vec2> extent_points() const override;
  Vec2 center() const { return center_; }
  double radius() const { return radius_; }
  double start_rad() const { return start_; }
  double sweep_rad() const { return sweep_; }

 private:
  Vec2 center_;
  double radius_, start_, sweep_;
};

}  // namespace offsetmesh::data_input
