// Multi-loop intersection (2.6.2): union of holes, difference outer - hole, by the loops'
// arrangement, and the same results as CGAL's exact Booleans.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/loop_boolean.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::make_row_loop;

RowLoop square(double x0, double y0, double x1, double y1, bool encloses_unmeshed) {
  // Clockwise around unmeshed space, counter-clockwise around meshed space.
  if (encloses_unmeshed) return make_row_loop({{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}}, true);
  return make_row_loop({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, false);
}

double total_area(const std::vector<std::vector<Vec2>>& polygons) {
  double a = 0;
  for (const auto& p : polygons) a += std::fabs(signed_area(p));
  return a;
}

TEST(DeploymentLoopBoolean, CollidingHolesAreUnited) {
  const std::vector<RowLoop> loops{square(0, 0, 4, 4, false), square(3, 1, 7, 5, false)};
  const auto groups = find_colliding_loops(loops);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0], (std::vector<int>{0, 1}));
  const LoopBooleanResult r = combine_loops(loops);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_FALSE(r.loops[0].encloses_unmeshed);
  EXPECT_NEAR(signed_area(r.loops[0].points), 16 + 16 - 3, 1e-9);  // counter-clockwise union
  EXPECT_NEAR(total_area(r.overlaps), 3, 1e-9);                   // [3,4] x [1,4] advanced twice
}

TEST(DeploymentLoopBoolean, UnitedHolesEncloseAnIsland) {
  // Two U shapes facing each other, overlapping at their tips: the space between is an island.
  const RowLoop left = make_row_loop({{0, 0}, {5, 0}, {5, 1}, {1, 1}, {1, 4}, {5, 4}, {5, 5}, {0, 5}}, false);
  const RowLoop right = make_row_loop({{4, 0}, {9, 0}, {9, 5}, {4, 5}, {4, 4}, {8, 4}, {8, 1}, {4, 1}}, false);
  ASSERT_GT(signed_area(left.points), 0);
  ASSERT_GT(signed_area(right.points), 0);
  const LoopBooleanResult r = combine_loops({left, right});
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.loops.size(), 2u);
  int islands = 0;
  for (const RowLoop& l : r.loops) {
    if (l.encloses_unmeshed) {
      ++islands;
      EXPECT_NEAR(signed_area(l.points), -21, 1e-9);  // [1,8] x [1,4], clockwise
    } else {
      EXPECT_NEAR(signed_area(l.points), 45, 1e-9);
    }
  }
  EXPECT_EQ(islands, 1);
}

TEST(DeploymentLoopBoolean, GridOfCollidingHolesGivesOneLensPerNeighbourPair) {
  // n x n discs (32-gons) of radius 1.2 on a pitch of 2: each overlaps its 4 neighbours in a lens
  // (its diagonal neighbours, 2.83 apart, not), and every 4 discs leave an island between them
  // (the cell centre is 1.41 from the discs' centres). Every lens comes back as one overlap.
  constexpr int n = 12, sides = 32;
  constexpr double radius = 1.2, pitch = 2.0;
  std::vector<RowLoop> loops;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      std::vector<Vec2> pts;
      for (int k = 0; k < sides; ++k) {
        const double t = 2 * M_PI * (k + 0.5) / sides;
        pts.push_back({pitch * i + radius * std::cos(t), pitch * j + radius * std::sin(t)});
      }
      loops.push_back(make_row_loop(pts, false));
    }
  const double disc = signed_area(loops[0].points);
  const auto groups = find_colliding_loops(loops);
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].size(), static_cast<std::size_t>(n * n));
  const LoopBooleanResult r = combine_loops(loops);
  ASSERT_TRUE(r.ok);
  const std::size_t pairs = 2 * n * (n - 1);
  ASSERT_EQ(r.overlaps.size(), pairs);
  const double lens = total_area(r.overlaps) / static_cast<double>(pairs);
  for (const auto& o : r.overlaps) EXPECT_NEAR(std::fabs(signed_area(o)), lens, 1e-9);
  int islands = 0;
  double area = 0;
  for (const RowLoop& l : r.loops) {
    islands += l.encloses_unmeshed ? 1 : 0;
    area += signed_area(l.points);  // islands are clockwise: the union's area
  }
  EXPECT_EQ(islands, (n - 1) * (n - 1));
  EXPECT_EQ(r.loops.size(), static_cast<std::size_t>((n - 1) * (n - 1) + 1));
  EXPECT_NEAR(area, n * n * disc - static_cast<double>(pairs) * lens, 1e-8);
}

TEST(DeploymentLoopBoolean, HoleCollidingWithTheOuterLoopIsSubtracted) {
  const std::vector<RowLoop> loops{square(0, 0, 10, 10, true), square(8, 4, 12, 6, false)};
  EXPECT_EQ(find_colliding_loops(loops).size(), 1u);
  const LoopBooleanResult r = combine_loops(loops);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_TRUE(r.loops[0].encloses_unmeshed);
  EXPECT_NEAR(signed_area(r.loops[0].points), -(100 - 4), 1e-9);  // clockwise
  EXPECT_NEAR(total_area(r.overlaps), 4, 1e-9);                  // [10,12] x [4,6] beyond the front
}

TEST(DeploymentLoopBoolean, HoleCuttingThroughSplitsTheOuterLoopInTwo) {
  const LoopBooleanResult r = combine_loops({square(0, 0, 10, 4, true), square(4, -1, 6, 5, false)});
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.loops.size(), 2u);
  for (const RowLoop& l : r.loops) {
    EXPECT_TRUE(l.encloses_unmeshed);
    EXPECT_NEAR(signed_area(l.points), -16, 1e-9);
  }
}

