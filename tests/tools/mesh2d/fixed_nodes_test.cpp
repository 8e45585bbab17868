// Regions with many fixed interior nodes (a .poly file's free vertices, which stay mesh nodes and
// never move): the unit square with a jittered hex lattice of fixed nodes, dense (1.6 h apart, as
// square_circle_hole.poly at boundary resolution 50), sparse (2.7 h, as at 85) and very dense
// (1.2 h, where the fixed nodes are the mesh). mesh2d's
// defaults (the fill of the fixed nodes' own triangles, DeploymentOptions::fixed_fill_max_edge,
// and the smoothing around them, QualityOptions::fixed_sweeps) against the same run with both
// off: the mean radius ratio must rise to the target, the smallest angle stay >= 25 degrees,
// every fixed node be in the mesh once at its own coordinates, the boundary segments stay
// unsplit, the mesh conform, and two runs give the same bytes.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <map>

#include "tests/support/mesh_conformity.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"

namespace offsetmesh::mesh2d {
namespace {

constexpr double h = 0.04;                        // boundary spacing of the unit square
constexpr double target_mean_radius_ratio = 0.95;  // docs/decisions.md#quality-targets
constexpr double target_min_angle_deg = 25.0;

// The unit square with fixed nodes on a hex lattice of the given spacing, each moved by a
// deterministic jitter of up to 10% of the spacing, kept 1.2 h inside the boundary.
BoundaryFile square_with_fixed_lattice(double spacing) {
  BoundaryFile b = test::square_region(h);
  std::uint64_t state = 2024;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53) - 0.5;
  };
  const double margin = 1.2 * h, dy = spacing * std::sqrt(3.0) / 2;
  long id = 100000;
  int row = 0;
  for (double y = margin; y <= 1 - margin; y += dy, ++row)
    for (double x = margin + (row % 2 ? 0.5 * spacing : 0.0); x <= 1 - margin; x += spacing) {
      b.fixed_nodes.push_back({x + 0.2 * spacing * next(), y + 0.2 * spacing * next()});
      b.fixed_ids.push_back(id++);
    }
  return b;
}

// mesh2d's defaults with the fixed-node work off: no fill between fixed nodes, no fixed-node sweeps.
Mesh2dOptions without_fixed_node_work() {
  Mesh2dOptions o;
  o.deployment.fixed_fill_max_edge = 0;
  o.quality.fixed_sweeps = 0;
  return o;
}

void expect_fixed_nodes_kept(const BoundaryFile& b, const RegionMesh& m, const char* what) {
  std::map<long, Vec2> fixed;
  std::size_t boundary = 0;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    if (m.origin[i] == NodeOrigin::fixed) {
      EXPECT_TRUE(fixed.emplace(m.boundary_ids[i], m.nodes[i]).second) << what << ": fixed node " << m.boundary_ids[i] << " twice";
    }
    boundary += m.origin[i] == NodeOrigin::boundary;
  }
  ASSERT_EQ(fixed.size(), b.fixed_nodes.size()) << what << ": a fixed node is missing";
  for (std::size_t i = 0; i < b.fixed_nodes.size(); ++i) EXPECT_EQ(fixed.at(b.fixed_ids[i]), b.fixed_nodes[i]) << what << ": fixed node moved";
  // No node added on a segment: the boundary nodes and edges are the boundary file's.
  EXPECT_EQ(boundary, b.loops[0].points.size()) << what;
  EXPECT_EQ(m.boundary_edges.size(), b.loops[0].points.size()) << what << ": a segment was split";
  const auto report = offsetmesh::test::check_conformity(m.nodes, m.triangles, offsetmesh::test::segments_of(b));
  EXPECT_TRUE(report.ok()) << what << ": " << offsetmesh::test::summary(report);
  EXPECT_NEAR(report.mesh_area, b.area, 1e-9 * b.area) << what;
}

struct Compared {
  MeshQuality before, after;
  std::size_t fill_points = 0;
};

Compared mesh_both_ways(const BoundaryFile& b, const char* what) {
  const Mesh2dResult before = mesh_region(b, without_fixed_node_work());
  const Mesh2dResult after = mesh_region(b, Mesh2dOptions{});
  std::printf("[fixed-nodes] %s, %zu fixed nodes: without %s | with %s | %zu fill points, %zu fixed-node moves\n", what,
              b.fixed_nodes.size(), before.quality.summary().c_str(), after.quality.summary().c_str(),
              after.deployment.fixed_fill_points, after.triangulation.quality_fixed_moved);
  expect_fixed_nodes_kept(b, before.mesh, what);
  expect_fixed_nodes_kept(b, after.mesh, what);
  EXPECT_GE(after.quality.min_angle_deg, target_min_angle_deg) << what;
  EXPECT_GE(after.quality.mean_radius_ratio, target_mean_radius_ratio) << what;

  const Mesh2dResult again = mesh_region(b, Mesh2dOptions{});
  EXPECT_EQ(again.mesh.nodes, after.mesh.nodes) << what << ": not deterministic";
  EXPECT_EQ(again.mesh.triangles, after.mesh.triangles) << what << ": not deterministic";
  return {before.quality, after.quality, after.deployment.fixed_fill_points};
}

TEST(FixedNodes, DenseLatticeIsFilledBetweenItsNodes) {
  const BoundaryFile b = square_with_fixed_lattice(1.6 * h);
  const Compared q = mesh_both_ways(b, "fixed nodes 1.6 h apart");
  EXPECT_GT(q.after.mean_radius_ratio, q.before.mean_radius_ratio + 0.02);
}

// Too sparse for the fill (the rows pass between the fixed nodes): only the smoothing acts.
TEST(FixedNodes, SparseLatticeIsSmoothedAround) {
  const BoundaryFile b = square_with_fixed_lattice(2.7 * h);
  const Compared q = mesh_both_ways(b, "fixed nodes 2.7 h apart");
  EXPECT_EQ(q.fill_points, 0u);
  EXPECT_GT(q.after.mean_radius_ratio, q.before.mean_radius_ratio);
}

// So dense that the fixed nodes are the mesh (1.2 h apart): no fill, and no worse.
TEST(FixedNodes, VeryDenseLatticeIsLeftToItself) {
  const BoundaryFile b = square_with_fixed_lattice(1.2 * h);
  const Compared q = mesh_both_ways(b, "fixed nodes 1.2 h apart");
  EXPECT_EQ(q.fill_points, 0u);
  EXPECT_GE(q.after.mean_radius_ratio, q.before.mean_radius_ratio);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
