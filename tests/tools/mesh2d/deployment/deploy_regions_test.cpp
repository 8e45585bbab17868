// Whole-region invariants of deploy_nodes() on a square, a disk and an annulus at uniform size,
// for both placements: every deployed node inside the region, no two nodes closer than 0.4 h, the
// triangle count near area / (sqrt(3)/4 h^2); and the element quality of the resulting CDT.
// Also slits (offset on both sides) and fixed nodes (kept, with a clearance).
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/mesh_quality.hpp"
#include "tools/mesh2d/point_grid.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::circle;
using deploy_test::ConstantSizeFixture;
using deploy_test::make_boundary;
using deploy_test::rectangle;

constexpr double h = 0.5;
const double equilateral_area = std::sqrt(3.0) / 4 * h * h;

struct Case {
  const char* name;
  BoundaryFile boundary;
};

std::vector<Case> cases() {
  return {{"square", make_boundary({rectangle(0, 0, 10, 10, h, true)})},
          {"disk", make_boundary({circle({0, 0}, 5, h, true)})},
          {"annulus", make_boundary({circle({0, 0}, 5, h, true), circle({0, 0}, 2, h, false)})}};
}

bool inside_region(const BoundaryFile& b, Vec2 p) {
  if (!point_in_polygon(p, b.loops[0].points)) return false;
  for (std::size_t k = 1; k < b.loops.size(); ++k)
    if (point_in_polygon(p, b.loops[k].points)) return false;
  return true;
}

// Smallest distance from a deployed node to any other node, through a grid (cells of h). Pairs of
// input nodes are not counted (a slit may start on a loop's node).
double min_node_distance(const std::vector<DeployedNode>& nodes) {
  BoundingBox box;
  for (const auto& n : nodes) box.add(n.position);
  PointGrid grid(box, h);
  double best = INFINITY;
  for (const auto& n : nodes) {
    if (n.origin == NodeOrigin::boundary || n.origin == NodeOrigin::fixed) {
      grid.add(n.position);
      continue;
    }
    for (double r = 0.05 * h; r <= h; r += 0.05 * h)
      if (grid.any_within(n.position, r)) {
        best = std::min(best, r);
        break;
      }
    grid.add(n.position);
  }
  return best;
}

void check_region(const Case& c, Placement placement) {
  ConstantSizeFixture size(h);
  DeploymentOptions opt;
  opt.placement = placement;
  DeploymentStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  const auto nodes = deploy_nodes(c.boundary, size.blended, opt, &stats);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t boundary_nodes = 0;
  for (const auto& l : c.boundary.loops) boundary_nodes += l.points.size();
  ASSERT_GT(nodes.size(), boundary_nodes);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (i < boundary_nodes) {
      EXPECT_EQ(nodes[i].origin, NodeOrigin::boundary);
      continue;
    }
    EXPECT_TRUE(inside_region(c.boundary, nodes[i].position)) << c.name << ": node " << i << " outside";
    EXPECT_GE(nodes[i].layer, 1);
  }
  EXPECT_GE(min_node_distance(nodes), 0.4 * h) << c.name;

  const RegionMesh mesh = triangulate_region(c.boundary, nodes);
  const MeshQuality q = compute_mesh_quality(mesh.nodes, mesh.triangles, [](Vec2) { return h; });
  const double expected_triangles = c.boundary.area / equilateral_area;
  std::cout << "[deploy] " << c.name << " " << (placement == Placement::paper ? "paper" : "staggered")
            << ": layers " << stats.layers << ", nodes " << nodes.size() << ", triangles " << q.triangles
            << " (area/(sqrt3/4 h^2) = " << expected_triangles << "), mean 2r/R " << q.mean_radius_ratio
            << ", min angle " << q.min_angle_deg << ", edges in band " << q.edge_share_in_band
            << ", secondary " << stats.secondary_points << ", rejected " << stats.rejected_points
            << ", deploy " << seconds * 1e3 << " ms\n";
  EXPECT_GT(q.triangles, 0.8 * expected_triangles) << c.name;
  EXPECT_LT(q.triangles, 1.25 * expected_triangles) << c.name;
  EXPECT_NEAR(q.area, c.boundary.area, 1e-6 * c.boundary.area);
  if (placement == Placement::staggered) {
    EXPECT_GE(q.mean_radius_ratio, 0.95) << c.name;
    EXPECT_GE(q.min_angle_deg, 25.0) << c.name;
  } else {  // stacked points make right triangles: 2r/R = 0.83 for an isosceles right triangle
    EXPECT_GE(q.mean_radius_ratio, 0.78) << c.name;
    EXPECT_GE(q.min_angle_deg, 20.0) << c.name;
  }
}