TEST(DeploymentLoopBoolean, SeparateLoopsAreNotGrouped) {
  const std::vector<RowLoop> loops{square(0, 0, 10, 10, true), square(2, 2, 3, 3, false), square(5, 5, 6, 6, false)};
  EXPECT_TRUE(find_colliding_loops(loops).empty());
}

TEST(DeploymentLoopBoolean, NonSimpleLoopIsReportedNotCombined) {
  const RowLoop bow = make_row_loop({{0, 0}, {2, 2}, {2, 0}, {0, 2}}, false);
  const LoopBooleanResult r = combine_loops({bow, square(1, 1, 3, 3, false)});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.loops.size(), 2u);
}


// Sum of the loops' signed areas (islands and holes are clockwise: the result's area, signed as
// its kind), and the number of loops of each kind.
struct Summary {
  double area = 0, overlap_area = 0;
  int meshed = 0, unmeshed = 0;
  std::size_t overlaps = 0;
};
Summary summarise(const LoopBooleanResult& r) {
  Summary s;
  for (const RowLoop& l : r.loops) {
    s.area += signed_area(l.points);
    (l.encloses_unmeshed ? s.unmeshed : s.meshed)++;
  }
  s.overlap_area = total_area(r.overlaps);
  s.overlaps = r.overlaps.size();
  return s;
}

void expect_same_as_exact(const std::vector<RowLoop>& group) {
  LoopBooleanResult fast;
  ASSERT_TRUE(combine_loops_by_arrangement(group, fast));
  const LoopBooleanResult exact = combine_loops_exact(group);
  ASSERT_TRUE(exact.ok);
  const Summary a = summarise(fast), b = summarise(exact);
  EXPECT_NEAR(a.area, b.area, 1e-9);
  EXPECT_NEAR(a.overlap_area, b.overlap_area, 1e-9);
  EXPECT_EQ(a.meshed, b.meshed);
  EXPECT_EQ(a.unmeshed, b.unmeshed);
  EXPECT_EQ(a.overlaps, b.overlaps);
  // Every loop keeps the row's orientation: unmeshed space on its right.
  for (const RowLoop& l : fast.loops) EXPECT_TRUE(has_healthy_orientation(l));
  for (const auto& o : fast.overlaps) EXPECT_GT(signed_area(o), 0);
}

RowLoop disc(Vec2 c, double r, int sides, double phase) {
  std::vector<Vec2> pts;
  for (int k = 0; k < sides; ++k) {
    const double t = 2 * M_PI * (k + phase) / sides;
    pts.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return make_row_loop(pts, false);
}

TEST(DeploymentLoopBoolean, ArrangementGivesTheExactBooleansOnTheBasicCases) {
  expect_same_as_exact({square(0, 0, 4, 4, false), square(3, 1, 7, 5, false)});
  expect_same_as_exact({square(0, 0, 10, 10, true), square(8, 4, 12, 6, false)});
  expect_same_as_exact({square(0, 0, 10, 4, true), square(4, -1, 6, 5, false)});
  // Two U shapes whose arms cross (an island between them), in general position.
  expect_same_as_exact({make_row_loop({{0, 0}, {5, 0}, {5, 1.2}, {1, 1.2}, {1, 3.8}, {5, 3.8}, {5, 5}, {0, 5}}, false),
                        make_row_loop({{4, 0.1}, {9, 0.1}, {9, 5.1}, {4, 5.1}, {4, 4.1}, {8, 4.1}, {8, 0.9}, {4, 0.9}}, false)});
}

TEST(DeploymentLoopBoolean, ArrangementGivesTheExactBooleansOnCrowdedHolesAndTheFront) {
  // Jittered discs of random radius on a grid, most overlapping their neighbours (and some three
  // around one point), inside an outer front (clockwise) that cuts through the border row
  // of discs: the group of the benchmark's last layers, small.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25), radius(0.9, 1.4), phase(0, 1);
  std::vector<RowLoop> holes;
  constexpr int n = 5;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) holes.push_back(disc({2.0 * i + jitter(rng), 2.0 * j + jitter(rng)}, radius(rng), 16, phase(rng)));
  expect_same_as_exact(holes);
  std::vector<RowLoop> with_front = holes;
  with_front.push_back(square(-0.3, -0.2, 8.1, 8.2, true));
  expect_same_as_exact(with_front);
  // Two fronts (a crescent's two loops) and the holes between them.
  std::vector<RowLoop> two_fronts = holes;
  two_fronts.push_back(square(-0.3, -0.2, 4.1, 8.2, true));
  two_fronts.push_back(square(3.9, -0.1, 8.1, 8.3, true));
  expect_same_as_exact(two_fronts);
}

TEST(DeploymentLoopBoolean, TouchingLoopsFallBackToTheExactBooleans) {
  // The squares share part of an edge (no proper crossing there) and cross elsewhere: the
  // arrangement declines, combine_loops still unites them.
  const std::vector<RowLoop> loops{square(0, 0, 4, 4, false), square(4, 1, 7, 3, false), square(3, 2, 5, 5, false)};
  LoopBooleanResult fast;
  EXPECT_FALSE(combine_loops_by_arrangement(loops, fast));
  const LoopBooleanResult r = combine_loops(loops);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_NEAR(signed_area(r.loops[0].points), 16 + 6 + 6 - 2 - 1, 1e-9);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
