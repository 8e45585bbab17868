// Size field: P1 interpolation exact for linear data, density and expression fields, the blend,
// the boundary spacing graded into a density, clamping, the node-count estimate (the P1 field and the
// gradation rule themselves: tests/libcommon/size_field_test.cpp).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "libcommon/error.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/size_field.hpp"

namespace offsetmesh::mesh2d {
namespace {

// A structured triangulation of [x0,x1]x[y0,y1], n x n cells, each split in two.
DensityField grid_density(double x0, double x1, double y0, double y1, int n, const std::function<double(Vec2)>& h) {
  DensityField d;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Vec2 p{x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n};
      d.nodes.push_back(p);
      d.h.push_back(h(p));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, e = a + n + 1;
      d.triangles.push_back({a, b, c});
      d.triangles.push_back({a, c, e});
    }
  return d;
}

TEST(SizeField, P1InterpolationIsExactForLinearData) {
  auto linear = [](Vec2 p) { return 0.1 + 0.3 * p.x - 0.2 * p.y + 1.0; };
  const DensityField d = grid_density(-1, 2, -0.5, 1.5, 17, linear);
  const auto field = make_density_size_field(d);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1, 2), uy(-0.5, 1.5);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{ux(rng), uy(rng)};
    ASSERT_NEAR(field->size_at(p), linear(p), 1e-12) << p.x << " " << p.y;
  }
  // At the nodes themselves, and on edges.
  for (const Vec2& p : d.nodes) ASSERT_NEAR(field->size_at(p), linear(p), 1e-12);
}

TEST(SizeField, OutsidePointsTakeTheNearestValue) {
  const DensityField d = grid_density(0, 1, 0, 1, 4, [](Vec2 p) { return 1 + p.x; });
  const auto field = make_density_size_field(d);
  EXPECT_NEAR(field->size_at({5, 0.5}), 2.0, 1e-12);   // clamps to x = 1
  EXPECT_NEAR(field->size_at({-3, 7}), 1.0, 1e-12);    // nearest corner (0, 1)
  EXPECT_NEAR(field->size_at({0.5, -2}), 1.5, 1e-12);  // nearest point (0.5, 0)
}

TEST(SizeField, GeometricFieldCarriesBoundarySpacing) {
  // A square whose left side is split finely (0.02) and right side coarsely (0.1): the field is
  // the local spacing at the boundary nodes and in between linear-ish in x.
  BoundaryFile b = test::make_boundary({test::discretise_polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}},
                                                                 [](Vec2 p) { return 0.02 + 0.08 * p.x; })});
  b.loops[0].spacing.clear();  // no spacing in the file: derived from the segments
  const auto field = make_geometric_size_field(b);
  // On a side the value is the mean of the two attached segment lengths.
  const BoundaryLoop& loop = b.loops[0];
  const std::size_t n = loop.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double expect = 0.5 * (distance(loop.points[i], loop.points[(i + 1) % n]) + distance(loop.points[i], loop.points[(i + n - 1) % n]));
    ASSERT_NEAR(field->size_at(loop.points[i]), expect, 1e-12);
  }
  const double left = field->size_at({0.05, 0.5}), right = field->size_at({0.95, 0.5});
  EXPECT_LT(left, 0.04);
  EXPECT_GT(right, 0.07);
  // The file's spacing wins where given.
  b.loops[0].spacing.assign(n, 0.05);
  const auto given = make_geometric_size_field(b);
  EXPECT_NEAR(given->size_at({0.3, 0.6}), 0.05, 1e-12);
}

TEST(SizeField, ExpressionField) {
  const auto field = make_expression_size_field("0.01 + 0.1*x*x + y");
  EXPECT_NEAR(field->size_at({2, 0.5}), 0.91, 1e-14);
  EXPECT_THROW(make_expression_size_field("0.01 + z"), InputError);  // unknown variable
  EXPECT_THROW(make_expression_size_field("0.01 + (x"), InputError);  // syntax
  try {
    make_expression_size_field("sin(");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("size expression"), std::string::npos) << e.what();
  }
  const auto negative = make_expression_size_field("x - 1");
  EXPECT_THROW(negative->size_at({0, 0}), InputError);  // h must be positive
}

TEST(SizeField, ClampAndBlend) {
  const auto g = make_expression_size_field("1");
  const auto p = make_expression_size_field("0.2");
  const auto clamped = make_clamped_size_field(make_expression_size_field("x"), 0.5, 2.0);
  EXPECT_EQ(clamped->size_at({0.1, 0}), 0.5);
  EXPECT_EQ(clamped->size_at({1.5, 0}), 1.5);
  EXPECT_EQ(clamped->size_at({7, 0}), 2.0);
  BlendedSize only_geometry;
  only_geometry.geometric = g.get();
  EXPECT_DOUBLE_EQ(only_geometry.at({0, 0}, 1), 1.0);
  EXPECT_DOUBLE_EQ(only_geometry.at({0, 0}, 5), 1.0);
  BlendedSize blend;
  blend.geometric = g.get();
  blend.physics = p.get();
  EXPECT_DOUBLE_EQ(blend.at({0, 0}, 1), 0.75 * 1.0 + 0.25 * 0.2);  // the paper's Wg = 0.75 on layer 1
  EXPECT_DOUBLE_EQ(blend.at({0, 0}, 2), 0.2);                      // Wg = 0 after
  blend.max_size = 0.1;
  EXPECT_DOUBLE_EQ(blend.at({0, 0}, 1), 0.1);
}

