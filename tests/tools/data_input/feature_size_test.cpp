// Local feature size: in a narrow slot and beside a thin wall the boundary spacing drops so that
// every gap is at least two spacings wide, graded smoothly; away from them it stays h0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "tests/tools/data_input/test_helpers.hpp"
#include "tools/data_input/data_input.hpp"

namespace offsetmesh::data_input::test {
namespace {

// A 100 x 100 plate (h0 = 2) with a slot hole 1 wide (half of h0) and a thin wall 0.6 wide
// between two rectangular holes.
const char* thin_features = R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50,
  "entities": [
    {"name": "plate", "type": "rectangle", "min": [0, 0], "max": [100, 100]},
    {"name": "slot", "type": "rectangle", "min": [20, 20], "max": [80, 21]},
    {"name": "left", "type": "rectangle", "min": [20, 50], "max": [49.7, 80]},
    {"name": "right", "type": "rectangle", "min": [50.3, 50], "max": [80, 80]}],
  "holes": ["slot", "left", "right"]})";

TEST(FeatureSize, EveryGapIsAtLeastTwoSpacingsWide) {
  DiscretisationReport report;
  const auto g = geometry_from_text(thin_features, &report);
  ASSERT_DOUBLE_EQ(g.h0, 2.0);
  EXPECT_GE(report.iterations, 2);
  const double slot_gap = 1.0, wall_gap = 0.6;
  int slot_segments = 0, wall_segments = 0;
  for (const auto& s : g.segments) {
    const Vec2 a = g.points[s.a], b = g.points[s.b];
    const double len = segment_length(g, s);
    // The slot's long sides (y = 20 and y = 21), away from its ends.
    if (s.entity == 1 && a.y == b.y && std::min(a.x, b.x) >= 25 && std::max(a.x, b.x) <= 75) {
      ++slot_segments;
      EXPECT_LE(len, slot_gap / 2 * (1 + 1e-9)) << "slot side segment at x " << a.x;
    }
    // The wall's two sides (x = 49.7 and x = 50.3), away from its ends.
    if ((s.entity == 2 || s.entity == 3) && a.x == b.x && (a.x == 49.7 || a.x == 50.3) &&
        std::min(a.y, b.y) >= 52 && std::max(a.y, b.y) <= 78) {
      ++wall_segments;
      EXPECT_LE(len, wall_gap / 2 * (1 + 1e-9)) << "wall side segment at y " << a.y;
    }
  }
  EXPECT_GT(slot_segments, 2 * 50 / 0.5 * 0.9);
  EXPECT_GT(wall_segments, 2 * 26 / 0.3 * 0.9);
  // Far from the thin features the spacing stays h0: the plate's sides keep 50 segments each.
  EXPECT_EQ(entity_segments(g, 0).size(), 200u);
  // Per-point spacing is written and never above h0.
  ASSERT_EQ(g.spacing.size(), g.points.size());
  for (double s : g.spacing) {
    EXPECT_GT(s, 0);
    EXPECT_LE(s, g.h0 * (1 + 1e-12));
  }
}

TEST(FeatureSize, ReducedSpacingIsGraded) {
  const auto g = geometry_from_text(thin_features);
  // Along each straight side, neighbouring segments differ by at most a factor 1.5.
  std::vector<std::vector<std::pair<int, double>>> at_point(g.points.size());
  for (const auto& s : g.segments) {
    const double len = segment_length(g, s);
    at_point[s.a].push_back({s.entity, len});
    at_point[s.b].push_back({s.entity, len});
  }
  double worst = 1;
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    if (at_point[i].size() != 2) continue;
    // Skip the rectangles' corners: the short ends (0.6 and 1 long) are input segments.
    const Vec2 p = g.points[i];
    bool corner = false;
    for (const auto& c : std::vector<Vec2>{{20, 20}, {80, 20}, {80, 21}, {20, 21}, {20, 50}, {49.7, 50}, {49.7, 80},
                                           {20, 80}, {50.3, 50}, {80, 50}, {80, 80}, {50.3, 80}, {0, 0}, {100, 0},
                                           {100, 100}, {0, 100}})
      corner = corner || p == c;
    if (corner) continue;
    const double a = at_point[i][0].second, b = at_point[i][1].second;
    worst = std::max(worst, std::max(a, b) / std::min(a, b));
  }
  EXPECT_LE(worst, 1.5);
}

