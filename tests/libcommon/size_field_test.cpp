// The shared size field: point location against brute force, P1 interpolation exact for linear
// fields (one and three components), the nearest point outside, and the gradation rule (after
// grading every edge meets |h_i - h_j| <= s |x_i - x_j|, sizes only decrease, the minimum stays).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "libcommon/error.hpp"
#include "libcommon/size_field.hpp"

namespace offsetmesh {
namespace {

using Tri = std::array<int, 3>;

struct Mesh {
  std::vector<Vec2> nodes;
  std::vector<Tri> triangles;
};

// [0,1]^2, n x n cells split in two, the interior nodes jittered (by amplitude cells) so that
// triangles are irregular.
Mesh jittered_square(int n, unsigned seed, double amplitude = 0.3) {
  Mesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-amplitude / n, amplitude / n);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Vec2 p{double(i) / n, double(j) / n};
      if (i > 0 && i < n && j > 0 && j < n) p = {p.x + jitter(rng), p.y + jitter(rng)};
      m.nodes.push_back(p);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, e = a + n + 1;
      if ((i + j) % 2) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, e});
      } else {
        m.triangles.push_back({a, b, e});
        m.triangles.push_back({b, c, e});
      }
    }
  return m;
}

// Distance from p to triangle t, by brute force.
double brute_distance(const Mesh& m, int t, Vec2 p) {
  const Vec2 a = m.nodes[m.triangles[t][0]], b = m.nodes[m.triangles[t][1]], c = m.nodes[m.triangles[t][2]];
  const double area = orient2d(a, b, c);
  const double l0 = orient2d(p, b, c) / area, l1 = orient2d(a, p, c) / area, l2 = 1 - l0 - l1;
  if (l0 >= 0 && l1 >= 0 && l2 >= 0) return 0;
  return std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c), point_segment_distance(p, c, a)});
}

Vec2 located_point(const Mesh& m, const FieldLocation& at) {
  Vec2 q;
  for (int k = 0; k < 3; ++k) q += m.nodes[m.triangles[at.triangle][k]] * at.weight[k];
  return q;
}

TEST(SizeFieldLocator, AgreesWithBruteForceInsideAndOutside) {
  const Mesh m = jittered_square(12, 5);
  const TriangleLocator locator(m.nodes, m.triangles);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.4, 1.4);
  for (int k = 0; k < 3000; ++k) {
    const Vec2 p{u(rng), u(rng)};
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t) best = std::min(best, brute_distance(m, t, p));
    const FieldLocation at = locator.locate(p);
    ASSERT_GE(at.triangle, 0);
    // The found triangle is a nearest one (containing p inside), and the weights are >= 0, sum 1.
    ASSERT_NEAR(brute_distance(m, at.triangle, p), best, 1e-12) << p.x << " " << p.y;
    ASSERT_NEAR(at.distance, best, 1e-12);
    EXPECT_EQ(at.inside(), best == 0);
    for (double w : at.weight) ASSERT_GE(w, 0.0);
    ASSERT_NEAR(at.weight[0] + at.weight[1] + at.weight[2], 1.0, 1e-12);
    // The weights name p inside, and the triangulation's nearest point to p outside.
    ASSERT_NEAR(distance(located_point(m, at), p), best, 1e-12);
  }
}

TEST(SizeFieldLocator, RefusesAnEmptyOrBrokenTriangulation) {
  EXPECT_THROW(TriangleLocator({{0, 0}, {1, 0}, {0, 1}}, {}), InputError);
  EXPECT_THROW(TriangleLocator({{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 3}}), InputError);
}

TEST(SizeFieldInterpolation, IsExactForLinearFieldsOfOneAndThreeComponents) {
  const Mesh m = jittered_square(9, 2);
  auto f = [](Vec2 p, int c) { return 0.5 + (c + 1) * 0.3 * p.x - 0.2 * p.y * (c - 1); };
  std::vector<double> scalar, tensor;
  for (const Vec2& p : m.nodes) {
    scalar.push_back(f(p, 0));
    for (int c = 0; c < 3; ++c) tensor.push_back(f(p, c));
  }
  const P1Field field(m.nodes, m.triangles, scalar);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{u(rng), u(rng)};
    ASSERT_NEAR(field.value_at(p), f(p, 0), 1e-12);
    // The same location interpolates a three-component field (a metric [m11, m12, m22] per node).
    const FieldLocation at = field.locator().locate(p);
    double out[3];
    interpolate(field.locator(), at, tensor, 3, out);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(out[c], f(p, c), 1e-12);
  }
  for (const Vec2& p : m.nodes) ASSERT_NEAR(field.value_at(p), f(p, 0), 1e-12);
  EXPECT_THROW(P1Field(m.nodes, m.triangles, {1.0, 2.0}), InputError);
}

