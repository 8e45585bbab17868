// SegmentGrid agrees with brute force on random input: each crossing and each overlapping pair once,
// in the walk order its callers rely on.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "libcommon/segment_grid.hpp"

namespace offsetmesh {
namespace {

TEST(SegmentGrid, CrossingsMatchBruteForceAndAreReportedOnce) {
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

TEST(SegmentGrid, TouchingSegmentsDoNotCross) {
  double s = 0, t = 0;
  EXPECT_FALSE(proper_crossing({0, 0}, {2, 0}, {1, 0}, {1, 1}, &s, &t));   // T junction
  EXPECT_FALSE(proper_crossing({0, 0}, {2, 0}, {1, 0}, {3, 0}, &s, &t));   // collinear overlap
  EXPECT_TRUE(proper_crossing({0, 0}, {2, 0}, {1, -1}, {1, 1}, &s, &t));
  EXPECT_DOUBLE_EQ(s, 0.5);
  EXPECT_DOUBLE_EQ(t, 0.5);
}

TEST(SegmentGrid, PairsAreTheOverlapCandidatesOnceInCellThenIndexOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 10), d(-1.5, 1.5);
  std::vector<Vec2> points;
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < 300; ++i) {
    const Vec2 a{u(rng), u(rng)};
    points.push_back(a);
    points.push_back(a + Vec2{d(rng), d(rng)});
    pairs.emplace_back(2 * i, 2 * i + 1);
  }
  for (const GridCellRule rule : {GridCellRule::extent_bound, GridCellRule::area_bound}) {
    const SegmentGrid grid(points, pairs, rule);
    const auto& segs = grid.segments();
    auto box_of = [&](int i) {
      BoundingBox b;
      b.add(segs[i].a);
      b.add(segs[i].b);
      return b;
    };
    std::set<std::pair<int, int>> brute;
    for (int i = 0; i < 300; ++i)
      for (int j = i + 1; j < 300; ++j) {
        const BoundingBox p = box_of(i), q = box_of(j);
        if (!(p.max.x < q.min.x || q.max.x < p.min.x || p.max.y < q.min.y || q.max.y < p.min.y)) brute.insert({i, j});
      }
    // The cell of a pair: the low corner of its boxes' overlap. Within a cell, (i, j) order.
    auto cell_of_pair = [&](int i, int j) {
      const Vec2 low{std::max(box_of(i).min.x, box_of(j).min.x), std::max(box_of(i).min.y, box_of(j).min.y)};
      return grid.cell_of(low);
    };
    std::vector<std::pair<int, int>> overlapping, candidates;
    grid.for_each_overlapping_pair([&](int i, int j) { overlapping.emplace_back(i, j); });
    grid.for_each_candidate_pair([&](int i, int j) { candidates.emplace_back(i, j); });
    const std::set<std::pair<int, int>> overlapping_set(overlapping.begin(), overlapping.end());
    EXPECT_EQ(overlapping_set, brute);
    EXPECT_EQ(overlapping.size(), brute.size()) << "a pair was visited twice";
    EXPECT_GT(brute.size(), 100u);
    for (std::size_t k = 0; k < overlapping.size(); ++k) {
      EXPECT_LT(overlapping[k].first, overlapping[k].second);
      if (k == 0) continue;
      const auto [pi, pj] = overlapping[k - 1];
      const auto [i, j] = overlapping[k];
      const std::size_t pc = cell_of_pair(pi, pj), c = cell_of_pair(i, j);
      EXPECT_TRUE(pc < c || (pc == c && overlapping[k - 1] < overlapping[k])) << "pair " << k << " out of order";
    }
    // The candidate pairs (cell ranges sharing a cell) hold the overlapping pairs in the same order.
    std::vector<std::pair<int, int>> filtered;
    for (const auto& [i, j] : candidates)
      if (brute.count({i, j})) filtered.emplace_back(i, j);
    EXPECT_EQ(filtered, overlapping);
  }
}

TEST(SegmentGrid, RayCrossingsCountEachSegmentOnce) {
  // A square loop split into many segments: points inside cross an odd number of times.
  struct Loop {
    std::vector<Vec2> points;
  };
  std::vector<Loop> loops(1);
  for (int i = 0; i < 40; ++i) loops[0].points.push_back({i * 0.1, 0});
  for (int i = 0; i < 40; ++i) loops[0].points.push_back({4, i * 0.1});
  for (int i = 0; i < 40; ++i) loops[0].points.push_back({4 - i * 0.1, 4});
  for (int i = 0; i < 40; ++i) loops[0].points.push_back({0, 4 - i * 0.1});
  const SegmentGrid grid(closed_loop_segments(loops));
  auto all = [](int) { return true; };
  EXPECT_EQ(grid.ray_crossings({2.05, 2.05}, all), 1);
  EXPECT_EQ(grid.ray_crossings({0.01, 3.97}, all), 1);
  EXPECT_EQ(grid.ray_crossings({-1, 2.05}, all), 2);
  EXPECT_EQ(grid.ray_crossings({5, 2.05}, all), 0);
}

}  // namespace
}  // namespace offsetmesh
