// The CDT's insertion order (insertion_order.hpp): the Hilbert index is a curve (a bijection whose
// consecutive cells are neighbours), the order is a deterministic permutation in BRIO rounds, and
// the region mesh is the triangulation CGAL builds from the same nodes in plain input order.
#include <gtest/gtest.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/insertion_order.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"

namespace offsetmesh::mesh2d {
namespace {

// The textbook construction, level by level (rotate the quadrant so that sub-curves join).
std::uint32_t hilbert_by_levels(std::uint32_t x, std::uint32_t y, int bits) {
  std::uint32_t d = 0;
  const std::uint32_t n = 1u << bits;
  for (std::uint32_t s = n >> 1; s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

TEST(InsertionOrder, HilbertIndexIsACurveThroughEveryCell) {
  for (int bits : {1, 3, 6, 8}) {
    const std::uint32_t n = 1u << bits;
    std::vector<std::array<std::uint32_t, 2>> cell_at(n * n, {n, n});
    for (std::uint32_t y = 0; y < n; ++y)
      for (std::uint32_t x = 0; x < n; ++x) {
        const std::uint32_t d = hilbert_index(x, y, bits);
        ASSERT_EQ(d, hilbert_by_levels(x, y, bits)) << x << " " << y << " bits " << bits;
        ASSERT_LT(d, n * n);
        ASSERT_EQ(cell_at[d][0], n) << "index " << d << " taken twice";
        cell_at[d] = {x, y};
      }
    for (std::uint32_t d = 0; d + 1 < n * n; ++d) {
      const int step = std::abs(int(cell_at[d][0]) - int(cell_at[d + 1][0])) + std::abs(int(cell_at[d][1]) - int(cell_at[d + 1][1]));
      ASSERT_EQ(step, 1) << "cells " << d << " and " << d + 1 << " are not neighbours (bits " << bits << ")";
    }
    EXPECT_EQ(hilbert_index(0, 0, bits), 0u);
  }
  for (std::uint32_t k = 0; k < 100000; ++k) {  // the mesher's 14 bits and the 16 bits bound
    const std::uint32_t x = (k * 2654435761u) >> 16, y = (k * 40503u + 12345u) & 0xFFFFu;
    ASSERT_EQ(hilbert_index(x >> 2, y >> 2), hilbert_by_levels(x >> 2, y >> 2, hilbert_bits));
    ASSERT_EQ(hilbert_index(x, y, 16), hilbert_by_levels(x, y, 16));
  }
}

TEST(InsertionOrder, DeterministicPermutationInRoundsAlongTheCurve) {
  std::vector<Vec2> points;
  for (int i = 0; i < 20000; ++i) points.push_back({std::fmod(i * 0.618034, 1.0) * 7 - 3, std::fmod(i * 0.414214, 1.0) * 2});
  points.push_back({NAN, 0});  // kept, for the caller to reject
  points.push_back(points[5]); // duplicates keep their input order
  auto at = [&](std::size_t i) { return points[i]; };
  const auto order = insertion_order(points.size(), at);
  ASSERT_EQ(order.size(), points.size());
  std::vector<char> seen(points.size(), 0);
  for (const OrderedPoint& o : order) {
    ASSERT_LT(o.index, points.size());
    ASSERT_FALSE(seen[o.index]);
    seen[o.index] = 1;
    if (std::isfinite(points[o.index].x)) {
      EXPECT_EQ(o.position, points[o.index]);
    }
  }
  const auto again = insertion_order(points.size(), at);
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k].index, again[k].index);

  // Rounds as CGAL's BRIO: the last holds about 3/4 of the points, the one before about 3/16.
  const int rounds = brio_round_count(points.size());
  EXPECT_EQ(rounds, 6);  // 20002 -> 5000 -> 1250 -> 312 -> 78 -> 19.5 -> stop at <= 16
  std::vector<std::size_t> per_round(rounds, 0);
  for (std::size_t i = 0; i < points.size(); ++i) ++per_round[brio_round(i, rounds)];
  EXPECT_NEAR(double(per_round[rounds - 1]) / points.size(), 0.75, 0.02);
  EXPECT_NEAR(double(per_round[rounds - 2]) / points.size(), 0.1875, 0.02);
  // Rounds come in order; inside the last round successive points are close (along the curve).
  double total_step = 0;
  std::size_t steps = 0;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::uint32_t r0 = brio_round(order[k - 1].index, rounds), r1 = brio_round(order[k].index, rounds);
    ASSERT_LE(r0, r1);
    if (r0 == r1 && r1 == std::uint32_t(rounds - 1) && std::isfinite(order[k].position.x) && std::isfinite(order[k - 1].position.x)) {
      total_step += distance(order[k].position, order[k - 1].position);
      ++steps;
    }
  }
  // 15000 points on 7 x 2: spacing about 0.03; a random order would step about 2.7 on average.
  EXPECT_LT(total_step / steps, 0.1);

  // Without rounds: the curve alone; empty and single-point inputs.
  const auto plain = insertion_order(points.size(), at, false);
  EXPECT_EQ(plain.size(), points.size());
  EXPECT_TRUE(insertion_order(0, at).empty());
  EXPECT_EQ(insertion_order(1, at).size(), 1u);
}

// The region mesh of the paper's method is the constrained Delaunay triangulation of its nodes:
// the same triangles as CGAL inserting the kept nodes in their input order (no cocircular ties
// in a deployed mesh of a graded plate).
TEST(InsertionOrder, RegionMeshIsTheCdtOfItsNodesInAnyOrder) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, CGAL::Triangulation_data_structure_2<Vb, Fb>, CGAL::Exact_predicates_tag>;

  const BoundaryFile b = test::plate_region([](Vec2 p) { return 0.01 + 0.01 * p.x; });
  Mesh2dOptions options;
  options.quality.improve = false;
  options.compute_quality = false;
  options.size_expression = "0.01 + 0.01 * x";
  const RegionMesh m = mesh_region(b, options).mesh;
  ASSERT_GT(m.triangles.size(), 5000u);

  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handle(m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    handle[i] = cdt.insert(K::Point_2(m.nodes[i].x, m.nodes[i].y));
    handle[i]->info() = int(i);
  }
  for (const GroupedEdge& e : m.boundary_edges) cdt.insert_constraint(handle[e.a], handle[e.b]);
  std::set<std::array<int, 3>> expected, got;
  for (auto f : cdt.finite_face_handles()) {
    const Vec2 c{(f->vertex(0)->point().x() + f->vertex(1)->point().x() + f->vertex(2)->point().x()) / 3,
                 (f->vertex(0)->point().y() + f->vertex(1)->point().y() + f->vertex(2)->point().y()) / 3};
    if (!test::inside_region(b, c)) continue;
    std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::sort(t.begin(), t.end());
    expected.insert(t);
  }
  for (const Triangle& t : m.triangles) {
    std::array<int, 3> s{t[0], t[1], t[2]};
    std::sort(s.begin(), s.end());
    got.insert(s);
  }
  EXPECT_EQ(got.size(), m.triangles.size());
  EXPECT_EQ(got, expected);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
