// The paper's Fig. 3: two holes in a rectangle. Their first offsets collide: the holes' loops
// merge (a union) and the space between them becomes an island; a few layers later the merged
// loop meets the inward-moving exterior loop (a difference), which splits into two crescents; two
// more layers and the left crescent, pinched by a bump of the left hole, splits again.
#include <gtest/gtest.h>

#include <iostream>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/mesh_quality.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::ConstantSizeFixture;
using deploy_test::make_boundary;
using deploy_test::rectangle;

// Polygon corners, each side split into pieces of about h.
std::vector<Vec2> discretise(const std::vector<Vec2>& corners, double h) {
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
    const int n = std::max(1, static_cast<int>(std::lround(distance(a, b) / h)));
    for (int k = 0; k < n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return pts;
}

BoundaryFile fig3_boundary(double h) {
  // Two U-shaped holes facing each other, tips 1.2 h apart around a 3 h high cavity; the left hole
  // bulges 2.5 h towards the left wall at mid height.
  const std::vector<Vec2> left{{8, 5},  {14, 5}, {14, 6.5}, {10, 6.5}, {10, 9.5}, {14, 9.5},
                               {14, 11}, {8, 11}, {8, 9},    {5.5, 9},  {5.5, 7},  {8, 7}};
  const std::vector<Vec2> right{{15.2, 5}, {21, 5}, {21, 11}, {15.2, 11}, {15.2, 9.5}, {19, 9.5}, {19, 6.5}, {15.2, 6.5}};
  return make_boundary({rectangle(-4, -1.5, 33, 17.5, h, true), discretise(left, h), discretise(right, h)});
}

TEST(DeploymentFig3, LoopsMergeIslandFormsOuterSplitsIntoCrescentsThenLeftSplitsAgain) {
  const double h = 1.0;
  ConstantSizeFixture size(h);
  const BoundaryFile b = fig3_boundary(h);
  DeploymentOptions opt;
  DeploymentStats stats;
  const auto nodes = deploy_nodes(b, size.blended, opt, &stats);
  std::cout << "[fig3] loops per layer:";
  for (std::size_t k = 0; k < stats.loops_per_layer.size(); ++k)
    std::cout << " " << stats.loops_per_layer[k] << "(" << stats.meshed_loops_per_layer[k] << ")";
  std::cout << "; booleans " << stats.boolean_operations << ", crossings " << stats.crossings << "\n";
  const auto& layers = stats.loops_after_layer;
  ASSERT_GE(layers.size(), 3u);

  // Step 1: the holes' loops merged into one loop around meshed space, enclosing an island (a
  // loop around unmeshed space inside the cavity); the exterior loop is the third.
  ASSERT_EQ(layers[0].size(), 3u);
  int merged = 0, islands = 0;
  for (const LoopSummary& l : layers[0]) {
    if (!l.encloses_unmeshed) {
      ++merged;
      EXPECT_LT(l.box.min.x, 6.0);
      EXPECT_GT(l.box.max.x, 21.0);  // spans both holes
    } else if (l.box.max.x - l.box.min.x < 15) {
      ++islands;
      EXPECT_GT(l.box.min.x, 10.0);
      EXPECT_LT(l.box.max.x, 19.0);
      EXPECT_GT(l.box.min.y, 6.5);
      EXPECT_LT(l.box.max.y, 9.5);
    }
  }
  EXPECT_EQ(merged, 1);
  EXPECT_EQ(islands, 1);

  // The island is meshed out; later the merged loop meets the exterior loop, which splits into two
  // crescents, one either side of the holes.
  std::size_t crescents = layers.size();
  for (std::size_t k = 1; k < layers.size(); ++k) {
    bool any_meshed = false;
    for (const LoopSummary& l : layers[k]) any_meshed |= !l.encloses_unmeshed;
    if (!any_meshed && layers[k].size() == 2) {
      crescents = k;
      break;
    }
  }
  ASSERT_LT(crescents, layers.size()) << "the exterior loop never split into two crescents";
  EXPECT_GE(crescents + 1, 3u);
  EXPECT_LE(crescents + 1, 5u);  // the paper: after 4 offsets
  const double middle = 14.6;    // between the holes
  auto left_of = [&](const LoopSummary& l) { return 0.5 * (l.box.min.x + l.box.max.x) < middle; };
  EXPECT_NE(left_of(layers[crescents][0]), left_of(layers[crescents][1]));

  // Then the left crescent splits again (at the bump) while the right one stays whole.
  std::size_t split = layers.size();
  for (std::size_t k = crescents + 1; k < layers.size(); ++k) {
    int left = 0, right = 0;
    for (const LoopSummary& l : layers[k]) (left_of(l) ? left : right)++;
    if (left == 2 && right == 1) {
      split = k;
      break;
    }
  }
  ASSERT_LT(split, layers.size()) << "the left crescent never split";
  EXPECT_LE(split - crescents, 3u);  // the paper: two more offsets
  EXPECT_LE(stats.layers, 10);       // the paper: terminated after seven offsets
  EXPECT_GE(stats.boolean_operations, 2u);

  const RegionMesh mesh = triangulate_region(b, nodes);
  const MeshQuality q = compute_mesh_quality(mesh.nodes, mesh.triangles, [h](Vec2) { return h; });
  std::cout << "[fig3] " << q.summary() << "\n";
  EXPECT_GE(q.min_angle_deg, 20.0);
  EXPECT_GE(q.mean_radius_ratio, 0.93);
  EXPECT_NEAR(q.area, b.area, 1e-6 * b.area);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
