// PointGrid agrees with brute force on random input, queries outside its box included.
#include <gtest/gtest.h>

#include <random>

#include "tools/mesh2d/point_grid.hpp"

namespace offsetmesh::mesh2d {
namespace {

TEST(DeploymentPointGrid, AnyWithinMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 10);
  BoundingBox box;
  box.add({0, 0});
  box.add({10, 10});
  PointGrid grid(box, 0.25);
  std::vector<Vec2> pts;
  for (int i = 0; i < 500; ++i) {
    pts.push_back({u(rng), u(rng)});
    grid.add(pts.back(), i % 2);
  }
  for (int q = 0; q < 500; ++q) {
    const Vec2 p{u(rng) * 1.2 - 1, u(rng) * 1.2 - 1};  // some queries outside the box
    bool brute = false, brute_tagged = false;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      brute |= distance(p, pts[i]) < 0.3;
      brute_tagged |= distance(p, pts[i]) < (i % 2 ? 0.6 : 0.3);
    }
    EXPECT_EQ(grid.any_within(p, 0.3), brute);
    EXPECT_EQ(grid.any_within(p, 0.6, [](int tag) { return tag ? 0.6 : 0.3; }), brute_tagged);
  }
}

}  // namespace
}  // namespace offsetmesh::mesh2d
