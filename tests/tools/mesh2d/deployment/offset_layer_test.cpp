// Offset of the active row (2.3) on hand-checked rows.
#include <gtest/gtest.h>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/offset_layer.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::ConstantSizeFixture;
using deploy_test::FunctionSize;
using deploy_test::make_row_loop;
using deploy_test::rectangle;

TEST(DeploymentOffset, NodeNormalIsTheBisectorPointingIntoTheRegion) {
  // Clockwise unit square: the region is inside. Corner (0,1): segments up then right.
  const Vec2 n = node_normal({0, 0}, {0, 1}, {1, 1});
  EXPECT_NEAR(n.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(n.y, -std::sqrt(0.5), 1e-12);
  // Straight segment: the right-hand normal.
  const Vec2 s = node_normal({0, 0}, {0, 1}, {0, 2});
  EXPECT_NEAR(s.x, 1, 1e-12);
  EXPECT_NEAR(s.y, 0, 1e-12);
  // A spike (slit end): continues beyond the tip.
  const Vec2 t = node_normal({0, 0}, {1, 0}, {0, 0});
  EXPECT_NEAR(t.x, 1, 1e-12);
  EXPECT_NEAR(t.y, 0, 1e-12);
}

TEST(DeploymentOffset, PaperPlacementMovesEachNodeByHAlongItsNormal) {
  ConstantSizeFixture h(1.0);
  DeploymentOptions opt;
  opt.placement = Placement::paper;
  const RowLoop square = make_row_loop(rectangle(0, 0, 10, 10, 1.0, true), true);
  const RowLoop off = offset_loop(square, h.blended, 1, opt);
  ASSERT_EQ(off.size(), square.size());
  EXPECT_TRUE(off.encloses_unmeshed);
  EXPECT_NEAR(off.parent_area, 100, 1e-9);
  for (std::size_t i = 0; i < off.size(); ++i) {
    EXPECT_NEAR(distance(off.points[i], square.points[i]), 1.0, 1e-12);
    EXPECT_TRUE(off.points[i].x > 0.7 && off.points[i].x < 9.3 && off.points[i].y > 0.7 && off.points[i].y < 9.3);
  }
  // The corner node (0,0) moved along the bisector.
  EXPECT_NEAR(off.points[0].x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(off.points[0].y, std::sqrt(0.5), 1e-12);
}

TEST(DeploymentOffset, StaggeredPlacementPutsPointsAboveEdgeMidpoints) {
  ConstantSizeFixture h(1.0);
  DeploymentOptions opt;
  opt.placement = Placement::staggered;
  const RowLoop square = make_row_loop(rectangle(0, 0, 10, 10, 1.0, true), true);
  const RowLoop off = offset_loop(square, h.blended, 1, opt);
  ASSERT_EQ(off.size(), square.size());  // convex corners add no fan points
  // Point above the first edge (0,0)-(0,1): at (sqrt(3)/2, 0.5).
  EXPECT_NEAR(off.points[0].x, std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(off.points[0].y, 0.5, 1e-12);
  // A hole (counter-clockwise): reflex corners get a fanned point along the bisector.
  const RowLoop hole = make_row_loop(rectangle(0, 0, 4, 4, 1.0, false), false);
  const RowLoop grown = offset_loop(hole, h.blended, 1, opt);
  EXPECT_EQ(grown.size(), hole.size() + 4);
  EXPECT_GT(signed_area(grown.points), signed_area(hole.points));
}

TEST(DeploymentOffset, SizeIsReevaluatedAtTheNewPointUntilItSettles) {
  // h grows with x: stepping right from x = 0, the converged step d satisfies d ~ h(d).
  FunctionSize field([](Vec2 p) { return 1.0 + 0.5 * p.x; });
  BlendedSize size;
  size.geometric = &field;
  DeploymentOptions opt;
  double used = 0;
  const Vec2 q = offset_point({0, 0}, {1, 0}, 1.0, size, 1, opt, &used);
  // Fixed point of d = 1 + d/2 is d = 2.
  EXPECT_NEAR(q.x, 2.0, 2.0 * opt.offset_convergence);
  EXPECT_NEAR(used, q.x, 1e-12);
  // With no re-evaluation the step is the size at the start.
  opt.offset_max_iterations = 0;
  EXPECT_NEAR(offset_point({0, 0}, {1, 0}, 1.0, size, 1, opt).x, 1.0, 1e-12);
}

TEST(DeploymentOffset, SlitIsOffsetOnBothSidesAndBeyondItsEnds) {
  ConstantSizeFixture h(1.0);
  DeploymentOptions opt;
  opt.placement = Placement::paper;
  const RowLoop slit = make_row_loop({{0, 0}, {4, 0}}, false);  // zero-area loop: out and back
  const RowLoop off = offset_loop(slit, h.blended, 1, opt);
  ASSERT_EQ(off.size(), 6u);
  int above = 0, below = 0, beyond = 0;
  for (const Vec2& p : off.points) {
    above += p.y > 0.99;
    below += p.y < -0.99;
    beyond += p.x < -0.99 || p.x > 4.99;
  }
  EXPECT_EQ(above, 2);
  EXPECT_EQ(below, 2);
  EXPECT_EQ(beyond, 2);
  EXPECT_GT(signed_area(off.points), 0);  // a loop around meshed space: counter-clockwise
}

}  // namespace
}  // namespace offsetmesh::mesh2d
