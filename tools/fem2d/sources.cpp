#include "tools/fem2d/sources.hpp"

#include <cmath>
#include <sstream>

#include "libcommon/error.hpp"
#include "tools/fem2d/quadrature.hpp"

namespace offsetmesh::fem2d {
namespace {

// Adds int_(sub-triangle) S phi_i for the P1 basis of parent triangle (p0, p1, p2); the
// sub-triangle is given by barycentric coordinates of its corners in the parent.
void add_subtriangle(const SourceModel& s, double t, const Vec2 p[3], const double bary[3][3], double sub_area,
                     double scale, double out[3]) {
  if (s.strength.is_constant()) {
    const double w = scale * s.strength.constant() * sub_area / 3;
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) out[a] += w * bary[c][a];
    return;
  }
  for (const TrianglePoint& q : triangle_rule_degree5()) {
    double l[3];
    for (int a = 0; a < 3; ++a) l[a] = q.l0 * bary[0][a] + q.l1 * bary[1][a] + q.l2 * bary[2][a];
    const Vec2 x = p[0] * l[0] + p[1] * l[1] + p[2] * l[2];
    const double w = scale * s.strength(x.x, x.y, t) * q.w * sub_area;
    for (int a = 0; a < 3; ++a) out[a] += w * l[a];
  }
}

bool inside_disc(Vec2 x, const SourceModel& s) { return distance(x, s.center) <= s.radius; }

// Integrates over sub-triangle ∩ disc: whole when its corners are inside (the disc is convex),
// skipped when it is clear of the circle, split in four otherwise; at depth 0 the centroid decides.
void integrate_disc(const SourceModel& s, double t, const Vec2 p[3], const double bary[3][3], double sub_area,
                    int depth, double scale, double out[3]) {
  Vec2 corner[3];
  int inside = 0;
  for (int c = 0; c < 3; ++c) {
    corner[c] = p[0] * bary[c][0] + p[1] * bary[c][1] + p[2] * bary[c][2];
    inside += inside_disc(corner[c], s);
  }
  if (inside == 3) return add_subtriangle(s, t, p, bary, sub_area, scale, out);
  double dmin = INFINITY;
  for (int c = 0; c < 3; ++c) dmin = std::fmin(dmin, point_segment_distance(s.center, corner[c], corner[(c + 1) % 3]));
  const bool centre_inside = orient2d(corner[0], corner[1], s.center) >= 0 && orient2d(corner[1], corner[2], s.center) >= 0 &&
                             orient2d(corner[2], corner[0], s.center) >= 0;
  if (inside == 0 && dmin > s.radius && !centre_inside) return;
  if (depth == 0) {
    if (inside_disc((corner[0] + corner[1] + corner[2]) / 3, s)) add_subtriangle(s, t, p, bary, sub_area, scale, out);
    return;
  }
  double mid[3][3];
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 3; ++a) mid[c][a] = 0.5 * (bary[c][a] + bary[(c + 1) % 3][a]);
  const double* parts[4][3] = {{bary[0], mid[0], mid[2]}, {mid[0], bary[1], mid[1]}, {mid[2], mid[1], bary[2]}, {mid[0], mid[1], mid[2]}};
  for (auto& part : parts) {
    double b[3][3];
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) b[c][a] = part[c][a];
    integrate_disc(s, t, p, b, sub_area / 4, depth - 1, scale, out);
  }
}

void add_source(const HeatModel& model, const SourceModel& s, double t, Vector& f) {
  const Grid& grid = *model.grid;
  const double identity[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (s.type == SourceType::point) {  // located once, when the model was built
    if (s.point_triangle < 0) {
      std::ostringstream m;
      m << "point source '" << s.name << "' at (" << s.center.x << ", " << s.center.y << ") lies outside the grid";
      throw InputError(m.str());
    }
    const Triangle& tri = grid.triangles[s.point_triangle];
    const double p = model.source_scale * s.strength(s.center.x, s.center.y, t);
    for (int a = 0; a < 3; ++a) f[tri[a]] += p * s.point_weight[a];
    return;
  }
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    if (s.type == SourceType::area && s.material_index >= 0 && model.triangle_material[e] != s.material_index) continue;
    const Triangle& tri = grid.triangles[e];
    const Vec2 p[3] = {grid.nodes[tri[0]], grid.nodes[tri[1]], grid.nodes[tri[2]]};
    double out[3] = {0, 0, 0};
    if (s.type == SourceType::area) {
      add_subtriangle(s, t, p, identity, model.triangle_area[e], model.source_scale, out);
    } else {
      BoundingBox box;
      for (const Vec2& q : p) box.add(q);
      if (box.min.x > s.center.x + s.radius || box.max.x < s.center.x - s.radius || box.min.y > s.center.y + s.radius ||
          box.max.y < s.center.y - s.radius)
        continue;
      integrate_disc(s, t, p, identity, model.triangle_area[e], disc_refinement_depth, model.source_scale, out);
    }
    for (int a = 0; a < 3; ++a) f[tri[a]] += out[a];
  }
}

}  // namespace

Vector assemble_source_load(const HeatModel& model, double t) {
  Vector f = Vector::Zero(static_cast<Eigen::Index>(model.grid->nodes.size()));
  for (const SourceModel& s : model.sources) add_source(model, s, t, f);
  return f;
}

std::vector<double> source_powers(const HeatModel& model, double t) {
  std::vector<double> p;
  for (const SourceModel& s : model.sources) {
    Vector f = Vector::Zero(static_cast<Eigen::Index>(model.grid->nodes.size()));
    add_source(model, s, t, f);
    p.push_back(f.sum());
  }
  return p;
}

}  // namespace offsetmesh::fem2d
