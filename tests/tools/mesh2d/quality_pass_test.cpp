// The quality pass after the CDT (QualityOptions, triangulate.hpp) on known bad meshes: a square
// whose boundary spacing grades 10x along the sides, filled with a jittered lattice at the coarse
// size (the situation of the external cases: boundary spacing changing fast, fronts meeting at
// odd distances), and the plate with the same jitter. The pass must lift the smallest angle to
// >= 25 degrees (input corners excluded: none is sharper than 90 degrees here), keep the mesh
// conforming with the same boundary nodes (no node added on a segment, none moved), add no node
// outside, and give the same bytes twice.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>

#include "tests/support/mesh_conformity.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/mesh_quality.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {
namespace {

constexpr double target_min_angle_deg = 25.0;  // docs/decisions.md#quality-targets

// A deterministic jitter of the deployed (non-boundary) nodes by up to `fraction` x h.
std::vector<DeployedNode> jittered(std::vector<DeployedNode> nodes, double h, double fraction) {
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53) - 0.5;
  };
  for (DeployedNode& n : nodes)
    if (n.origin != NodeOrigin::boundary && n.origin != NodeOrigin::fixed) {
      n.position.x += 2 * fraction * h * next();
      n.position.y += 2 * fraction * h * next();
    }
  return nodes;
}

BoundaryFile graded_square() {
  // h = 0.01 at y = 0 growing to 0.1 at y = 1: bottom fine, top coarse, sides graded.
  return test::make_boundary({test::discretise_polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, [](Vec2 p) { return 0.01 + 0.09 * p.y; })});
}

void expect_improved(const BoundaryFile& b, const std::vector<DeployedNode>& nodes, const char* what) {
  QualityOptions off;
  QualityOptions on;
  on.improve = true;
  TriangulationStats raw_stats, stats;
  const RegionMesh raw = triangulate_region(b, nodes, &raw_stats, off);
  const RegionMesh m = triangulate_region(b, nodes, &stats, on);
  const MeshQuality q_raw = compute_mesh_quality(raw.nodes, raw.triangles);
  const MeshQuality q = compute_mesh_quality(m.nodes, m.triangles);
  std::printf("[quality-pass] %s: CDT %s | pass %s | %zu -> %zu bad, %zu inserted, %zu rejected, %zu moves\n", what,
              q_raw.summary().c_str(), q.summary().c_str(), stats.quality_bad_before, stats.quality_bad_after,
              stats.quality_inserted, stats.quality_rejected, stats.quality_moved);
  EXPECT_LT(q_raw.min_angle_deg, 15.0) << what << ": the fixture should be bad without the pass";
  EXPECT_GE(q.min_angle_deg, target_min_angle_deg) << what;
  EXPECT_GE(q.mean_radius_ratio, q_raw.mean_radius_ratio) << what;

  // Conforming, every triangle positive, area kept.
  const auto report = offsetmesh::test::check_conformity(m.nodes, m.triangles, offsetmesh::test::segments_of(b));
  EXPECT_TRUE(report.ok()) << what << ": " << offsetmesh::test::summary(report);
  EXPECT_NEAR(report.mesh_area, b.area, 1e-9 * b.area) << what;

  // Boundary nodes: the same ones (by geometry id), at the same coordinates; the segments the same
  // edges between them (none split); new nodes inside, recorded as secondary, not on the boundary.
  auto boundary_nodes = [](const RegionMesh& mesh) {
    std::map<long, Vec2> by_id;
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
      if (mesh.origin[i] == NodeOrigin::boundary || mesh.origin[i] == NodeOrigin::fixed) by_id[mesh.boundary_ids[i]] = mesh.nodes[i];
    return by_id;
  };
  const auto raw_boundary = boundary_nodes(raw);
  EXPECT_FALSE(raw_boundary.empty());
  EXPECT_TRUE(boundary_nodes(m) == raw_boundary) << what << ": boundary nodes differ";
  ASSERT_EQ(m.boundary_edges.size(), raw.boundary_edges.size()) << what << ": a segment was split";
  for (std::size_t i = 0; i < m.boundary_edges.size(); ++i) {
    EXPECT_EQ(m.nodes[m.boundary_edges[i].a], raw.nodes[raw.boundary_edges[i].a]);
    EXPECT_EQ(m.nodes[m.boundary_edges[i].b], raw.nodes[raw.boundary_edges[i].b]);
  }
  std::size_t secondary = 0, raw_secondary = 0;
  for (NodeOrigin o : raw.origin) raw_secondary += o == NodeOrigin::secondary;
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.origin[i] == NodeOrigin::secondary) {
      ++secondary;
      EXPECT_EQ(m.boundary_ids[i], -1);
      EXPECT_TRUE(test::inside_region(b, m.nodes[i])) << what << ": node outside";
    }
  EXPECT_GE(secondary + stats.quality_removed, raw_secondary + stats.quality_inserted) << what;
  EXPECT_LT(double(stats.quality_inserted), 0.3 * double(raw.nodes.size())) << what;

  // Deterministic: the same nodes and triangles, bit for bit.
  const RegionMesh again = triangulate_region(b, nodes, nullptr, on);
  ASSERT_EQ(again.nodes.size(), m.nodes.size());
  ASSERT_EQ(again.triangles.size(), m.triangles.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) ASSERT_EQ(again.nodes[i], m.nodes[i]);
  for (std::size_t i = 0; i < m.triangles.size(); ++i) ASSERT_EQ(again.triangles[i], m.triangles[i]);
}

