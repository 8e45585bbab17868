// The conformity checker on hand-made meshes: a good mesh passes, each defect is detected, and a
// million triangles are checked in about a second.
#include "tests/support/mesh_conformity.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>

#include "formats/boundary_file.hpp"

namespace offsetmesh::test {
namespace {

struct Mesh {
  std::vector<Vec2> nodes;
  std::vector<Triangle> triangles;
};

// The unit square as an n x n node structured grid, each cell cut by its (0,0)-(1,1) diagonal.
Mesh square_mesh(int n) {
  Mesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.nodes.push_back({double(i) / (n - 1), double(j) / (n - 1)});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

std::vector<InputSegment> square_sides() { return {{{0, 0}, {1, 0}}, {{1, 0}, {1, 1}}, {{1, 1}, {0, 1}}, {{0, 1}, {0, 0}}}; }

TEST(MeshConformity, GoodSquareMeshPasses) {
  const Mesh m = square_mesh(11);
  auto segments = square_sides();
  segments.push_back({{0.5, 0}, {0.5, 1}});   // an interface along a grid line, 10 mesh edges long
  segments.push_back({{0.2, 0.2}, {0.7, 0.7}});  // along the cell diagonals
  segments.push_back({{0.3, 0.4}, {0.3, 0.5}});  // a single-edge slit inside
  const ConformityReport r = check_conformity(m.nodes, m.triangles, segments);
  EXPECT_TRUE(r.ok()) << summary(r);
  EXPECT_EQ(r.triangles, 200u);
  EXPECT_EQ(r.nodes, 121u);
  EXPECT_NEAR(r.mesh_area, 1.0, 1e-12);
  EXPECT_NEAR(r.min_angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(r.mean_radius_ratio, 2.0 / (1.0 + std::sqrt(2.0)), 1e-12);  // right isosceles: 2r/R = 0.828
}

TEST(MeshConformity, NodesWithinRoundingOfTheSegmentCount) {
  Mesh m = square_mesh(5);
  m.nodes[2].y = 1e-15;  // a boundary node off the line by rounding
  const ConformityReport r = check_conformity(m.nodes, m.triangles, square_sides());
  EXPECT_TRUE(r.ok()) << summary(r);
}

TEST(MeshConformity, FlippedTriangleIsDetected) {
  Mesh m = square_mesh(5);
  std::swap(m.triangles[7][1], m.triangles[7][2]);
  const ConformityReport r = check_conformity(m.nodes, m.triangles, square_sides());
  EXPECT_EQ(r.inverted_triangles, 1u) << summary(r);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.missing_segments, 0u);
  EXPECT_EQ(r.crossing_triangles, 0u);
}

TEST(MeshConformity, DegenerateTriangleCountsAsInverted) {
  Mesh m = square_mesh(3);
  m.nodes.push_back({0.25, 0});  // on the bottom side
  m.triangles.push_back({0, 9, 1});
  const ConformityReport r = check_conformity(m.nodes, m.triangles, square_sides());
  EXPECT_EQ(r.inverted_triangles, 1u) << summary(r);
}

TEST(MeshConformity, MissingConstraintEdgeIsDetected) {
  // The square cut by one diagonal; the constraint is the other diagonal.
  const std::vector<Vec2> nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Triangle> triangles = {{0, 1, 2}, {0, 2, 3}};
  auto segments = square_sides();
  segments.push_back({{1, 0}, {0, 1}});
  const ConformityReport r = check_conformity(nodes, triangles, segments);
  EXPECT_EQ(r.missing_segments, 1u) << summary(r);
  EXPECT_EQ(r.crossing_triangles, 2u) << summary(r);
  EXPECT_EQ(r.inverted_triangles, 0u);
}

TEST(MeshConformity, SegmentEndingBetweenNodesIsMissingButCrossesNothing) {
  const Mesh m = square_mesh(3);  // nodes at 0, 0.5, 1
  const ConformityReport r = check_conformity(m.nodes, m.triangles, {{{0, 0}, {0.75, 0}}});
  EXPECT_EQ(r.missing_segments, 1u) << summary(r);
  EXPECT_EQ(r.crossing_triangles, 0u) << summary(r);
}

TEST(MeshConformity, HangingNodeIsDetected) {
  // The bottom side is an interface: above it one triangle with the long edge 0-1, below it two
  // triangles meeting at node 4 in its middle. The segment's chain 0-4-1 exists, but edge 0-1 is a
  // T-junction: a mesh edge with a triangle on one side only, on no input segment.
  const std::vector<Vec2> nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0}, {0.5, -1}};
  const std::vector<Triangle> triangles = {{0, 1, 2}, {0, 2, 3}, {0, 5, 4}, {4, 5, 1}};
  const std::vector<InputSegment> segments = {{{0, 0}, {1, 0}}, {{1, 0}, {1, 1}}, {{1, 1}, {0, 1}}, {{0, 1}, {0, 0}},
                                              {{0, 0}, {0.5, -1}}, {{0.5, -1}, {1, 0}}};
  const ConformityReport r = check_conformity(nodes, triangles, segments);
  EXPECT_EQ(r.open_edges, 1u) << summary(r);
  EXPECT_EQ(r.missing_segments, 0u) << summary(r);
  EXPECT_FALSE(r.ok());
}

TEST(MeshConformity, MissingTriangleLeavesOpenEdges) {
  Mesh m = square_mesh(5);
  m.triangles.erase(m.triangles.begin() + 10);  // an interior triangle
  const ConformityReport r = check_conformity(m.nodes, m.triangles, square_sides());
  EXPECT_EQ(r.open_edges, 3u) << summary(r);
  EXPECT_NEAR(r.mesh_area, 1.0 - 1.0 / 32, 1e-12);
}

TEST(MeshConformity, OverlappingTriangleIsDetected) {
  Mesh m = square_mesh(4);
  m.triangles.push_back(m.triangles[4]);  // the same triangle twice
  const ConformityReport r = check_conformity(m.nodes, m.triangles, square_sides());
  EXPECT_EQ(r.overlapping_edges, 3u) << summary(r);
  EXPECT_FALSE(r.ok());
}

TEST(MeshConformity, CrossingTriangleIsDetected) {
  const Mesh m = square_mesh(9);
  // A slit cutting across cells off the grid lines.
  const ConformityReport r = check_conformity(m.nodes, m.triangles, {{{0.05, 0.3}, {0.95, 0.4}}});
  EXPECT_GE(r.crossing_triangles, 14u) << summary(r);  // about two per column of cells
  EXPECT_LE(r.crossing_triangles, 24u);
  EXPECT_EQ(r.missing_segments, 1u);
  // A slit that ends inside a triangle meets its interior too.
  const ConformityReport s = check_conformity(m.nodes, m.triangles, {{{0.5, 0.5}, {0.55, 0.53}}});
  EXPECT_EQ(s.crossing_triangles, 1u) << summary(s);
  EXPECT_EQ(s.missing_segments, 1u);
}

TEST(MeshConformity, DuplicateNodeIsDetected) {
  Mesh m = square_mesh(4);
  m.nodes.push_back(m.nodes[5]);
  ASSERT_EQ(m.triangles[8][0], 5);
  m.triangles[8][0] = 16;  // the copy of node 5
  const ConformityReport r = check_conformity(m.nodes, m.triangles, square_sides());
  EXPECT_EQ(r.duplicate_nodes, 1u) << summary(r);
  EXPECT_FALSE(r.ok());
}

TEST(MeshConformity, HoleMeshAgainstItsBoundaryFile) {
  // A 4x4-cell square with the middle 2x2 cells removed, checked against a boundary file's loops.
  const Mesh full = square_mesh(5);
  Mesh m;
  m.nodes = full.nodes;
  for (const Triangle& t : full.triangles) {
    const Vec2 c = (full.nodes[std::size_t(t[0])] + full.nodes[std::size_t(t[1])] + full.nodes[std::size_t(t[2])]) / 3.0;
    if (!(c.x > 0.25 && c.x < 0.75 && c.y > 0.25 && c.y < 0.75)) m.triangles.push_back(t);
  }
  BoundaryFile b;
  BoundaryLoop outer, hole;
  outer.outer = true;
  outer.points = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  hole.points = {{0.25, 0.25}, {0.75, 0.25}, {0.75, 0.75}, {0.25, 0.75}};
  b.loops = {outer, hole};
  const ConformityReport r = check_conformity(m.nodes, m.triangles, segments_of(b));
  EXPECT_TRUE(r.ok()) << summary(r);
  EXPECT_NEAR(r.mesh_area, 0.75, 1e-12);
}

double check_seconds(int n, ConformityReport& r, double& cpu_s) {
  const Mesh m = square_mesh(n);
  std::vector<InputSegment> segments;
  const double step = 1.0 / (n - 1);
  // Boundary segments one mesh edge long, plus 100 interior slits along grid lines.
  for (int i = 0; i + 1 < n; ++i) {
    const double a = i * step, b = (i + 1) * step;
    segments.push_back({{a, 0}, {b, 0}});
    segments.push_back({{1, a}, {1, b}});
    segments.push_back({{b, 1}, {a, 1}});
    segments.push_back({{0, b}, {0, a}});
  }
  for (int k = 1; k <= 100; ++k) {
    const double x = double((k * (n - 1)) / 101) * step;
    segments.push_back({{x, double((n - 1) / 10) * step}, {x, double((9 * (n - 1)) / 10) * step}});
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  r = check_conformity(m.nodes, m.triangles, segments);
  cpu_s = double(std::clock() - c0) / CLOCKS_PER_SEC;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(MeshConformity, QuarterMillionTriangles) {
  ConformityReport r;
  double cpu_s = 0;
  check_seconds(355, r, cpu_s);  // 250 000 triangles
  EXPECT_TRUE(r.ok()) << summary(r);
  EXPECT_NEAR(r.mesh_area, 1.0, 1e-9);
}

// build-*/bin/mesh_conformity_test --gtest_also_run_disabled_tests --gtest_filter='*Million*'
TEST(MeshConformity, DISABLED_MillionTrianglesTiming) {
  ConformityReport r;
  double cpu_s = 0;
  const double s = check_seconds(708, r, cpu_s);
  std::printf("check_conformity: %zu triangles, %zu nodes: %.2f s (cpu %.2f s)\n", r.triangles, r.nodes, s, cpu_s);
  EXPECT_TRUE(r.ok()) << summary(r);
}

}  // namespace
}  // namespace offsetmesh::test