TEST(FeatureSize, SharpWedgeIsRefinedButBounded) {
  // A 10-degree wedge: its two sides face each other; the spacing shrinks toward the apex but
  // stops at 0.1 h0.
  // The triangle (0,0), (100,-8.75), (100,8.75) has a 10-degree apex at the origin.
  const auto g = geometry_from_text(R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50,
    "entities": [{"name": "wedge", "type": "polyline", "closed": true,
      "points": [[0, 0], [100, -8.75], [100, 8.75]]}]})");
  double smallest = INFINITY;
  for (const auto& s : g.segments) smallest = std::min(smallest, segment_length(g, s));
  EXPECT_LT(smallest, 0.5 * g.h0);
  EXPECT_GE(smallest, 0.1 * g.h0 * 0.95);  // the floor, less the shrink margin
  EXPECT_LT(g.points.size(), 400u);
}

TEST(FeatureSize, SharpWedgeTipIsOneSegmentWhereTheSidesAreCloserThanTwoSpacings) {
  // The 10-degree wedge again: at the 0.1 h0 floor the spacing cannot follow the width toward the
  // apex, so the points nearer the apex than where the sides are two spacings apart are dropped
  // (their segments would make slivers across the wedge); one segment from the apex spans them.
  const char* wedge = R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50,
    "entities": [{"name": "wedge", "type": "polyline", "closed": true,
      "points": [[0, 0], [100, -8.75], [100, 8.75]]}]})";
  const auto g = geometry_from_text(wedge);
  const double sin_apex = std::sin(2 * std::atan(8.75 / 100));
  // Along each long side, from the apex outwards: (arc distance, point).
  std::vector<std::vector<std::pair<double, int>>> side(2);
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    const Vec2 p = g.points[i];
    if (p.x >= 100 - 1e-9 || (p.x == 0 && p.y == 0)) continue;
    side[p.y > 0 ? 1 : 0].push_back({norm(p), int(i)});
  }
  for (int k = 0; k < 2; ++k) {
    auto& pts = side[k];
    std::sort(pts.begin(), pts.end());
    ASSERT_GE(pts.size(), 5u);
    // No sliver across the wedge: every point's distance to the other side is at least half its
    // segment along the wedge (two segments where the apex segment could reach that far, but it
    // stays within h0: here the zone reaches 2.3, h0 is 2).
    ASSERT_LE(pts[0].first, g.h0 * (1 + 1e-9));
    for (std::size_t j = 0; j + 1 < pts.size(); ++j) {
      const double width = pts[j].first * sin_apex, segment = pts[j + 1].first - pts[j].first;
      EXPECT_GE(width, 0.5 * segment) << "side " << k << " point " << j << " at " << pts[j].first;
    }
    // The apex segment spans the zone where the sides are closer: much longer than its neighbour.
    EXPECT_GT(pts[0].first, 3 * (pts[1].first - pts[0].first)) << "side " << k;
    // The spacing written beside the apex is the one along the wedge, not the apex segment's.
    EXPECT_NEAR(g.spacing[pts[0].second], pts[1].first - pts[0].first, 1e-9 * g.h0);
  }
  // Off, the points stay: the apex zone is divided at the floor spacing.
  DataInputOptions options;
  const std::string path = ::testing::TempDir() + "/wedge_tip_off.json";
  { std::ofstream(path) << wedge; }
  options.input = path;
  options.discretisation.feature.wedge_tip_angle_deg = 0;
  const auto off = run_data_input(options).geometry;
  EXPECT_GT(off.points.size(), g.points.size() + 10);
}

}  // namespace
}  // namespace offsetmesh::data_input::test