TEST(QualityPass, GradedBoundaryJitteredLattice) {
  const BoundaryFile b = graded_square();
  expect_improved(b, jittered(test::lattice_nodes(b, 0.05), 0.05, 0.3), "graded square");
}

TEST(QualityPass, PlateJitteredLattice) {
  const BoundaryFile b = test::plate_region(0.04);
  expect_improved(b, jittered(test::lattice_nodes(b, 0.04), 0.04, 0.35), "plate");
}

// The mean smoothing (QualityOptions::mean_sweeps, on by default) against the same pass without
// it, on the plate filled by a lightly jittered lattice (a mesh already at >= 25 degrees where the
// mean is what is left to gain): the mean radius ratio rises, the smallest angle does not fall, the
// boundary nodes and segments are the same, the mesh conforms, and two runs give the same bytes.
TEST(QualityPass, MeanSmoothingRaisesTheMeanRadiusRatio) {
  const BoundaryFile b = test::plate_region(0.04);
  const std::vector<DeployedNode> nodes = jittered(test::lattice_nodes(b, 0.04), 0.04, 0.2);
  QualityOptions without;
  without.improve = true;
  without.global_sweeps = 2;
  without.mean_sweeps = 0;
  QualityOptions with = without;
  with.mean_sweeps = QualityOptions{}.mean_sweeps;
  ASSERT_GT(with.mean_sweeps, 0) << "the mean smoothing should be on by default";
  TriangulationStats s0, s1;
  const RegionMesh m0 = triangulate_region(b, nodes, &s0, without);
  const RegionMesh m1 = triangulate_region(b, nodes, &s1, with);
  const MeshQuality q0 = compute_mesh_quality(m0.nodes, m0.triangles);
  const MeshQuality q1 = compute_mesh_quality(m1.nodes, m1.triangles);
  std::printf("[quality-pass] plate, mean smoothing: without %s | with %s | %zu mean moves\n", q0.summary().c_str(),
              q1.summary().c_str(), s1.quality_mean_moved);
  EXPECT_GT(s1.quality_mean_moved, 0u);
  EXPECT_GE(q1.mean_radius_ratio, q0.mean_radius_ratio + 0.003);
  EXPECT_GE(q1.min_angle_deg, q0.min_angle_deg - 1e-9);
  EXPECT_GE(q1.min_angle_deg, target_min_angle_deg);

  const auto report = offsetmesh::test::check_conformity(m1.nodes, m1.triangles, offsetmesh::test::segments_of(b));
  EXPECT_TRUE(report.ok()) << offsetmesh::test::summary(report);
  EXPECT_NEAR(report.mesh_area, b.area, 1e-9 * b.area);
  // Boundary and fixed nodes: the same ones at the same coordinates, segments unsplit.
  std::map<long, Vec2> boundary0, boundary1;
  for (std::size_t i = 0; i < m0.nodes.size(); ++i)
    if (m0.origin[i] == NodeOrigin::boundary || m0.origin[i] == NodeOrigin::fixed) boundary0[m0.boundary_ids[i]] = m0.nodes[i];
  for (std::size_t i = 0; i < m1.nodes.size(); ++i)
    if (m1.origin[i] == NodeOrigin::boundary || m1.origin[i] == NodeOrigin::fixed) boundary1[m1.boundary_ids[i]] = m1.nodes[i];
  EXPECT_FALSE(boundary0.empty());
  EXPECT_TRUE(boundary0 == boundary1) << "boundary nodes differ";
  ASSERT_EQ(m1.boundary_edges.size(), m0.boundary_edges.size());
  for (std::size_t i = 0; i < m1.boundary_edges.size(); ++i) {
    EXPECT_EQ(m1.nodes[m1.boundary_edges[i].a], m0.nodes[m0.boundary_edges[i].a]);
    EXPECT_EQ(m1.nodes[m1.boundary_edges[i].b], m0.nodes[m0.boundary_edges[i].b]);
  }
  for (std::size_t i = 0; i < m1.nodes.size(); ++i)
    if (m1.origin[i] != NodeOrigin::boundary && m1.origin[i] != NodeOrigin::fixed)
      EXPECT_TRUE(test::inside_region(b, m1.nodes[i])) << "node " << i << " outside";

  const RegionMesh again = triangulate_region(b, nodes, nullptr, with);
  ASSERT_EQ(again.nodes.size(), m1.nodes.size());
  ASSERT_EQ(again.triangles.size(), m1.triangles.size());
  for (std::size_t i = 0; i < m1.nodes.size(); ++i) ASSERT_EQ(again.nodes[i], m1.nodes[i]);
  for (std::size_t i = 0; i < m1.triangles.size(); ++i) ASSERT_EQ(again.triangles[i], m1.triangles[i]);
}

TEST(QualityPass, OffLeavesTheCdtAlone) {
  // The default QualityOptions (improve = false): exactly the input nodes, no Steiner point.
  const BoundaryFile b = graded_square();
  const std::vector<DeployedNode> nodes = jittered(test::lattice_nodes(b, 0.05), 0.05, 0.3);
  TriangulationStats stats;
  const RegionMesh m = triangulate_region(b, nodes, &stats);
  EXPECT_EQ(stats.quality_inserted, 0u);
  EXPECT_EQ(stats.quality_moved, 0u);
  std::size_t dropped = stats.dropped_outside + stats.dropped_on_constraint + stats.dropped_duplicate;
  EXPECT_EQ(m.nodes.size() + dropped + stats.merged_boundary_nodes, nodes.size());
}

}  // namespace
}  // namespace offsetmesh::mesh2d
