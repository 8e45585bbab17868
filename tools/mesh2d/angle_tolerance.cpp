#include "tools/mesh2d/angle_tolerance.hpp"

#include <cmath>

namespace offsetmesh::mesh2d {

double interior_angle_deg(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = a - b, v = c - b;
  double t = std::atan2(cross(u, v), dot(u, v)) * 180.0 / M_PI;
  if (t < 0) t += 360.0;
  if (t >= 360.0) t -= 360.0;
  return t;
}

std::size_t apply_angle_tolerance(RowLoop& loop, const DeploymentOptions& options, std::vector<Vec2>& secondary) {
  return apply_angle_tolerance_with(loop, options, secondary, interior_angle_deg);
}

}  // namespace offsetmesh::mesh2d