TEST(DeploymentRegions, StaggeredPlacementFillsSquareDiskAnnulus) {
  for (const Case& c : cases()) check_region(c, Placement::staggered);
}

TEST(DeploymentRegions, PaperPlacementFillsSquareDiskAnnulus) {
  for (const Case& c : cases()) check_region(c, Placement::paper);
}

TEST(DeploymentRegions, DeterministicAndBoundaryNodesFirst) {
  const Case c = cases()[2];
  ConstantSizeFixture size(h);
  const auto a = deploy_nodes(c.boundary, size.blended, {});
  const auto b = deploy_nodes(c.boundary, size.blended, {});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].position, b[i].position);
  std::size_t k = 0;
  for (const auto& loop : c.boundary.loops)
    for (std::size_t i = 0; i < loop.points.size(); ++i, ++k) {
      EXPECT_EQ(a[k].position, loop.points[i]);
      EXPECT_EQ(a[k].boundary_id, loop.point_ids[i]);
    }
}

TEST(DeploymentRegions, SlitIsOffsetOnBothSides) {
  ConstantSizeFixture size(h);
  BoundaryFile b = make_boundary({rectangle(0, 0, 10, 10, h, true)});
  BoundarySlit slit;
  for (int i = 0; i <= 8; ++i) {
    slit.points.push_back({3 + 0.5 * i, 5});
    slit.point_ids.push_back(1000 + i);
    if (i < 8) slit.groups.push_back(3);
  }
  b.slits.push_back(slit);
  for (Placement placement : {Placement::staggered, Placement::paper}) {
    DeploymentOptions opt;
    opt.placement = placement;
    const auto nodes = deploy_nodes(b, size.blended, opt);
    int above = 0, below = 0, slit_nodes = 0;
    for (const auto& n : nodes) {
      if (n.origin == NodeOrigin::boundary && n.boundary_id >= 1000) ++slit_nodes;
      if (n.layer != 1) continue;
      const Vec2 p = n.position;
      if (p.x > 3.5 && p.x < 6.5 && p.y > 5 + 0.3 * h && p.y < 5 + 1.2 * h) ++above;
      if (p.x > 3.5 && p.x < 6.5 && p.y < 5 - 0.3 * h && p.y > 5 - 1.2 * h) ++below;
    }
    EXPECT_EQ(slit_nodes, 9);
    EXPECT_GE(above, 5);
    EXPECT_GE(below, 5);
    EXPECT_GE(min_node_distance(nodes), 0.4 * h);
    // The mesh respects the slit.
    const RegionMesh mesh = triangulate_region(b, nodes);
    EXPECT_GT(mesh.triangles.size(), 0.8 * b.area / equilateral_area);
  }
}

