// formats/p1_gradients.hpp: the one copy of P1 gradients (fem2d and assess). A linear field's
// element and recovered gradients are its gradient; the recovery is the area-weighted average of
// the element gradients around a node; a degenerate triangle has no gradient.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "formats/p1_gradients.hpp"

using namespace offsetmesh;

namespace {

// The unit square split into two counter-clockwise triangles, plus a node in no triangle.
Grid square() {
  Grid g;
  g.nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {5, 5}};
  g.triangles = {{0, 1, 2}, {0, 2, 3}};
  return g;
}

}  // namespace

TEST(P1Gradients, LinearFieldIsReproducedExactly) {
  const Grid g = square();
  std::vector<double> T;
  for (Vec2 p : g.nodes) T.push_back(2 * p.x - 3 * p.y + 1);
  for (Vec2 e : element_gradients(g, T)) {
    EXPECT_NEAR(e.x, 2, 1e-14);
    EXPECT_NEAR(e.y, -3, 1e-14);
  }
  const std::vector<Vec2> r = recovered_gradients(g, T);
  ASSERT_EQ(r.size(), g.nodes.size());
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    EXPECT_NEAR(r[i].x, 2, 1e-14);
    EXPECT_NEAR(r[i].y, -3, 1e-14);
  }
  EXPECT_EQ(r.back().x, 0);  // in no triangle
  EXPECT_EQ(r.back().y, 0);
}

TEST(P1Gradients, RecoveryIsTheAreaWeightedMeanOfTheElementGradients) {
  Grid g = square();
  g.nodes[2] = {2, 1};  // the triangles now differ in area (0.5 and 1)
  const std::vector<double> T = {0, 1, 0, 4, 0};
  const std::vector<Vec2> e = element_gradients(g, T);
  const double a0 = 0.5 * orient2d(g.nodes[0], g.nodes[1], g.nodes[2]);
  const double a1 = 0.5 * orient2d(g.nodes[0], g.nodes[2], g.nodes[3]);
  const Vec2 mean = (e[0] * a0 + e[1] * a1) / (a0 + a1);
  const std::vector<Vec2> r = recovered_gradients(g, T);
  EXPECT_NEAR(r[0].x, mean.x, 1e-14);  // node 0 and node 2 are in both triangles
  EXPECT_NEAR(r[2].y, mean.y, 1e-14);
  EXPECT_NEAR(r[1].x, e[0].x, 1e-14);  // node 1 only in the first
  EXPECT_NEAR(r[3].y, e[1].y, 1e-14);  // node 3 only in the second
}

TEST(P1Gradients, DegenerateTriangleHasNoGradient) {
  Grid g;
  g.nodes = {{0, 0}, {1, 1}, {2, 2}};
  g.triangles = {{0, 1, 2}};
  const std::vector<Vec2> e = element_gradients(g, std::vector<double>{0, 1, 2});
  EXPECT_EQ(e[0].x, 0);
  EXPECT_EQ(e[0].y, 0);
}
