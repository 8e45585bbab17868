// Helpers for the deployment tests: analytic size fields and hand-made regions.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "formats/boundary_file.hpp"
#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/node_deployment.hpp"
#include "tools/mesh2d/size_field.hpp"

namespace offsetmesh::mesh2d::deploy_test {

class FunctionSize : public SizeField {
 public:
  explicit FunctionSize(std::function<double(Vec2)> f) : f_(std::move(f)) {}
  double size_at(Vec2 p) const override { return f_(p); }

 private:
  std::function<double(Vec2)> f_;
};

// A constant field h and the BlendedSize over it (no physics field).
struct ConstantSizeFixture {
  explicit ConstantSizeFixture(double h) : field([h](Vec2) { return h; }) { blended.geometric = &field; }
  FunctionSize field;
  BlendedSize blended;
};

// Clockwise axis-aligned rectangle [x0,x1] x [y0,y1] with sides split into pieces of about h.
inline std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1, double h, bool clockwise) {
  const std::vector<Vec2> corners = clockwise ? std::vector<Vec2>{{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}}
                                              : std::vector<Vec2>{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % 4];
    const int n = std::max(1, static_cast<int>(std::lround(distance(a, b) / h)));
    for (int k = 0; k < n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return pts;
}

inline std::vector<Vec2> circle(Vec2 c, double r, double h, bool clockwise) {
  const int n = std::max(8, static_cast<int>(std::lround(2 * M_PI * r / h)));
  std::vector<Vec2> pts;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n * (clockwise ? -1 : 1);
    pts.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return pts;
}

// loops[0] the outer (clockwise), the rest holes (counter-clockwise).
inline BoundaryFile make_boundary(std::vector<std::vector<Vec2>> loops) {
  BoundaryFile b;
  b.region_id = 1;
  b.region_name = "test";
  long id = 0;
  for (std::size_t k = 0; k < loops.size(); ++k) {
    BoundaryLoop l;
    l.outer = k == 0;
    l.points = std::move(loops[k]);
    for (std::size_t i = 0; i < l.points.size(); ++i) {
      l.point_ids.push_back(id++);
      l.groups.push_back(1);
    }
    b.area -= signed_area(l.points);
    b.loops.push_back(std::move(l));
  }
  return b;
}

inline RowLoop make_row_loop(std::vector<Vec2> pts, bool encloses_unmeshed) {
  RowLoop l;
  l.points = std::move(pts);
  l.encloses_unmeshed = encloses_unmeshed;
  return l;
}

}  // namespace offsetmesh::mesh2d::deploy_test
