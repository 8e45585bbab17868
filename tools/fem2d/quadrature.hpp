// Quadrature rules: Dunavant's 7-point rule on triangles (exact for degree 5, used for expression
// data and error norms) and 3-point Gauss on edges (exact for degree 5).
#pragma once

#include <array>
#include <cmath>

namespace offsetmesh::fem2d {

struct TrianglePoint {
  double l0, l1, l2;  // barycentric coordinates
  double w;           // weight; the weights sum to 1 (multiply by the area)
};

inline const std::array<TrianglePoint, 7>& triangle_rule_degree5() {
  static const std::array<TrianglePoint, 7> rule = [] {
    const double a1 = 0.059715871789769820, b1 = 0.470142064105115090, w1 = 0.132394152788506181;
    const double a2 = 0.797426985353087322, b2 = 0.101286507323456339, w2 = 0.125939180544827153;
    return std::array<TrianglePoint, 7>{{{1.0 / 3, 1.0 / 3, 1.0 / 3, 0.225},
                                         {a1, b1, b1, w1}, {b1, a1, b1, w1}, {b1, b1, a1, w1},
                                         {a2, b2, b2, w2}, {b2, a2, b2, w2}, {b2, b2, a2, w2}}};
  }();
  return rule;
}

struct EdgePoint {
  double s;  // position along the edge, 0..1
  double w;  // weight; the weights sum to 1 (multiply by the length)
};

inline const std::array<EdgePoint, 3>& edge_rule_degree5() {
  static const std::array<EdgePoint, 3> rule = [] {
    const double d = 0.5 * std::sqrt(0.6);
    return std::array<EdgePoint, 3>{{{0.5 - d, 5.0 / 18}, {0.5, 8.0 / 18}, {0.5 + d, 5.0 / 18}}};
  }();
  return rule;
}

}  // namespace offsetmesh::fem2d
