// Merging region meshes: interface nodes coalesced exactly once, no duplicates, interface edges
// written once with group 0, triangles and area preserved; bad input rejected with a named entity.
#include "tools/post_process/merge_regions.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>
#include <set>

#include "libcommon/error.hpp"
#include "tests/tools/post_process/lattice_regions.hpp"
#include "tools/post_process/post_process.hpp"

using namespace offsetmesh;
using offsetmesh::test::lattice_region;

namespace {

constexpr int n = 8;             // cells per unit
constexpr double h = 1.0 / n;
constexpr int stride = 3 * n + 1;

std::vector<RegionMesh> two_squares() {
  return {lattice_region(1, 0, n, n, h, stride, false, true), lattice_region(2, n, 2 * n, n, h, stride, true, false)};
}

}  // namespace

TEST(MergeRegions, TwoSquaresShareTheirInterfaceNodes) {
  post_process::MergeStats stats;
  const Grid grid = post_process::merge_region_meshes(two_squares(), {"a.json", "b.json"}, {}, &stats);

  // (2n+1) x (n+1) lattice points, each once; the n+1 interface points were coalesced.
  EXPECT_EQ(grid.nodes.size(), std::size_t((2 * n + 1) * (n + 1)));
  EXPECT_EQ(stats.coalesced_nodes, std::size_t(n + 1));
  std::set<std::pair<double, double>> distinct;
  for (const auto& p : grid.nodes) distinct.insert({p.x, p.y});
  EXPECT_EQ(distinct.size(), grid.nodes.size()) << "duplicate nodes after merging";

  ASSERT_EQ(grid.triangles.size(), std::size_t(4 * n * n));
  ASSERT_EQ(grid.triangle_material.size(), grid.triangles.size());
  ASSERT_EQ(grid.triangle_region.size(), grid.triangles.size());
  double area = 0;
  for (const auto& t : grid.triangles) {
    const double a2 = orient2d(grid.nodes[t[0]], grid.nodes[t[1]], grid.nodes[t[2]]);
    EXPECT_GT(a2, 0);
    area += a2 / 2;
  }
  EXPECT_NEAR(area, 2.0, 1e-12);

  // Boundary: 6n wall edges, n interface edges written once with group 0.
  std::map<int, int> per_group;
  std::set<std::pair<int, int>> edges;
  for (const auto& e : grid.boundary_edges) {
    ++per_group[e.group];
    EXPECT_TRUE(edges.insert({std::min(e.a, e.b), std::max(e.a, e.b)}).second) << "edge written twice";
  }
  EXPECT_EQ(per_group[1], 6 * n);
  EXPECT_EQ(per_group[0], n);
  EXPECT_EQ(stats.interface_edges, std::size_t(n));
  for (const auto& e : grid.boundary_edges)
    if (e.group == 0) {
      EXPECT_DOUBLE_EQ(grid.nodes[e.a].x, 1.0);
      EXPECT_DOUBLE_EQ(grid.nodes[e.b].x, 1.0);
    }

  // Groups and materials attached with names.
  ASSERT_EQ(grid.materials.size(), 2u);
  EXPECT_EQ(grid.materials[1].name, "material-2");
  ASSERT_EQ(grid.groups.size(), 1u);  // reserved group 0 (interface) is not listed
  EXPECT_EQ(grid.groups[0].id, 1);
  EXPECT_EQ(grid.groups[0].name, "wall");
}

TEST(MergeRegions, QualityOfTheMergedLatticeIsThatOfItsRightTriangles) {
  const Grid grid = post_process::merge_region_meshes(two_squares(), {});
  const auto q = post_process::mesh_quality(grid);
  EXPECT_NEAR(q.min_angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(q.mean_radius_ratio, 2.0 / (1.0 + std::sqrt(2.0)), 1e-9);  // right isosceles: 2r/R = 2/(1+sqrt 2)
  EXPECT_NEAR(q.area, 2.0, 1e-12);
}

// mesh_quality computes the smallest angle exactly only where it can matter: its figures are those
// of min_angle_deg on every triangle, on random triangles with slivers, needles, exact ties and
// degenerate ones among them, for warning angles from none to beyond 60 degrees.
TEST(MergeRegions, QualityFiguresEqualThoseOfEveryAngleComputed) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Grid grid;
  for (int i = 0; i < 4000; ++i) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)};
    Vec2 c{u(rng), u(rng)};
    if (i % 5 == 1) c = a + (b - a) * 0.5 + Vec2{-(b - a).y, (b - a).x} * (1e-9 * (1 + u(rng)));  // a sliver
    if (i % 7 == 2) c = a + (b - a) * 1e-8;                                                        // a needle
    if (i % 11 == 3) c = a + (b - a) * 0.25;                                                       // collinear
    if (i % 13 == 4) c = a + Vec2{(b - a).x * 0.5 - (b - a).y * std::sqrt(3.0) / 2, (b - a).y * 0.5 + (b - a).x * std::sqrt(3.0) / 2};
    const int n = int(grid.nodes.size());
    grid.nodes.insert(grid.nodes.end(), {a, b, c});
    grid.triangles.push_back({n, n + 1, n + 2});
    grid.triangle_material.push_back(1);
    grid.triangle_region.push_back(1);
  }
  for (const double warning : {0.0, 1e-6, 10.0, 30.0, 59.9, 75.0}) {
    const auto q = post_process::mesh_quality(grid, warning);
    double min_angle = 180;
    std::size_t worst = 0, below = 0;
    for (std::size_t i = 0; i < grid.triangles.size(); ++i) {
      const auto& t = grid.triangles[i];
      const double angle = min_angle_deg(grid.nodes[t[0]], grid.nodes[t[1]], grid.nodes[t[2]]);
      if (angle < min_angle) min_angle = angle, worst = i;
      if (angle < warning) ++below;
    }
    EXPECT_EQ(q.min_angle_deg, min_angle) << warning;
    EXPECT_EQ(q.worst_triangle, worst) << warning;
    EXPECT_EQ(q.below_warning, below) << warning;
  }
}

