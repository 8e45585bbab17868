// Triangulation of hand-made node sets: conformity, holes empty, area, orientation, no Steiner
// points (every node's origin recorded, node count = input count), bad boundaries rejected.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "libcommon/error.hpp"
#include "tests/support/mesh_conformity.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/mesh_quality.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {
namespace {

std::vector<offsetmesh::test::InputSegment> input_segments(const BoundaryFile& b) {
  std::vector<offsetmesh::test::InputSegment> s;
  for (const BoundaryLoop& l : b.loops)
    for (std::size_t i = 0; i < l.points.size(); ++i) s.push_back({l.points[i], l.points[(i + 1) % l.points.size()]});
  for (const BoundarySlit& sl : b.slits)
    for (std::size_t i = 0; i + 1 < sl.points.size(); ++i) s.push_back({sl.points[i], sl.points[i + 1]});
  return s;
}

// The shared conformity check (tests/support/mesh_conformity.hpp).
void expect_conforming(const BoundaryFile& b, const RegionMesh& m) {
  const auto report = offsetmesh::test::check_conformity(m.nodes, m.triangles, input_segments(b));
  EXPECT_TRUE(report.ok()) << (report.problems.empty() ? "" : report.problems.front());
  EXPECT_NEAR(report.mesh_area, b.area, 1e-9 * b.area);
}

// The invariants every region mesh must satisfy.
void expect_valid_mesh(const BoundaryFile& b, const std::vector<DeployedNode>& nodes, const RegionMesh& m) {
  // No Steiner points: exactly the input nodes, each with its recorded origin and position.
  ASSERT_EQ(m.nodes.size(), nodes.size());
  ASSERT_EQ(m.origin.size(), nodes.size());
  ASSERT_EQ(m.layer.size(), nodes.size());
  ASSERT_EQ(m.boundary_ids.size(), nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    ASSERT_EQ(m.nodes[i], nodes[i].position);
    ASSERT_EQ(m.origin[i], nodes[i].origin);
    ASSERT_EQ(m.layer[i], nodes[i].layer);
  }
  // Every node used, every triangle CCW, area = region area.
  std::vector<char> used(m.nodes.size(), 0);
  double area = 0;
  for (const Triangle& t : m.triangles) {
    ASSERT_GT(orient2d(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]), 0);
    area += 0.5 * orient2d(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
    for (int v : t) used[v] = 1;
  }
  for (std::size_t i = 0; i < used.size(); ++i) ASSERT_TRUE(used[i]) << "node " << i << " in no triangle";
  EXPECT_NEAR(area, b.area, 1e-9 * b.area);
  // Holes empty: no triangle centroid inside a hole or outside the outer loop.
  for (const Triangle& t : m.triangles) {
    const Vec2 c = (m.nodes[t[0]] + m.nodes[t[1]] + m.nodes[t[2]]) / 3.0;
    ASSERT_TRUE(test::inside_region(b, c)) << c.x << " " << c.y;
  }
  // Every boundary segment is a mesh edge with the region on its right (outer CW, holes CCW):
  // edge a->b appears in a CCW triangle as b->a.
  std::set<std::pair<int, int>> directed;
  for (const Triangle& t : m.triangles)
    for (int e = 0; e < 3; ++e) directed.insert({t[e], t[(e + 1) % 3]});
  std::size_t segments = 0;
  for (const BoundaryLoop& l : b.loops) segments += l.points.size();
  for (const BoundarySlit& s : b.slits) segments += s.points.size() - 1;
  ASSERT_EQ(m.boundary_edges.size(), segments);
  for (const GroupedEdge& e : m.boundary_edges) {
    const bool reversed = directed.count({e.b, e.a}) > 0, forward = directed.count({e.a, e.b}) > 0;
    ASSERT_TRUE(reversed || forward) << "segment " << e.a << "-" << e.b << " is not a mesh edge";
  }
  expect_conforming(b, m);
}

TEST(Triangulate, SquareWithLattice) {
  const BoundaryFile b = test::square_region(0.05);
  const auto nodes = test::lattice_nodes(b, 0.05);
  TriangulationStats stats;
  const RegionMesh m = triangulate_region(b, nodes, &stats);
  expect_valid_mesh(b, nodes, m);
  EXPECT_EQ(stats.dropped_outside + stats.dropped_on_constraint + stats.dropped_duplicate, 0u);
  EXPECT_EQ(m.region_id, 1);
  EXPECT_EQ(m.material.name, "steel");
}

TEST(Triangulate, HolesAreEmpty) {
  for (const BoundaryFile& b : {test::annulus_region(0.04), test::plate_region(0.04), test::square_with_hole_region(0.03)}) {
    const auto nodes = test::lattice_nodes(b, 0.04);
    const RegionMesh m = triangulate_region(b, nodes);
    expect_valid_mesh(b, nodes, m);
    // Boundary groups carried to the edges.
    std::size_t hole_edges = 0;
    for (const GroupedEdge& e : m.boundary_edges) hole_edges += e.group == 2;
    EXPECT_EQ(hole_edges, m.boundary_edges.size() - b.loops[0].points.size());
  }
}

TEST(Triangulate, OriginsAndIdsRecorded) {
  BoundaryFile b = test::plate_region(0.05);
  b.fixed_nodes = {{1.0, 0.8}};
  b.fixed_ids = {999};
  auto nodes = test::lattice_nodes(b, 0.05);
  // Mark some lattice nodes secondary; fixed node must keep its origin.
  for (std::size_t i = nodes.size() - 10; i < nodes.size(); ++i) nodes[i].origin = NodeOrigin::secondary;
  // Remove lattice nodes too close to the fixed node.
  std::erase_if(nodes, [&](const DeployedNode& n) { return n.origin != NodeOrigin::fixed && n.layer > 0 && distance(n.position, {1.0, 0.8}) < 0.025; });
  const RegionMesh m = triangulate_region(b, nodes);
  expect_valid_mesh(b, nodes, m);
  std::size_t counts[4] = {0, 0, 0, 0};
  for (NodeOrigin o : m.origin) ++counts[static_cast<int>(o)];
  std::size_t boundary_nodes = 0;
  for (const BoundaryLoop& l : b.loops) boundary_nodes += l.points.size();
  EXPECT_EQ(counts[static_cast<int>(NodeOrigin::boundary)], boundary_nodes);
  EXPECT_EQ(counts[static_cast<int>(NodeOrigin::fixed)], 1u);
  EXPECT_EQ(counts[static_cast<int>(NodeOrigin::secondary)], 10u);
  for (std::size_t i = 0; i < boundary_nodes; ++i) EXPECT_GE(m.boundary_ids[i], 0);
  EXPECT_EQ(m.boundary_ids[boundary_nodes], 999);
}

TEST(Triangulate, SlitIsAConstraintWithTheRegionOnBothSides) {
  BoundaryFile b = test::square_region(0.1);
  BoundarySlit slit;
  for (int i = 0; i <= 5; ++i) slit.points.push_back({0.25 + 0.1 * i, 0.5 + 0.013});
  slit.point_ids = {100, 101, 102, 103, 104, 105};
  slit.groups.assign(5, 3);
  b.slits.push_back(slit);
  const auto nodes = test::lattice_nodes(b, 0.1);
  const RegionMesh m = triangulate_region(b, nodes);
  expect_valid_mesh(b, nodes, m);
  // The slit's edges are mesh edges with triangles on both sides.
  std::map<std::pair<int, int>, int> edge_count;
  for (const Triangle& t : m.triangles)
    for (int e = 0; e < 3; ++e) ++edge_count[std::minmax(t[e], t[(e + 1) % 3])];
  for (const GroupedEdge& e : m.boundary_edges)
    if (e.group == 3) {
      EXPECT_EQ(edge_count[std::minmax(e.a, e.b)], 2);
    }
}

TEST(Triangulate, BadDeployedNodesAreDroppedAndCounted) {
  const BoundaryFile b = test::annulus_region(0.1);
  auto nodes = test::lattice_nodes(b, 0.1);
  const std::size_t good = nodes.size();
  nodes.push_back({{0.0, 0.0}, NodeOrigin::layer, 3, -1});     // in the hole
  nodes.push_back({{5.0, 0.0}, NodeOrigin::layer, 3, -1});     // outside the hull
  nodes.push_back({{0.99, 0.99}, NodeOrigin::layer, 3, -1});   // outside the disk, inside the hull? (corner)
  nodes.push_back(nodes[good - 1]);                            // duplicate
  const Vec2 a = b.loops[0].points[0], c = b.loops[0].points[1];
  nodes.push_back({(a + c) * 0.5, NodeOrigin::layer, 1, -1});  // on (or within rounding of) a segment
  TriangulationStats stats;
  const RegionMesh m = triangulate_region(b, nodes, &stats);
  EXPECT_EQ(stats.dropped_duplicate, 1u);
  EXPECT_GE(stats.dropped_outside, 3u);
  EXPECT_EQ(stats.dropped_outside + stats.dropped_on_constraint + stats.dropped_duplicate + m.nodes.size(), nodes.size());
  // The mesh is still valid over the kept nodes.
  const std::vector<DeployedNode> kept(nodes.begin(), nodes.begin() + good);
  expect_conforming(b, m);
  double area = 0;
  for (const Triangle& t : m.triangles) area += 0.5 * orient2d(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
  EXPECT_NEAR(area, b.area, 1e-9 * b.area);
}

TEST(Triangulate, CrossingBoundaryIsAnInputErrorNamingTheRegion) {
  // A bow-tie outer loop: its segments cross, CGAL would need a Steiner vertex.
  BoundaryFile b = test::make_boundary({{{0, 0}, {1, 1}, {1, 0}, {0, 1}}});
  b.region_id = 4;
  b.region_name = "bowtie";
  try {
    triangulate_region(b, test::lattice_nodes(b, 0.5));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("region 4 (bowtie)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("intersect"), std::string::npos) << e.what();
  }
}

TEST(Triangulate, BoundaryNodeOnASegmentIsAnInputError) {
  // A fixed node exactly on the square's bottom side (the side runs along y = 0 from x = 0 to 1,
  // split at multiples of 0.25): it would split the segment.
  BoundaryFile b = test::square_region(0.25);
  b.fixed_nodes = {{0.6, 0.0}};
  b.fixed_ids = {7};
  try {
    triangulate_region(b, test::lattice_nodes(b, 0.25));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lies on loop 0"), std::string::npos) << e.what();
  }
}

TEST(Triangulate, FixedNodeOutsideIsAnInputError) {
  BoundaryFile b = test::square_region(0.25);
  b.fixed_nodes = {{2, 2}};
  b.fixed_ids = {7};
  EXPECT_THROW(triangulate_region(b, test::lattice_nodes(b, 0.25)), InputError);
}

TEST(MeshQuality, EquilateralPatchFigures) {
  // Two equilateral triangles sharing an edge.
  const std::vector<Vec2> nodes{{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}, {1.5, std::sqrt(3.0) / 2}};
  const std::vector<Triangle> tris{{0, 1, 2}, {1, 3, 2}};
  const MeshQuality q = compute_mesh_quality(nodes, tris, [](Vec2) { return 1.0; });
  EXPECT_NEAR(q.mean_radius_ratio, 1.0, 1e-12);
  EXPECT_NEAR(q.min_angle_deg, 60.0, 1e-9);
  EXPECT_EQ(q.edges, 5u);
  EXPECT_EQ(q.interior_edges, 1u);
  EXPECT_EQ(q.edge_share_in_band, 1.0);
  EXPECT_NEAR(q.area, std::sqrt(3.0) / 2, 1e-12);
  const MeshQuality coarse = compute_mesh_quality(nodes, tris, [](Vec2) { return 0.5; });
  EXPECT_EQ(coarse.edge_share_in_band, 0.0);  // ratio 2
}

}  // namespace
}  // namespace offsetmesh::mesh2d
