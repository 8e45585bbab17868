// Termination (2.7): too few points, one element, completely overlapped rows.
#include <gtest/gtest.h>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/row_termination.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::make_row_loop;

TEST(DeploymentTermination, LoopFates) {
  EXPECT_EQ(classify_loop(make_row_loop({{0, 0}, {1, 0}}, true)), LoopFate::too_few);
  EXPECT_EQ(classify_loop(make_row_loop({{0, 0}, {0, 1}, {1, 0}}, true)), LoopFate::element);
  RowLoop healthy = make_row_loop({{0, 0}, {0, 2}, {2, 2}, {2, 0}}, true);  // clockwise
  EXPECT_EQ(classify_loop(healthy), LoopFate::advance);
  // Completely overlapped (counter-clockwise although it encloses unmeshed space):
  RowLoop flipped = make_row_loop({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, true);
  flipped.parent_area = 9;  // smaller than its parent: collapsed as an overlap
  EXPECT_EQ(classify_loop(flipped), LoopFate::collapse);
  flipped.parent_area = 3;  // larger than its parent: ran back into meshed space, dropped
  EXPECT_EQ(classify_loop(flipped), LoopFate::drop);
  // A loop around meshed space is healthy counter-clockwise.
  EXPECT_EQ(classify_loop(make_row_loop({{0, 0}, {2, 0}, {2, 2}, {0, 2}}, false)), LoopFate::advance);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