TEST(MergeRegions, SharedPointWithDifferentCoordinatesIsAnError) {
  auto meshes = two_squares();
  for (std::size_t i = 0; i < meshes[1].nodes.size(); ++i)
    if (meshes[1].boundary_ids[i] == long(n)) meshes[1].nodes[i].x += 1e-3;  // point (n, 0) moved
  try {
    post_process::merge_region_meshes(meshes, {"left.mesh.json", "right.mesh.json"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("right.mesh.json"), std::string::npos) << what;
    EXPECT_NE(what.find("geometry point " + std::to_string(n)), std::string::npos) << what;
  }
}

TEST(MergeRegions, ClockwiseTriangleAndBadIndexAreErrors) {
  auto meshes = two_squares();
  std::swap(meshes[0].triangles[3][1], meshes[0].triangles[3][2]);
  EXPECT_THROW(post_process::merge_region_meshes(meshes, {"a", "b"}), InputError);
  meshes = two_squares();
  meshes[1].triangles[0][0] = 100000;
  EXPECT_THROW(post_process::merge_region_meshes(meshes, {"a", "b"}), InputError);
}

// A lone region given up to the merge (its arrays taken, not copied) gives the grid and the
// errors that a copied one gives: the same nodes, triangles, tags, edges and figures; the same
// message for a clockwise triangle, an index out of range, a node twice and a repeated point id.
TEST(MergeRegions, LoneRegionTakenEqualsLoneRegionCopied) {
  auto lone = [] { return std::vector<RegionMesh>{lattice_region(3, 0, 7, 5, 0.1, 100, true, true)}; };
  const std::vector<RegionMesh> kept = lone();
  post_process::MergeStats copied_stats, taken_stats;
  const Grid copied = post_process::merge_region_meshes(kept, {"lone.json"}, {}, &copied_stats);
  const Grid taken = post_process::merge_region_meshes(lone(), {"lone.json"}, {}, &taken_stats);
  ASSERT_EQ(taken.nodes.size(), copied.nodes.size());
  for (std::size_t i = 0; i < copied.nodes.size(); ++i) EXPECT_TRUE(taken.nodes[i] == copied.nodes[i]) << i;
  EXPECT_EQ(taken.triangles, copied.triangles);
  EXPECT_EQ(taken.triangle_material, copied.triangle_material);
  EXPECT_EQ(taken.triangle_region, copied.triangle_region);
  ASSERT_EQ(taken.boundary_edges.size(), copied.boundary_edges.size());
  for (std::size_t e = 0; e < copied.boundary_edges.size(); ++e) {
    EXPECT_EQ(taken.boundary_edges[e].a, copied.boundary_edges[e].a);
    EXPECT_EQ(taken.boundary_edges[e].b, copied.boundary_edges[e].b);
    EXPECT_EQ(taken.boundary_edges[e].group, copied.boundary_edges[e].group);
  }
  EXPECT_EQ(taken_stats.input_nodes, copied_stats.input_nodes);
  EXPECT_EQ(taken_stats.interface_edges, copied_stats.interface_edges);

  auto message = [](auto&& meshes) {
    try {
      post_process::merge_region_meshes(std::forward<decltype(meshes)>(meshes), {"lone.json"});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::vector<std::function<void(RegionMesh&)>> faults = {
      [](RegionMesh& m) { std::swap(m.triangles[3][1], m.triangles[3][2]); },
      [](RegionMesh& m) { m.triangles[5][2] = 100000; },
      [](RegionMesh& m) { m.triangles[2][1] = m.triangles[2][0]; },
      [](RegionMesh& m) { m.boundary_ids[4] = m.boundary_ids[0]; },
  };
  for (std::size_t f = 0; f < faults.size(); ++f) {
    std::vector<RegionMesh> a = lone(), b = lone();
    faults[f](a[0]);
    faults[f](b[0]);
    const std::string expected = message(static_cast<const std::vector<RegionMesh>&>(a));
    EXPECT_NE(expected, "no error") << f;
    EXPECT_EQ(message(std::move(b)), expected) << f;
  }
}

TEST(MergeRegions, InterfaceNodesWithoutIdsCoalesceByExactCoordinates) {
  auto meshes = two_squares();
  for (auto& m : meshes)
    for (auto& id : m.boundary_ids) id = -1;  // origin still says "boundary"
  const Grid grid = post_process::merge_region_meshes(meshes, {});
  EXPECT_EQ(grid.nodes.size(), std::size_t((2 * n + 1) * (n + 1)));
}
