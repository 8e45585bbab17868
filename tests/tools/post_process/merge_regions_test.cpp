// Merging region meshes: interface nodes coalesced exactly once, no duplicates, interface edges
// written once with group 0, triangles and area preserved; bad input rejected with a named entity.
#include "tools/post_process/merge_regions.hpp"

#include <gtest/gtest.h>

#include <map>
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

TEST(MergeRegions, InterfaceNodesWithoutIdsCoalesceByExactCoordinates) {
  auto meshes = two_squares();
  for (auto& m : meshes)
    for (auto& id : m.boundary_ids) id = -1;  // origin still says "boundary"
  const Grid grid = post_process::merge_region_meshes(meshes, {});
  EXPECT_EQ(grid.nodes.size(), std::size_t((2 * n + 1) * (n + 1)));
}
