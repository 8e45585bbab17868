#include "libcommon/geometry.hpp"

#include <algorithm>

namespace offsetmesh {

double signed_area(const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return 0.0;
  // Shoelace about the first vertex keeps cancellation small for far-from-origin coordinates.
  const Vec2 o = polygon[0];
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) twice += cross(polygon[i] - o, polygon[i + 1] - o);
  return 0.5 * twice;
}

bool point_in_polygon(Vec2 p, const std::vector<Vec2>& polygon) {
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = polygon[i], b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + ab * t);
}

namespace {
int sign(double v) { return (v > 0) - (v < 0); }
bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
}  // namespace

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int d1 = sign(orient2d(c, d, a)), d2 = sign(orient2d(c, d, b));
  const int d3 = sign(orient2d(a, b, c)), d4 = sign(orient2d(a, b, d));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment(c, d, a)) return true;
  if (d2 == 0 && on_segment(c, d, b)) return true;
  if (d3 == 0 && on_segment(a, b, c)) return true;
  if (d4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

BoundingBox bounding_box(const std::vector<Vec2>& points) {
  BoundingBox box;
  for (const Vec2& p : points) box.add(p);
  return box;
}

double radius_ratio(Vec2 a, Vec2 b, Vec2 c) {
  const double la = distance(b, c), lb = distance(c, a), lc = distance(a, b);
  const double area2 = std::fabs(orient2d(a, b, c));
  if (area2 == 0.0) return 0.0;
  const double s = 0.5 * (la + lb + lc);
  const double r = 0.5 * area2 / s;             // inradius = area / semiperimeter
  const double R = la * lb * lc / (2.0 * area2);  // circumradius = abc / (4 area)
  return 2.0 * r / R;
}

double min_angle_deg(Vec2 a, Vec2 b, Vec2 c) {
  auto angle = [](Vec2 p, Vec2 q, Vec2 r) {  // angle at p
    return std::atan2(std::fabs(cross(q - p, r - p)), dot(q - p, r - p));
  };
  const double m = std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
  return m * 180.0 / M_PI;
}

}  // namespace offsetmesh
