// Triangle export (post_process): mesh.node/.ele/.poly parsed back keep the nodes, the triangles,
// the materials (regional attribute) and the boundary groups (segment markers).
#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/test_paths.hpp"
#include "tools/post_process/triangle_export.hpp"

namespace offsetmesh::post_process::test {
namespace {

using offsetmesh::test::scratch_dir;

TEST(TriangleExport, ReadBackKeepsNodesTrianglesMaterialsAndGroups) {
  Grid grid;  // a unit square split in two materials, boundary groups 1 (bottom) and 2 (others)
  grid.nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  grid.triangles = {{0, 1, 2}, {0, 2, 3}};
  grid.triangle_material = {1, 2};
  grid.boundary_edges = {{0, 1, 1}, {1, 2, 2}, {2, 3, 2}, {3, 0, 2}, {0, 2, 3}};
  const std::string base = scratch_dir("triangle_export") + "/mesh";
  write_triangle_files(base, grid);

  std::ifstream node(base + ".node");
  int n, dim, attributes, markers;
  node >> n >> dim >> attributes >> markers;
  ASSERT_EQ(n, 4);
  EXPECT_EQ(dim, 2);
  EXPECT_EQ(markers, 1);
  for (int i = 0; i < n; ++i) {
    int id, marker;
    double x, y;
    node >> id >> x >> y >> marker;
    EXPECT_EQ(id, i + 1);
    EXPECT_EQ(x, grid.nodes[i].x);
    EXPECT_EQ(y, grid.nodes[i].y);
    EXPECT_NE(marker, 0);  // every node of this mesh is on the boundary
  }
  std::ifstream ele(base + ".ele");
  int t, per, attrs;
  ele >> t >> per >> attrs;
  ASSERT_EQ(t, 2);
  EXPECT_EQ(per, 3);
  EXPECT_EQ(attrs, 1);
  for (int i = 0; i < t; ++i) {
    int id, a, b, c, material;
    ele >> id >> a >> b >> c >> material;
    EXPECT_EQ((Triangle{a - 1, b - 1, c - 1}), grid.triangles[i]);
    EXPECT_EQ(material, grid.triangle_material[i]);
  }
  std::ifstream poly(base + ".poly");
  int pn, pdim, pattrs, pmarkers, segments, smarkers;
  poly >> pn >> pdim >> pattrs >> pmarkers >> segments >> smarkers;
  EXPECT_EQ(pn, 0);  // vertices in mesh.node
  ASSERT_EQ(segments, 5);
  EXPECT_EQ(smarkers, 1);
  for (int i = 0; i < segments; ++i) {
    int id, a, b, group;
    poly >> id >> a >> b >> group;
    EXPECT_EQ(a - 1, grid.boundary_edges[i].a);
    EXPECT_EQ(b - 1, grid.boundary_edges[i].b);
    EXPECT_EQ(group, grid.boundary_edges[i].group);
  }
  int holes = -1;
  poly >> holes;
  EXPECT_EQ(holes, 0);
}

}  // namespace
}  // namespace offsetmesh::post_process::test