TEST(SizeFieldInterpolation, OutsideTakesTheNearestPointsValue) {
  // A non-convex triangulation (an L): a point in the notch takes the nearer arm, a point beyond
  // a corner the corner node's value, a point beside an edge the value at its foot on the edge.
  Mesh m = jittered_square(8, 0, 0.0);
  for (Vec2& p : m.nodes) p = {p.x * 2 - 1, p.y * 2 - 1};  // [-1, 1]^2
  std::vector<Tri> kept;
  for (const Tri& t : m.triangles) {
    const Vec2 c = (m.nodes[t[0]] + m.nodes[t[1]] + m.nodes[t[2]]) / 3.0;
    if (!(c.x > 0 && c.y < 0)) kept.push_back(t);
  }
  m.triangles = kept;
  auto f = [](Vec2 p) { return 2 + p.x + 0.5 * p.y; };
  std::vector<double> h;
  for (const Vec2& p : m.nodes) h.push_back(f(p));
  const P1Field field(m.nodes, m.triangles, h);
  EXPECT_NEAR(field.value_at({0.6, -0.1}), f({0.6, 0.0}), 1e-12);  // notch: the arm above is nearer
  EXPECT_NEAR(field.value_at({3, 4}), f({1, 1}), 1e-12);           // beyond the corner (1, 1)
  EXPECT_NEAR(field.value_at({-1.5, 0.25}), f({-1, 0.25}), 1e-12); // beside the left edge
  EXPECT_NEAR(field.locator().locate({-1.5, 0.25}).distance, 0.5, 1e-12);
  // A constant field answers anywhere with its value.
  const P1Field constant(m.nodes, m.triangles, std::vector<double>(m.nodes.size(), 0.125));
  EXPECT_EQ(constant.value_at({10, -10}), 0.125);
}

TEST(SizeFieldGradation, EveryEdgeMeetsTheSlopeAndSizesOnlyShrink) {
  const Mesh m = jittered_square(30, 9);
  std::vector<double> h(m.nodes.size(), 0.2);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.001, 0.2);
  for (int k = 0; k < 20; ++k) h[rng() % h.size()] = u(rng);  // scattered fine spots
  for (double slope : {0.1, 0.2, 0.5}) {
    std::vector<double> g = h;
    limit_gradation(m.nodes, m.triangles, g, slope);
    for (std::size_t i = 0; i < g.size(); ++i) ASSERT_LE(g[i], h[i]);
    EXPECT_EQ(*std::min_element(g.begin(), g.end()), *std::min_element(h.begin(), h.end()));
    for (const Tri& t : m.triangles)
      for (int e = 0; e < 3; ++e) {
        const int a = t[e], b = t[(e + 1) % 3];
        ASSERT_LE(std::fabs(g[a] - g[b]), slope * distance(m.nodes[a], m.nodes[b]) * (1 + 1e-12));
      }
    // Grading is idempotent: a graded field is left as it is.
    std::vector<double> again = g;
    limit_gradation(m.nodes, m.triangles, again, slope);
    EXPECT_EQ(again, g);
  }
  // 0 is no limit; a negative slope is refused.
  std::vector<double> off = h;
  limit_gradation(m.nodes, m.triangles, off, 0.0);
  EXPECT_EQ(off, h);
  EXPECT_THROW(limit_gradation(m.nodes, m.triangles, off, -0.5), InputError);
}

TEST(SizeFieldGradation, PropagatingLoweredNodesEqualsGradingTheWhole) {
  // What mesh2d does with its boundary seeds: into a field already graded at s, lowering a few
  // nodes and propagating from them alone gives what grading everything again gives.
  const Mesh m = jittered_square(25, 1);
  const double slope = 0.2;
  std::vector<double> graded(m.nodes.size(), 0.3);
  graded[100] = 0.01;
  limit_gradation(m.nodes, m.triangles, graded, slope);
  std::vector<double> seeded = graded;
  const std::vector<int> lowered = {7, 300, 420};
  for (int i : lowered) seeded[i] = 0.002;
  std::vector<double> whole = seeded;
  limit_gradation(m.nodes, m.triangles, whole, slope);
  propagate_gradation(m.nodes, m.triangles, seeded, slope, lowered);
  EXPECT_EQ(seeded, whole);
}

TEST(SizeFieldTopology, BoundaryNodesAreTheEndsOfEdgesOfOneTriangle) {
  const Mesh m = jittered_square(5, 3);
  const std::vector<char> on = boundary_nodes(m.nodes.size(), m.triangles);
  for (int j = 0; j <= 5; ++j)
    for (int i = 0; i <= 5; ++i) EXPECT_EQ(on[j * 6 + i] != 0, i == 0 || j == 0 || i == 5 || j == 5) << i << " " << j;
}

}  // namespace
}  // namespace offsetmesh
