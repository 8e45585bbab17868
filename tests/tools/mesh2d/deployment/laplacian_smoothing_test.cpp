// Laplacian smoothing (2.9): only deployed nodes move, towards their neighbours' centroid.
#include <gtest/gtest.h>

#include "tools/mesh2d/laplacian_smoothing.hpp"

namespace offsetmesh::mesh2d {
namespace {

TEST(DeploymentLaplacianSmoothing, InteriorNodeMovesToCentroidBoundaryStays) {
  // Square with one interior node off centre; four triangles around it (CCW).
  std::vector<DeployedNode> nodes{{{0, 0}, NodeOrigin::boundary, 0, 0},
                                  {{2, 0}, NodeOrigin::boundary, 0, 1},
                                  {{2, 2}, NodeOrigin::boundary, 0, 2},
                                  {{0, 2}, NodeOrigin::boundary, 0, 3},
                                  {{1.6, 0.7}, NodeOrigin::layer, 1, -1}};
  const std::vector<Triangle> tris{{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  smooth_deployed_nodes(nodes, tris, {1, 1.0});
  EXPECT_NEAR(nodes[4].position.x, 1.0, 1e-12);
  EXPECT_NEAR(nodes[4].position.y, 1.0, 1e-12);
  EXPECT_EQ(nodes[0].position, (Vec2{0, 0}));
  EXPECT_EQ(nodes[2].position, (Vec2{2, 2}));
  // Fixed nodes never move either.
  nodes[4].origin = NodeOrigin::fixed;
  nodes[4].position = {1.6, 0.7};
  smooth_deployed_nodes(nodes, tris);
  EXPECT_EQ(nodes[4].position, (Vec2{1.6, 0.7}));
}

}  // namespace
}  // namespace offsetmesh::mesh2d
