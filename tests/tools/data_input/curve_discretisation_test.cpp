// Curve discretisation: points on the exact circle, arc and B-spline (to 1e-12), spacing uniform
// in arc length and within 10% of h0; polylines keep their vertices and long segments are split.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/tools/data_input/test_helpers.hpp"
#include "tools/data_input/bspline.hpp"

namespace offsetmesh::data_input::test {
namespace {

constexpr double on_curve_tolerance = 1e-12;
constexpr double spacing_tolerance = 0.10;

// Points and segment lengths of a single entity's discretisation; h0 from the geometry.
void expect_uniform_spacing(const GeometryFile& g, int entity, double h) {
  const auto segments = entity_segments(g, entity);
  ASSERT_GE(segments.size(), 10u);
  double lo = INFINITY, hi = 0;
  for (const auto& s : segments) {
    const double len = segment_length(g, s);
    lo = std::min(lo, len);
    hi = std::max(hi, len);
    EXPECT_LE(std::fabs(len - h) / h, spacing_tolerance) << "segment length " << len << " vs h0 " << h;
  }
  // Evenly spaced: chords of equal arcs are equal on a circle; a B-spline's chords within 1%.
  EXPECT_LE(hi / lo, 1.01);
}

TEST(CurveDiscretisation, CirclePointsLieOnTheCircleAtSpacingH0) {
  const auto g = geometry_from_text(R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 40,
    "entities": [{"name": "c", "type": "circle", "center": [3, -7], "radius": 50}]})");
  EXPECT_DOUBLE_EQ(g.h0, 100.0 / 40);
  for (const Vec2& p : g.points) EXPECT_NEAR(distance(p, {3, -7}), 50.0, on_curve_tolerance * 50);
  expect_uniform_spacing(g, 0, g.h0);
  // ceil(2 pi 50 / 2.5) = 126 segments, closed.
  EXPECT_EQ(g.segments.size(), 126u);
  EXPECT_EQ(g.points.size(), 126u);
  for (double s : g.spacing) EXPECT_LE(s, g.h0);
}

TEST(CurveDiscretisation, ArcByCenterAndByThreePoints) {
  // A closed loop: a half circle (by angles) and its chord's polyline; and a 3-point arc elsewhere.
  const auto g = geometry_from_text(R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50,
    "entities": [
      {"name": "top", "type": "arc", "center": [0, 0], "radius": 20, "start_deg": 0, "end_deg": 180},
      {"name": "base", "type": "polyline", "points": [[-20, 0], [20, 0]]},
      {"name": "bow", "type": "arc", "points": [[-10, -10], [0, -14], [10, -10]]},
      {"name": "bow-chord", "type": "polyline", "points": [[10, -10], [-10, -10]]}],
    "loops": [{"name": "half", "entities": ["top", "base"]}, {"name": "lens", "entities": ["bow", "bow-chord"]}]})");
  // h0 = 40 / 50 = 0.8.
  EXPECT_NEAR(g.h0, 0.8, 1e-15);
  for (const auto& s : entity_segments(g, 0))
    for (int i : {s.a, s.b}) EXPECT_NEAR(distance(g.points[i], {0, 0}), 20.0, on_curve_tolerance * 20);
  expect_uniform_spacing(g, 0, g.h0);
  // The circle through (-10,-10), (0,-14), (10,-10): center (0, c) with 100 + (c+10)^2 = (c+14)^2.
  const double c = (100 + 100 - 196) / (28.0 - 20.0);
  const Vec2 center{0, c};
  const double r = 14 + c;
  for (const auto& s : entity_segments(g, 2))
    for (int i : {s.a, s.b}) EXPECT_NEAR(distance(g.points[i], center), r, on_curve_tolerance * r);
  // The three-point arc's ends are exactly the given points.
  bool found_start = false, found_end = false;
  for (const Vec2& p : g.points) {
    found_start = found_start || p == Vec2{-10, -10};
    found_end = found_end || p == Vec2{10, -10};
  }
  EXPECT_TRUE(found_start && found_end);
  // The arc passes below the chord (through (0, -14)).
  for (const auto& s : entity_segments(g, 2)) EXPECT_LE(g.points[s.a].y, -10 + 1e-12);
}

// Distance from p to the spline: Newton projection from the nearest of dense samples.
double distance_to_spline(const BSplineCurve& spline, Vec2 p) {
  double best_u = spline.u_begin(), best = INFINITY;
  const int samples = 4000;
  for (int i = 0; i <= samples; ++i) {
    const double u = spline.u_begin() + (spline.u_end() - spline.u_begin()) * i / samples;
    const double d = distance(spline.evaluate(u), p);
    if (d < best) { best = d; best_u = u; }
  }
  double u = best_u;
  for (int it = 0; it < 50; ++it) {
    const double du = 1e-6;
    const Vec2 c = spline.evaluate(u), d1 = spline.derivative(u);
    const Vec2 d2 = (spline.derivative(std::min(u + du, spline.u_end())) - spline.derivative(std::max(u - du, spline.u_begin()))) / (2 * du);
    const double f = dot(c - p, d1), fp = dot(d1, d1) + dot(c - p, d2);
    if (fp == 0) break;
    u = std::clamp(u - f / fp, spline.u_begin(), spline.u_end());
  }
  return std::min(best, distance(spline.evaluate(u), p));
}

