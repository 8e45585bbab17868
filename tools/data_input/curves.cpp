#include "tools/data_input/curves.hpp"

#include <algorithm>

namespace offsetmesh::data_input {

Vec2 LineCurve::point_at(double s) const {
  if (s <= 0) return a_;
  if (s >= length_) return b_;
  return a_ + (b_ - a_) * (s / length_);
}

Vec2 ArcCurve::point_at(double s) const {
  const double sign = sweep_ >= 0 ? 1.0 : -1.0;
  const double angle = start_ + sign * std::clamp(s, 0.0, length()) / radius_;
  return {center_.x + radius_ * std::cos(angle), center_.y + radius_ * std::sin(angle)};
}

std::vector<Vec2> ArcCurve::extent_points() const {
  std::vector<Vec2> points{point_at(0), point_at(length())};
  // The axis extremes (angles k*pi/2) that the sweep passes through.
  const double lo = std::min(start_, start_ + sweep_), hi = std::max(start_, start_ + sweep_);
  for (double k = std::ceil(lo / (M_PI / 2)); k * (M_PI / 2) <= hi; k += 1) {
    const double angle = k * (M_PI / 2);
    points.push_back({center_.x + radius_ * std::cos(angle), center_.y + radius_ * std::sin(angle)});
  }
  return points;
}

}  // namespace offsetmesh::data_input
