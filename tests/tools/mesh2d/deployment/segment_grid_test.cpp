// SegmentGrid and PointGrid agree with brute force on random input, and report each crossing once.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "tools/mesh2d/segment_grid.hpp"

namespace offsetmesh::mesh2d {
namespace {

TEST(DeploymentSegmentGrid, CrossingsMatchBruteForceAndAreReportedOnce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 10), d(-0.8, 0.8);
  std::vector<GridSegment> segs;
  for (int i = 0; i < 400; ++i) {
    const Vec2 a{u(rng), u(rng)};
    segs.push_back({a, a + Vec2{d(rng), d(rng)}, i % 3, i});
  }
  std::set<std::pair<int, int>> brute;
  for (int i = 0; i < 400; ++i)
    for (int j = i + 1; j < 400; ++j)
      if (proper_crossing(segs[i].a, segs[i].b, segs[j].a, segs[j].b, nullptr, nullptr)) brute.insert({i, j});
  const SegmentGrid grid(segs);
  const auto found = grid.crossings();
  std::set<std::pair<int, int>> got;
  for (const auto& c : found) {
    got.insert({c.first, c.second});
    const GridSegment& s = segs[c.first];
    EXPECT_LT(point_segment_distance(c.point, s.a, s.b), 1e-12);
    EXPECT_LT(point_segment_distance(c.point, segs[c.second].a, segs[c.second].b), 1e-9);
  }
  EXPECT_EQ(found.size(), got.size()) << "a crossing was reported twice";
  EXPECT_EQ(got, brute);
  EXPECT_GT(brute.size(), 20u);

  // The skip predicate vetoes pairs (here: two segments of one loop).
  const auto other_loops = grid.crossings([](const GridSegment& a, const GridSegment& b) { return a.loop == b.loop; });
  for (const auto& c : other_loops) EXPECT_NE(segs[c.first].loop, segs[c.second].loop);
}

TEST(DeploymentSegmentGrid, TouchingSegmentsDoNotCross) {
  double s = 0, t = 0;
  EXPECT_FALSE(proper_crossing({0, 0}, {2, 0}, {1, 0}, {1, 1}, &s, &t));   // T junction
  EXPECT_FALSE(proper_crossing({0, 0}, {2, 0}, {1, 0}, {3, 0}, &s, &t));   // collinear overlap
  EXPECT_TRUE(proper_crossing({0, 0}, {2, 0}, {1, -1}, {1, 1}, &s, &t));
  EXPECT_DOUBLE_EQ(s, 0.5);
  EXPECT_DOUBLE_EQ(t, 0.5);
}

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