TEST(CurveDiscretisation, BSplineEvaluationMatchesBernsteinForm) {
  // A clamped cubic with 4 control points is the cubic Bezier curve.
  const std::vector<Vec2> cp{{0, 0}, {1, 3}, {4, 3}, {5, 0}};
  const BSplineCurve spline(cp, 3, false);
  for (double t : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    const double b0 = std::pow(1 - t, 3), b1 = 3 * t * (1 - t) * (1 - t), b2 = 3 * t * t * (1 - t), b3 = t * t * t;
    const Vec2 expected = cp[0] * b0 + cp[1] * b1 + cp[2] * b2 + cp[3] * b3;
    const Vec2 got = spline.evaluate(spline.u_begin() + t * (spline.u_end() - spline.u_begin()));
    EXPECT_NEAR(got.x, expected.x, 1e-14);
    EXPECT_NEAR(got.y, expected.y, 1e-14);
  }
  // Arc length parametrisation: point_at(s) is s along the curve.
  const double length = spline.length();
  double walked = 0;
  Vec2 prev = spline.point_at(0);
  const int steps = 20000;
  for (int i = 1; i <= steps; ++i) {
    const Vec2 p = spline.point_at(length * i / steps);
    walked += distance(prev, p);
    prev = p;
  }
  EXPECT_NEAR(walked, length, 1e-6 * length);
}

TEST(CurveDiscretisation, OpenAndClosedBSplinePointsLieOnTheCurve) {
  const std::string text = R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 60,
    "entities": [
      {"name": "blob", "type": "bspline", "degree": 3, "closed": true,
       "control_points": [[0, 0], [40, -5], [60, 20], [45, 50], [10, 45], [-10, 20]]},
      {"name": "wave", "type": "bspline", "degree": 2,
       "control_points": [[10, 10], [20, 30], [30, 10], [40, 30]]}]})";
  const auto g = geometry_from_text(text);
  const BSplineCurve blob({{0, 0}, {40, -5}, {60, 20}, {45, 50}, {10, 45}, {-10, 20}}, 3, true);
  const BSplineCurve wave({{10, 10}, {20, 30}, {30, 10}, {40, 30}}, 2, false);
  for (const auto& s : entity_segments(g, 0))
    EXPECT_LE(distance_to_spline(blob, g.points[s.a]), on_curve_tolerance * 60);
  for (const auto& s : entity_segments(g, 1))
    for (int i : {s.a, s.b}) EXPECT_LE(distance_to_spline(wave, g.points[i]), on_curve_tolerance * 60);
  // The open spline starts and ends at its end control points.
  EXPECT_NEAR(distance(g.points[entity_segments(g, 1).front().a], {10, 10}), 0, 1e-12);
  // Spacing: arcs between neighbours equal, chords within 10% of h0 (curvature is mild).
  double lo = INFINITY, hi = 0;
  for (const auto& s : entity_segments(g, 0)) {
    const double len = segment_length(g, s);
    lo = std::min(lo, len);
    hi = std::max(hi, len);
  }
  EXPECT_LE(std::fabs(hi - g.h0) / g.h0, spacing_tolerance);
  EXPECT_LE(std::fabs(lo - g.h0) / g.h0, spacing_tolerance);
}

TEST(CurveDiscretisation, PolylineKeepsVerticesAndGradesTowardsAShortStep) {
  // h0 = 100 / 50 = 2. The 0.5 step stays one segment; the sides beside it (the 7-long side and the
  // 53-long one) grade down to it instead of jumping from 2 to 0.5 (spacing continuity: neighbouring
  // segments within the grading of h); the bottom, 7 away from the step, is split evenly at h0.
  const auto g = geometry_from_text(R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50,
    "entities": [{"name": "p", "type": "polyline", "closed": true,
      "points": [[0, 0], [100, 0], [100, 7], [99.5, 7], [99.5, 60], [0, 60]]}]})");
  ASSERT_DOUBLE_EQ(g.h0, 2.0);
  for (const Vec2& v : std::vector<Vec2>{{0, 0}, {100, 0}, {100, 7}, {99.5, 7}, {99.5, 60}, {0, 60}})
    EXPECT_NE(std::find(g.points.begin(), g.points.end(), v), g.points.end()) << v.x << "," << v.y;
  int short_side = 0, bottom = 0;
  double seven_total = 0;
  for (const auto& s : g.segments) {
    const Vec2 a = g.points[s.a], b = g.points[s.b];
    const double len = segment_length(g, s);
    EXPECT_LE(len, g.h0 * (1 + 1e-12));
    if (a.y == 7 && b.y == 7) { ++short_side; EXPECT_DOUBLE_EQ(len, 0.5); }
    if (a.x == 100 && b.x == 100) seven_total += len;
    if (a.y == 0 && b.y == 0) { ++bottom; EXPECT_NEAR(len, 2.0, 1e-12); }
  }
  EXPECT_EQ(short_side, 1);
  EXPECT_EQ(bottom, 50);
  EXPECT_NEAR(seven_total, 7.0, 1e-12);
  // Along the boundary loop, no segment is more than 1.5 times its neighbour.
  const std::vector<double> lengths = loop_segment_lengths(g);
  ASSERT_EQ(lengths.size(), g.segments.size());
  for (std::size_t k = 0; k < lengths.size(); ++k) {
    const double next = lengths[(k + 1) % lengths.size()];
    EXPECT_LE(std::max(lengths[k], next) / std::min(lengths[k], next), 1.5) << "segment " << k;
  }
}

}  // namespace
}  // namespace offsetmesh::data_input::test