TEST(SizeField, BoundarySpacingSeedsTheGradation) {
  // A coarse density (h = 0.25) over a unit square whose boundary is split at 0.01: in the field
  // mesh2d queries (make_graded_density_field: seeded, the seeds propagated at the slope), h at every density node is at
  // most the nearest boundary node's spacing plus slope times the distance to it (the interior
  // grows from the boundary's own spacing) and never above the density.
  const double slope = 0.2, fine = 0.01, coarse = 0.25;
  BoundaryFile b = test::make_boundary({test::discretise_polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, [&](Vec2) { return fine; })});
  const auto boundary = make_geometric_background(b);
  DensityField d = grid_density(0, 1, 0, 1, 20, [&](Vec2) { return coarse; });
  const std::vector<double> limited = make_graded_density_field(d, slope, boundary.get())->values();
  ASSERT_EQ(limited.size(), d.nodes.size());
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const Vec2 p = d.nodes[i];
    const double wall = std::min({p.x, p.y, 1 - p.x, 1 - p.y});
    EXPECT_LE(limited[i], coarse + 1e-15);
    // Density nodes are 0.05 apart: the seeds sit on the boundary nodes' own triangles, so the
    // bound holds to within one density edge of the cone.
    ASSERT_LE(limited[i], fine + slope * (wall + 0.05 * std::sqrt(2.0)) + 1e-12) << "node at " << p.x << ", " << p.y;
  }
  // The centre (0.5, 0.5) is 0.5 from every wall: 0.01 + 0.2 * 0.5 = 0.11 (graph distances along
  // the density's edges are no shorter than straight ones), well below the density's 0.25.
  const double centre = limited[10 * 21 + 10];
  EXPECT_GE(centre, fine + slope * 0.5 - 1e-12);
  EXPECT_LE(centre, fine + slope * (0.5 + 0.05 * std::sqrt(2.0)) + 1e-12);
  // Without seeding the coarse field stays as it was.
  const auto plain = make_graded_density_field(d, slope, nullptr);
  for (double h : plain->values()) EXPECT_DOUBLE_EQ(h, coarse);
}

TEST(SizeField, TheDensityIsUsedAsGivenAndOnlyTheBoundaryIsGradedIntoIt) {
  // assess grades the density; mesh2d does not grade it again. A spike of small h that breaks the
  // slope stays as it is without seeding, and with a boundary coarser than the density the seeds
  // lower nothing, so nothing changes either.
  const double slope = 0.2, coarse = 0.25;
  const DensityField d = grid_density(0, 1, 0, 1, 20, [&](Vec2 p) { return distance(p, {0.5, 0.5}) < 0.03 ? 0.001 : coarse; });
  const auto plain = make_graded_density_field(d, slope, nullptr);
  for (std::size_t i = 0; i < d.h.size(); ++i) ASSERT_EQ(plain->values()[i], d.h[i]);
  BoundaryFile b = test::make_boundary({test::discretise_polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, [&](Vec2) { return 2 * coarse; })});
  const auto boundary = make_geometric_background(b);
  const auto seeded = make_graded_density_field(d, slope, boundary.get());
  for (std::size_t i = 0; i < d.h.size(); ++i) ASSERT_EQ(seeded->values()[i], d.h[i]) << "node " << i;
  EXPECT_THROW(make_graded_density_field(d, -0.1, nullptr), InputError);
}

TEST(SizeField, TriangleCountEstimate) {
  // Unit square at uniform h: about area / (sqrt(3)/4 h^2) triangles.
  const BoundaryFile b = test::square_region(0.05);
  const auto background = make_geometric_background(b);
  BlendedSize size;
  size.geometric = background.get();
  const double estimate = estimate_triangle_count(*background, size);
  EXPECT_NEAR(estimate, 1.0 / (std::sqrt(3.0) / 4 * 0.05 * 0.05), 1.0);
  // Holes are not counted.
  const BoundaryFile a = test::annulus_region(0.05);
  const auto ab = make_geometric_background(a);
  BlendedSize asize;
  asize.geometric = ab.get();
  const double area = -signed_area(a.loops[0].points) - signed_area(a.loops[1].points);
  EXPECT_NEAR(estimate_triangle_count(*ab, asize), area / (std::sqrt(3.0) / 4 * 0.05 * 0.05), 20.0);
}

TEST(SizeField, ManyQueriesStayExact) {
  // Point location through the bucket grid: a million queries on a 20k-triangle field.
  const DensityField d = grid_density(0, 1, 0, 1, 100, [](Vec2 p) { return 0.01 + p.x; });
  const auto field = make_density_size_field(d);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  double sum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 1000000; ++k) sum += field->size_at({u(rng), u(rng)});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NEAR(sum / 1e6, 0.51, 0.01);
  std::printf("1M size-field queries on %zu triangles: %.3f s\n", d.triangles.size(), s);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
