// Angle tolerance (2.5): sharp vertices leave the row as secondary points; sharper ones also snap
// their neighbours together.
#include <gtest/gtest.h>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/angle_tolerance.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::make_row_loop;

TEST(DeploymentAngleTolerance, InteriorAngleIsMeasuredOnTheUnmeshedSide) {
  EXPECT_NEAR(interior_angle_deg({0, 0}, {0, 1}, {1, 1}), 90, 1e-12);   // clockwise square corner
  EXPECT_NEAR(interior_angle_deg({0, 0}, {1, 0}, {1, 1}), 270, 1e-12);  // square hole corner
  EXPECT_NEAR(interior_angle_deg({0, 0}, {1, 0}, {2, 0}), 180, 1e-12);
}

// A clockwise row with one vertex at the apex of a wedge of the given half-angle.
RowLoop wedge_row(double apex_angle_deg) {
  const double t = apex_angle_deg * M_PI / 360.0;  // half angle
  // Apex at (0, 0) pointing left, arms to the right: ... (3, 3 tan t) -> apex -> (3, -3 tan t) ...
  return make_row_loop({{0, 0}, {3, 3 * std::tan(t)}, {6, 3 * std::tan(t)}, {6, -3 * std::tan(t)}, {3, -3 * std::tan(t)}},
                       true);
}

TEST(DeploymentAngleTolerance, VertexUnderSixtyDegreesBecomesSecondary) {
  DeploymentOptions opt;
  RowLoop loop = wedge_row(50);
  ASSERT_TRUE(signed_area(loop.points) < 0);
  ASSERT_NEAR(interior_angle_deg(loop.points[4], loop.points[0], loop.points[1]), 50, 1e-9);
  std::vector<Vec2> secondary;
  EXPECT_EQ(apply_angle_tolerance(loop, opt, secondary), 1u);
  ASSERT_EQ(secondary.size(), 1u);
  EXPECT_EQ(secondary[0], (Vec2{0, 0}));
  EXPECT_EQ(loop.size(), 4u);  // neighbours kept apart
}

TEST(DeploymentAngleTolerance, VertexUnderFortyFiveDegreesAlsoSnapsItsNeighbours) {
  DeploymentOptions opt;
  RowLoop loop = wedge_row(30);
  std::vector<Vec2> secondary;
  apply_angle_tolerance(loop, opt, secondary);
  ASSERT_GE(secondary.size(), 1u);
  EXPECT_EQ(secondary[0], (Vec2{0, 0}));
  // The two arms' first points are now one point on the axis.
  bool merged = false;
  for (const Vec2& p : loop.points) merged |= std::fabs(p.x - 3) < 1e-12 && std::fabs(p.y) < 1e-12;
  EXPECT_TRUE(merged);
  EXPECT_EQ(loop.size(), 3u);
}

TEST(DeploymentAngleTolerance, WideAnglesAndTrianglesAreLeftAlone) {
  DeploymentOptions opt;
  RowLoop loop = wedge_row(70);
  std::vector<Vec2> secondary;
  EXPECT_EQ(apply_angle_tolerance(loop, opt, secondary), 0u);
  EXPECT_EQ(loop.size(), 5u);
  RowLoop tri = make_row_loop({{0, 0}, {0, 1}, {5, 0}}, true);  // left to termination (2.7)
  EXPECT_EQ(apply_angle_tolerance(tri, opt, secondary), 0u);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
