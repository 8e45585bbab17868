// Distance tolerance (2.4): snapping of close neighbours, recursive midpoint insertion.
#include <gtest/gtest.h>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/distance_tolerance.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::ConstantSizeFixture;
using deploy_test::make_row_loop;

TEST(DeploymentDistanceTolerance, NeighboursCloserThanHalfHSnapToTheirMidpoint) {
  ConstantSizeFixture h(1.0);
  DeploymentOptions opt;
  opt.placement = Placement::paper;  // the paper's 0.5 h
  RowLoop loop = make_row_loop({{0, 0}, {0, 1}, {0, 1.3}, {0, 2.3}, {1, 2.3}, {1, 0}}, true);
  snap_close_points(loop, h.blended, 1, opt);
  ASSERT_EQ(loop.size(), 5u);
  EXPECT_NEAR(loop.points[1].y, 1.15, 1e-12);
  // Also across the closing segment (last -> first).
  RowLoop wrap = make_row_loop({{0, 0}, {0, 1}, {1, 1}, {1, 0}, {0.2, 0}}, true);
  snap_close_points(wrap, h.blended, 1, opt);
  ASSERT_EQ(wrap.size(), 4u);
  EXPECT_NEAR(wrap.points[0].x, 0.1, 1e-12);
  // A cluster collapses to one point; gaps of exactly 0.5 h stay.
  RowLoop cluster = make_row_loop({{0, 0}, {0.1, 0}, {0.2, 0}, {0.3, 0}, {2, 0}, {2, 2}, {0, 2}}, true);
  snap_close_points(cluster, h.blended, 1, opt);
  EXPECT_EQ(cluster.size(), 4u);
  RowLoop even = make_row_loop({{0, 0}, {0.5, 0}, {1.0, 0}, {1.0, 0.5}}, true);
  snap_close_points(even, h.blended, 1, opt);
  EXPECT_EQ(even.size(), 4u);
  // Staggered placement snaps below staggered_snap_fraction (0.7 h).
  opt.placement = Placement::staggered;
  snap_close_points(even, h.blended, 1, opt);
  EXPECT_LT(even.size(), 4u);
}

TEST(DeploymentDistanceTolerance, WideGapsGetMidpointsUntilAllAreAtMostOneAndAHalfH) {
  ConstantSizeFixture h(1.0);
  DeploymentOptions opt;
  // Gaps 4 (-> 4 pieces of 1), 1.4 (kept), 2 (-> 2 pieces of 1), 4.6 (-> 4 pieces of 1.15).
  RowLoop loop = make_row_loop({{0, 0}, {4, 0}, {4, 1.4}, {2, 1.4}, {2, 6}}, true);
  const double closing = distance(loop.points.back(), loop.points.front());
  insert_midpoints(loop, h.blended, 1, opt);
  EXPECT_EQ(loop.size(), 5u + 3 + 0 + 1 + 3 + (closing > 6 ? 7 : 3));
  for (std::size_t i = 0; i < loop.size(); ++i)
    EXPECT_LE(distance(loop.points[i], loop.points[(i + 1) % loop.size()]), 1.5 + 1e-12);
  EXPECT_NEAR(loop.points[1].x, 1.0, 1e-12);
  EXPECT_NEAR(loop.points[2].x, 2.0, 1e-12);
}

TEST(DeploymentDistanceTolerance, SpacingFollowsTheLocalSize) {
  // h = 2 for x > 5: the same gap of 2.5 is split on the left only.
  deploy_test::FunctionSize field([](Vec2 p) { return p.x > 5 ? 2.0 : 1.0; });
  BlendedSize size;
  size.geometric = &field;
  DeploymentOptions opt;
  RowLoop loop = make_row_loop({{0, 0}, {2.5, 0}, {7, 0}, {9.5, 0}, {9.5, 1}, {0, 1}}, true);
  insert_midpoints(loop, size, 1, opt);
  int left = 0, right = 0;
  for (const Vec2& p : loop.points)
    if (p.y == 0 && (p.x < 3 || p.x > 6)) (p.x < 3 ? left : right)++;
  EXPECT_EQ(left, 3);   // 0, 1.25, 2.5
  EXPECT_EQ(right, 2);  // 7, 9.5
}

}  // namespace
}  // namespace offsetmesh::mesh2d
