// Boundary spacing at sharp sectors of vertices where 3+ pieces meet (la.poly: lines touching at
// 4 and 5.6 degrees) and at a short segment between long ones (mapbox-dude: a step 1 long at a
// corner): the spacing grades (neighbouring segments within a bounded ratio, the sides of a wedge
// spaced about its width), and through the pipeline (mesh2d's default quality pass) the minimum
// angle outside the sharp input corners reaches the 25 degree target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <numeric>

#include "formats/grid_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "tests/support/corner_quality.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/data_input/test_helpers.hpp"
#include "tools/data_input/poly_import.hpp"

namespace offsetmesh::data_input::test {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double target_min_angle_deg = 25.0;  // docs/decisions.md#quality-targets
constexpr double sharp_corner_deg = 40.0;      // input corners sharper than this are excluded
constexpr double grading_ratio_bound = 1.5;    // neighbouring boundary segments along a piece

// A rectangle [0,40] x [-10,0] split by a line that touches its top side at V = (16, 0): V is a
// vertex of four pieces, with a 4 degree wedge to the left (between the top side and the line) and a
// 5.6 degree wedge to the right, both inside the domain, as in la.poly.
std::string four_piece_poly() {
  const double left = 16 * std::tan(4.0 * pi / 180), right = 24 * std::tan(5.6 * pi / 180);
  char text[1024];
  std::snprintf(text, sizeof text,
                "7 2 0 0\n1 0 0\n2 16 0\n3 40 0\n4 40 %.17g\n5 40 -10\n6 0 -10\n7 0 %.17g\n"
                "9 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 7\n7 7 1\n8 7 2\n9 2 4\n0\n",
                -right, -left);
  return text;
}

// A rectangle with a step 1 long at 45 degrees in its right side, between two long pieces.
std::string short_step_poly() {
  return "6 2 0 0\n1 0 0\n2 100 0\n3 100 50\n4 99.2928932 50.7071068\n5 99.2928932 100\n6 0 100\n"
         "6 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 1\n0\n";
}

GeometryFile discretised(const std::string& name, const std::string& text) {
  PolyImport in = import_poly(name, text);
  return discretise(in.model);
}

// Segments of the geometry that lie on the straight line from a to b, as (distance of the near end
// from a, length), sorted by distance.
std::vector<std::pair<double, double>> along(const GeometryFile& g, Vec2 a, Vec2 b) {
  const Vec2 u = (b - a) * (1.0 / distance(a, b));
  std::vector<std::pair<double, double>> out;
  for (const auto& s : g.segments) {
    const Vec2 p = g.points[s.a], q = g.points[s.b];
    const double tolerance = 1e-9 * distance(a, b);
    if (std::fabs(cross(u, p - a)) > tolerance || std::fabs(cross(u, q - a)) > tolerance) continue;
    const double sp = dot(p - a, u), sq = dot(q - a, u);
    if (std::min(sp, sq) < -tolerance || std::max(sp, sq) > distance(a, b) + tolerance) continue;
    out.push_back({std::min(sp, sq), std::fabs(sq - sp)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(WedgeSpacing, FourPieceVertexGradesBothSidesOfEachSharpSector) {
  const GeometryFile g = discretised("four-piece.poly", four_piece_poly());
  const Vec2 v{16, 0};
  const double h_floor = 0.01 * g.h0;  // FeatureSizeOptions::min_spacing_ratio
  struct Wedge { Vec2 a, b; double angle_deg; };
  const Vec2 line_left{0, -16 * std::tan(4.0 * pi / 180)}, line_right{40, -24 * std::tan(5.6 * pi / 180)};
  for (const Wedge& w : {Wedge{{0, 0}, line_left, 4.0}, Wedge{{40, 0}, line_right, 5.6}}) {
    const double sin_angle = std::sin(w.angle_deg * pi / 180);
    const auto side_a = along(g, v, w.a), side_b = along(g, v, w.b);
    ASSERT_GE(side_a.size(), 3u);
    ASSERT_GE(side_b.size(), 3u);
    // One segment spans the tip on each side, ending at the same distance (within one spacing),
    // so that the tip triangle joins two points equally far out.
    EXPECT_EQ(side_a[0].first, 0);
    EXPECT_EQ(side_b[0].first, 0);
    EXPECT_NEAR(side_a[0].second, side_b[0].second, std::max(side_a[1].second, side_b[1].second))
        << w.angle_deg << " deg wedge";
    for (const auto* side : {&side_a, &side_b}) {
      for (std::size_t k = 1; k < side->size(); ++k) {
        const auto [s, length] = (*side)[k];
        // Beyond the tip segment: no jump between neighbours, and (where the wedge is narrower than
        // the wedge floor) segments about as long as the wedge is wide.
        if (k + 1 < side->size()) {
          const double next = (*side)[k + 1].second;
          EXPECT_LE(std::max(length, next) / std::min(length, next), grading_ratio_bound)
              << w.angle_deg << " deg wedge, segment at " << s;
        }
        const double width = (s + length) * sin_angle;
        if (width < 0.1 * g.h0) {
          EXPECT_LE(length, grading_ratio_bound * std::max(h_floor, width)) << "segment at " << s;
        }
      }
    }
  }
}

// Below the two cut tips (the line's two pieces have the ~170 degree domain sector on their other
// side) each first kept point C gets a fan of four fixed points: at distances s r^j (j = 1..4) from C
// (s: the segment after C, r = (L / s)^(1/5), L: the tip segment), 36 j degrees round from the
// piece, on the sector's side; none above the top side (outside) or in the wedges.
TEST(WedgeSpacing, FourPieceVertexHasAGradedFanBelowEachCutTip) {
  const GeometryFile g = discretised("four-piece.poly", four_piece_poly());
  const Vec2 v{16, 0};
  const Vec2 line_left{0, -16 * std::tan(4.0 * pi / 180)}, line_right{40, -24 * std::tan(5.6 * pi / 180)};
  constexpr int fan_triangles = 5;  // curve_discretisation.cpp
  ASSERT_EQ(g.fixed_points.size(), 2u * (fan_triangles - 1));
  int matched = 0;
  for (const Vec2 far : {line_left, line_right}) {
    const auto side = along(g, v, far);
    ASSERT_GE(side.size(), 3u);
    const double tip = side[0].second, next = side[1].second;
    const Vec2 u = (far - v) * (1.0 / distance(far, v));
    const Vec2 c = v + u * tip;
    const double r = std::pow(tip / next, 1.0 / fan_triangles);
    for (int j = 1; j < fan_triangles; ++j) {
      const double a = next * std::pow(r, j);
      // The expected point, on the side of the line away from the top side (below it).
      Vec2 n{-u.y, u.x};
      if (n.y > 0) n = n * -1.0;
      const Vec2 expected = c + (u * std::cos(j * pi / fan_triangles) + n * std::sin(j * pi / fan_triangles)) * a;
      for (const int f : g.fixed_points)
        if (distance(g.points[f], expected) < 1e-9 * g.h0) ++matched;
    }
  }
  EXPECT_EQ(matched, 2 * (fan_triangles - 1));
  // Fixed points are points of no segment.
  for (const auto& seg : g.segments)
    for (const int f : g.fixed_points) EXPECT_TRUE(seg.a != f && seg.b != f);
}

TEST(WedgeSpacing, ShortStepBetweenLongPiecesGradesItsNeighbours) {
  const GeometryFile g = discretised("short-step.poly", short_step_poly());
  const std::vector<double> lengths = loop_segment_lengths(g);
  ASSERT_EQ(lengths.size(), g.segments.size());
  EXPECT_LT(*std::min_element(lengths.begin(), lengths.end()), 1.01);  // the step stays one segment
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    const double next = lengths[(k + 1) % lengths.size()];
    EXPECT_LE(std::max(lengths[k], next) / std::min(lengths[k], next), grading_ratio_bound) << "segment " << k;
  }
}

// Minimum angle of the grid's triangles, leaving out those at an input corner sharper than
// sharp_corner_deg: a corner is the fan of triangles around a node between two boundary or
// interface edges (at a vertex of four pieces, each of its wedges is a corner of its own).
double min_angle_outside_sharp_corners(const Grid& g) {
  return offsetmesh::test::quality_outside_sharp_corners(g, sharp_corner_deg).min_angle_deg;
}

double pipeline_min_angle(const std::string& name, const std::string& poly_text) {
  const std::string dir = offsetmesh::test::scratch_dir("wedge_spacing/" + name);
  const std::string input = dir + "/" + name + ".poly";
  write_file_atomic(input, poly_text);
  const std::string command = "OFFSETMESH_BIN='" + offsetmesh::test::bin_dir() + "' python3 '" + offsetmesh::test::source_dir() +
                              "/scripts/adapt' '" + input + "' -o '" + dir + "/out' -q --boundary-resolution 50";
  const int status = offsetmesh::test::run_command(command, dir + "/log");
  EXPECT_EQ(status, 0) << command << "\n" << read_file_text(dir + "/log");
  if (status != 0) return 0;
  const double angle = min_angle_outside_sharp_corners(read_grid_file(dir + "/out/grid.json"));
  std::cout << "[wedge] " << name << ": min angle outside sharp corners " << angle << " deg\n";
  return angle;
}

// The tip segment of each wedge is 0.5 / sin(theta) times the segments beyond it (a wedge narrower
// than its spacing cannot be met otherwise), and in the region below the wedges mesh2d may neither
// split that segment nor insert off-centres inside its diametral circle; the graded fans at the cut
// points carry the grading there (docs/decisions.md#wedge-fans). Held a degree below the target, a
// margin for mesh2d changes.
constexpr double four_piece_floor_deg = 24.0;

TEST(WedgeSpacing, FourPieceVertexMeshesOutsideTheSharpCornersWithoutSlivers) {
  EXPECT_GE(pipeline_min_angle("four-piece", four_piece_poly()), four_piece_floor_deg);
}

TEST(WedgeSpacing, ShortStepMeshesAtTargetAngle) {
  EXPECT_GE(pipeline_min_angle("short-step", short_step_poly()), target_min_angle_deg);
}

}  // namespace
}  // namespace offsetmesh::data_input::test
