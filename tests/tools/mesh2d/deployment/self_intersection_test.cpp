// Self-intersection (2.6.1): a terminal loop, an overlap, centre lines and their filtering.
#include <gtest/gtest.h>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/self_intersection.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::ConstantSizeFixture;
using deploy_test::make_row_loop;

TEST(DeploymentSelfIntersection, TerminalLoopIsCutOffAndCollapsed) {
  // A clockwise square whose bottom row runs back over itself in a small loop near x = 5.
  const RowLoop loop = make_row_loop({{0, 0}, {0, 10}, {10, 10}, {10, 0}, {4, 0}, {6, 2}, {6, -1}, {2, 0}}, true);
  const SelfIntersectionSplit split = split_self_intersections(loop);
  EXPECT_EQ(split.crossings, 1u);
  ASSERT_EQ(split.loops.size(), 1u);
  ASSERT_EQ(split.overlaps.size(), 1u);
  EXPECT_TRUE(split.loops[0].encloses_unmeshed);
  EXPECT_LT(signed_area(split.loops[0].points), -99);  // the square, minus nothing, plus the dip
  EXPECT_NEAR(std::fabs(signed_area(split.overlaps[0])), 2.0, 1e-9);  // triangle (6,0) (4,0) (6,2)
}

TEST(DeploymentSelfIntersection, OverlapSplitsTheRowIntoIndependentLoops) {
  // A clockwise strip whose top and bottom rows crossed between x = 5.33 and x = 7.33.
  const RowLoop loop =
      make_row_loop({{0, 0}, {0, 2}, {4, 2}, {6, 0.5}, {10, 2}, {10, 0}, {6, 1.5}, {4, 0}}, true);
  const SelfIntersectionSplit split = split_self_intersections(loop);
  EXPECT_EQ(split.crossings, 2u);
  ASSERT_EQ(split.loops.size(), 2u);
  ASSERT_EQ(split.overlaps.size(), 1u);
  for (const RowLoop& l : split.loops) {
    EXPECT_TRUE(l.encloses_unmeshed);
    EXPECT_LT(signed_area(l.points), 0);
  }
  // The lens: both crossing points are on it.
  double xmin = 1e9, xmax = -1e9;
  for (const Vec2& p : split.overlaps[0]) {
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
  }
  EXPECT_NEAR(xmin, 16.0 / 3, 1e-9);
  EXPECT_NEAR(xmax, 22.0 / 3, 1e-9);
}

TEST(DeploymentSelfIntersection, OverlapOfAHoleLoopKeepsTheEnclosedPocket) {
  // A counter-clockwise (meshed-inside) C whose two tips crossed: the pocket inside the C is
  // unmeshed and becomes an island (clockwise); the doubly covered lens is an overlap.
  // Lower arm's tip is a finger x in [9, 10] rising to y = 8 through the upper arm (y in [7, 10]).
  const RowLoop c = make_row_loop(
      {{0, 0}, {10, 0}, {10, 8}, {9, 8}, {9, 3}, {3, 3}, {3, 7}, {11, 7}, {11, 10}, {0, 10}}, false);
  ASSERT_GT(signed_area(c.points), 0);
  const SelfIntersectionSplit split = split_self_intersections(c);
  EXPECT_EQ(split.crossings, 2u);
  int islands = 0, meshed = 0;
  for (const RowLoop& l : split.loops) (l.encloses_unmeshed ? islands : meshed)++;
  EXPECT_EQ(meshed, 1);
  EXPECT_EQ(islands, 1);
  ASSERT_EQ(split.overlaps.size(), 1u);
  EXPECT_NEAR(std::fabs(signed_area(split.overlaps[0])), 1.0, 1e-9);  // the finger tip [9,10] x [7,8]
  for (const RowLoop& l : split.loops)
    if (l.encloses_unmeshed) EXPECT_NEAR(signed_area(l.points), -24.0, 1e-9);  // pocket [3,9] x [3,7]
}

TEST(DeploymentSelfIntersection, CentreLineOfAThinLensIsSampledAtH) {
  ConstantSizeFixture h(1.0);
  std::vector<Vec2> lens;
  for (int i = 0; i <= 10; ++i) lens.push_back({static_cast<double>(i), 0.1 * std::sin(M_PI * i / 10)});
  for (int i = 9; i >= 1; --i) lens.push_back({static_cast<double>(i), -0.1 * std::sin(M_PI * i / 10)});
  const auto line = centre_line(lens, h.blended, 1);
  EXPECT_GE(line.size(), 10u);
  EXPECT_LE(line.size(), 12u);
  for (const Vec2& p : line) EXPECT_NEAR(p.y, 0, 1e-9);
  EXPECT_NEAR(line.front().x, 0, 1e-9);
  EXPECT_NEAR(line.back().x, 10, 1e-9);
}

TEST(DeploymentSelfIntersection, CollapsedPointsNearThePreviousRowAreRemoved) {
  ConstantSizeFixture h(1.0);
  DeploymentOptions opt;
  std::vector<Vec2> lens;
  for (int i = 0; i <= 10; ++i) lens.push_back({static_cast<double>(i), 0.1 * std::sin(M_PI * i / 10)});
  for (int i = 9; i >= 1; --i) lens.push_back({static_cast<double>(i), -0.1 * std::sin(M_PI * i / 10)});
  // The previous row passes 0.2 below the lens for x < 5 (within h/3), 0.5 below it for x > 5.
  const SegmentGrid previous({{{-1, -0.2}, {5, -0.2}, 0, 0}, {{5, -0.5}, {11, -0.5}, 0, 1}});
  const auto kept = collapse_overlap(lens, h.blended, 1, opt, &previous);
  ASSERT_FALSE(kept.empty());
  for (const Vec2& p : kept) EXPECT_GT(p.x, 5 - 1e-9);
  // Distance-checked: no two collapsed points closer than h/2.
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) EXPECT_GE(distance(kept[i], kept[i + 1]), 0.5);
}

TEST(DeploymentSelfIntersection, WindingNumber) {
  const std::vector<Vec2> ccw{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(winding_number({0.5, 0.5}, ccw), 1);
  EXPECT_EQ(winding_number({1.5, 0.5}, ccw), 0);
  const std::vector<Vec2> cw(ccw.rbegin(), ccw.rend());
  EXPECT_EQ(winding_number({0.5, 0.5}, cw), -1);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