TEST(DeploymentRegions, SlitFromTheOuterBoundaryIsMeshedOnBothSides) {
  // An edge crack: the slit starts on the outer loop's bottom side and runs up to the middle.
  ConstantSizeFixture size(h);
  BoundaryFile b = make_boundary({rectangle(0, 0, 10, 10, h, true)});
  BoundarySlit slit;
  for (int i = 0; i <= 10; ++i) {
    slit.points.push_back({5, 0.5 * i});
    slit.point_ids.push_back(2000 + i);
    if (i < 10) slit.groups.push_back(3);
  }
  b.slits.push_back(slit);
  for (Placement placement : {Placement::staggered, Placement::paper}) {
    DeploymentOptions opt;
    opt.placement = placement;
    DeploymentStats stats;
    const auto nodes = deploy_nodes(b, size.blended, opt, &stats);
    int left = 0, right = 0;
    for (const auto& n : nodes) {
      if (n.origin == NodeOrigin::boundary) continue;
      EXPECT_TRUE(inside_region(b, n.position));
      const Vec2 p = n.position;
      if (p.y > 0.5 && p.y < 4.5 && std::fabs(p.x - 5) < 1.2 * h) (p.x < 5 ? left : right)++;
    }
    EXPECT_GE(left, 5);
    EXPECT_GE(right, 5);
    EXPECT_GE(min_node_distance(nodes), 0.4 * h);
    const RegionMesh mesh = triangulate_region(b, nodes);
    const MeshQuality q = compute_mesh_quality(mesh.nodes, mesh.triangles);
    EXPECT_NEAR(q.area, 100, 1e-6);
    EXPECT_GE(q.min_angle_deg, 15.0);
  }
}

TEST(DeploymentRegions, FixedNodesAreKeptWithAClearance) {
  ConstantSizeFixture size(h);
  BoundaryFile b = make_boundary({rectangle(0, 0, 10, 10, h, true)});
  b.fixed_nodes = {{5.1, 5.2}, {2.3, 7.7}};
  b.fixed_ids = {500, 501};
  DeploymentOptions opt;
  opt.fixed_node_clearance = 0.8;
  const auto nodes = deploy_nodes(b, size.blended, opt);
  const std::size_t first_fixed = b.loops[0].points.size();
  ASSERT_EQ(nodes[first_fixed].origin, NodeOrigin::fixed);
  EXPECT_EQ(nodes[first_fixed].position, b.fixed_nodes[0]);
  EXPECT_EQ(nodes[first_fixed + 1].boundary_id, 501);
  for (std::size_t i = first_fixed + 2; i < nodes.size(); ++i)
    for (const Vec2& f : b.fixed_nodes) EXPECT_GE(distance(nodes[i].position, f), 0.8 * h);
}

}  // namespace
}  // namespace offsetmesh::mesh2d

namespace offsetmesh::mesh2d {
namespace {

// Timing, not a check (run with --gtest_also_run_disabled_tests): about 1M nodes deployed in a
// square at h = 1, and a plate with 64 holes; prints nodes per second of deploy_nodes() alone.
TEST(DeploymentRegions, DISABLED_TimingMillionNodes) {
  ConstantSizeFixture size(1.0);
  const double side = std::sqrt(1.0e6 * std::sqrt(3.0) / 2);
  std::vector<std::vector<Vec2>> plate{rectangle(0, 0, side, side, 1.0, true)};
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      plate.push_back(circle({side * (i + 0.5) / 8, side * (j + 0.5) / 8}, side / 40, 1.0, false));
  for (const auto& loops : {std::vector<std::vector<Vec2>>{plate[0]}, plate}) {
    const BoundaryFile b = make_boundary(loops);
    DeploymentStats stats;
    const auto t0 = std::chrono::steady_clock::now();
    const auto nodes = deploy_nodes(b, size.blended, {}, &stats);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[deploy timing] " << loops.size() - 1 << " holes: " << nodes.size() << " nodes, " << stats.layers
              << " layers, " << stats.boolean_operations << " Booleans, " << stats.crossings << " crossings, "
              << stats.collapsed_regions << " collapsed, " << stats.rejected_points << " rejected, " << s << " s, "
              << nodes.size() / s << " nodes/s\n";
  }
}

}  // namespace
}  // namespace offsetmesh::mesh2d
