// Plain 2D geometry shared by the stages: points, polygon area and orientation, point location.
// Floating-point predicates here are for bookkeeping (areas, nesting of well-separated loops);
// mesh2d uses CGAL's exact predicates where robustness decides correctness (cgal_types.hpp).
#pragma once

#include <cmath>
#include <vector>

namespace offsetmesh {

struct Vec2 {
  double x = 0, y = 0;
  Vec2() = default;
  Vec2(double x_, double y_) : x(x_), y(y_) {}
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  Vec2 operator/(double s) const { return {x / s, y / s}; }
  Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }
  bool operator==(const Vec2& o) const = default;
};

inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }
inline double distance(Vec2 a, Vec2 b) { return norm(a - b); }
inline Vec2 perp_left(Vec2 a) { return {-a.y, a.x}; }  // rotated +90 degrees

// Twice the signed area of triangle abc: > 0 when a, b, c turn counter-clockwise.
inline double orient2d(Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); }

// Signed area of a closed polygon (last vertex connects to the first); > 0 for CCW.
double signed_area(const std::vector<Vec2>& polygon);

// Even-odd point-in-polygon test; points on the boundary give an unspecified answer.
bool point_in_polygon(Vec2 p, const std::vector<Vec2>& polygon);

// Distance from p to segment ab.
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);

// True when closed segments ab and cd share a point (collinear overlaps included).
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

struct BoundingBox {
  Vec2 min{INFINITY, INFINITY}, max{-INFINITY, -INFINITY};
  void add(Vec2 p) {
    min = {std::fmin(min.x, p.x), std::fmin(min.y, p.y)};
    max = {std::fmax(max.x, p.x), std::fmax(max.y, p.y)};
  }
  double width() const { return max.x - min.x; }
  double height() const { return max.y - min.y; }
  double largest_extent() const { return std::fmax(width(), height()); }
  bool empty() const { return !(min.x <= max.x); }
};

BoundingBox bounding_box(const std::vector<Vec2>& points);

// Triangle quality: radius ratio 2r/R (1 for equilateral, 0 for degenerate) and smallest angle.
double radius_ratio(Vec2 a, Vec2 b, Vec2 c);
double min_angle_deg(Vec2 a, Vec2 b, Vec2 c);

}  // namespace offsetmesh
