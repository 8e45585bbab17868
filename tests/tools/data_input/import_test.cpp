// Imports: Triangle .poly (vertices with attributes and markers, 0- and 1-based, comments, holes,
// regional attributes and area constraints, free vertices, the .node file) and contours JSON
// (orientation detected, y flipped, repeated closing vertex).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "libcommon/atomic_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/data_input/test_helpers.hpp"
#include "tools/data_input/contours_import.hpp"
#include "tools/data_input/poly_import.hpp"

namespace offsetmesh::data_input::test {
namespace {

// A square with a square hole (markers 5 and 7), two regions, a free vertex; 0-based, comments.
const char* square_with_hole_poly = R"(# square with a hole
9 2 1 1   # 9 vertices, 2D, one attribute, markers
0 0 0 0.5 1
1 10 0 0.5 1
2 10 10 0.5 1
3 0 10 0.5 1
4 4 4 0 2
5 6 4 0 2
6 6 6 0 2
7 4 6 0 2
8 2 8 0 0     # a free vertex
8 1
0 0 1 5
1 1 2 5
2 2 3 5
3 3 0 5

4 4 5 7
5 5 6 7
6 6 7 7
7 7 4 7
1
0 5 5   # the hole inside the inner square
2
0 1 1 3 0.5
1 8 8 -2
)";

TEST(PolyImport, VerticesSegmentsMarkersHolesRegionsAndFreeVertices) {
  const PolyImport imported = import_poly("square.poly", square_with_hole_poly);
  const BoundaryModel& m = imported.model;
  EXPECT_EQ(m.vertices.size(), 9u);
  EXPECT_EQ(m.pieces.size(), 8u);
  ASSERT_EQ(m.groups.size(), 2u);
  EXPECT_EQ(m.groups[0].name, "marker-5");
  EXPECT_EQ(m.groups[1].name, "marker-7");
  EXPECT_EQ(m.pieces[0].group, 1);
  EXPECT_EQ(m.pieces[5].group, 2);
  EXPECT_EQ(m.entities[5], "poly segment 5");
  ASSERT_EQ(m.holes.size(), 1u);
  EXPECT_EQ(m.holes[0], Vec2(5, 5));
  ASSERT_EQ(m.fixed_vertices.size(), 1u);
  EXPECT_EQ(m.vertices[m.fixed_vertices[0]], Vec2(2, 8));
  ASSERT_EQ(m.regions.size(), 2u);
  EXPECT_EQ(m.regions[0].material, "attr-3");
  EXPECT_EQ(*m.regions[0].seed, Vec2(1, 1));
  ASSERT_TRUE(m.regions[0].max_size.has_value());
  EXPECT_NEAR(*m.regions[0].max_size, std::sqrt(4 * 0.5 / std::sqrt(3.0)), 1e-15);
  // One value after the coordinates is both the attribute and the area bound (as Triangle); a
  // negative area is no bound.
  EXPECT_EQ(m.regions[1].material, "attr--2");
  EXPECT_FALSE(m.regions[1].max_size.has_value());
  // The system: "default" plus one material per attribute, no boundary conditions.
  ASSERT_EQ(imported.system.materials.size(), 3u);
  EXPECT_EQ(imported.system.materials[0].name, "default");
  EXPECT_TRUE(imported.system.boundary_conditions.empty());
  EXPECT_EQ(imported.system.physics_resolution, 0);

  // Discretised: the 10-long sides are split at h0 = 10/50 = 0.2; the fixed point is kept.
  const GeometryFile g = discretise(m);
  EXPECT_DOUBLE_EQ(g.h0, 0.2);
  EXPECT_EQ(g.fixed_points.size(), 1u);
  EXPECT_EQ(g.points[g.fixed_points[0]], Vec2(2, 8));
  int outer = 0;
  for (const auto& s : g.segments) outer += s.group == 1;
  EXPECT_EQ(outer, 200);
}

TEST(PolyImport, OneBasedWithoutMarkersAndVerticesInNodeFile) {
  const std::string dir = offsetmesh::test::scratch_dir("data_input_poly_node");
  // 1-based numbering, no segment markers: all segments are "marker-0".
  write_file_atomic(dir + "/tri.node", "3 2 0 0\n1 0 0\n2 4 0\n3 0 3\n");
  write_file_atomic(dir + "/tri.poly", "0 2 0 0\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n");
  const PolyImport imported = import_poly_file(dir + "/tri.poly");
  EXPECT_EQ(imported.model.vertices.size(), 3u);
  EXPECT_EQ(imported.model.pieces.size(), 3u);
  ASSERT_EQ(imported.model.groups.size(), 1u);
  EXPECT_EQ(imported.model.groups[0].name, "marker-0");
  EXPECT_EQ(imported.model.vertices[2], Vec2(0, 3));
  EXPECT_TRUE(imported.model.fixed_vertices.empty());
  // Without the .node file the message names it.
  write_file_atomic(dir + "/lonely.poly", "0 2 0 0\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n");
  expect_input_error([&] { import_poly_file(dir + "/lonely.poly"); }, {"lonely.poly", "lonely.node"});
}

TEST(PolyImport, OverlappingCollinearSegmentsAreMergedAsTriangleMergesThem) {
  // The square's bottom side 1-2 and segment 5 (3, 0)-(7, 0) on it: Triangle splits 1-2 at the
  // vertices 5 and 6 and keeps the overlap once. Without that the outer loop ran back over
  // itself along y = 0 (a 0.01 degree mesh).
  const PolyImport imported = import_poly(
      "overlap.poly", "6 2 0 0\n1 0 0\n2 10 0\n3 10 10\n4 0 10\n5 3 0\n6 7 0\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n");
  const BoundaryModel& m = imported.model;
  ASSERT_EQ(m.pieces.size(), 6u);  // 1-5, 5-6, 6-2, 2-3, 3-4, 4-1
  EXPECT_TRUE(m.fixed_vertices.empty());  // 5 and 6 are segment ends now
  double length = 0;
  for (const Piece& p : m.pieces) length += distance(m.vertices[p.start], m.vertices[p.end]);
  EXPECT_NEAR(length, 40.0, 1e-12);  // the perimeter: nothing doubled
  // Two segments overlapping in part, neither through the other's vertices at first: 1-2 over
  // (0,0)-(10,0) and 5 over (6,0)-(14,0) with (14,0) outside: each splits the other.
  const PolyImport partial = import_poly(
      "partial.poly",
      "6 2 0 0\n1 0 0\n2 10 0\n3 10 10\n4 0 10\n5 6 0\n6 14 0\n5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n");
  double partial_length = 0;
  for (const Piece& p : partial.model.pieces)
    partial_length += distance(partial.model.vertices[p.start], partial.model.vertices[p.end]);
  EXPECT_NEAR(partial_length, 40.0 + 4.0, 1e-12);  // the square and the dangling (10,0)-(14,0)
}

TEST(PolyImport, Errors) {
  expect_input_error([] { import_poly("bad.poly", "3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n3 0\n0 0 1\n1 1 7\n2 2 0\n"); },
                     {"bad.poly:7", "segment 1", "vertex 7 does not exist"});
  expect_input_error([] { import_poly("bad.poly", "3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n2 0\n0 0 1\n1 2 2\n"); },
                     {"bad.poly", "segment 1", "zero-length segment", "(0, 1)"});
  expect_input_error([] { import_poly("bad.poly", "3 2 0 0\n0 0 0\n1 x 0\n"); }, {"bad.poly:3", "x of vertex 1", "'x'"});
  expect_input_error([] { import_poly("bad.poly", "3 2 0 0\n0 0 0\n"); }, {"bad.poly", "end of file", "vertex 2 of 3"});
}

// Signed area of entity `e`'s loop, walking its segments in file order.
double entity_loop_area(const GeometryFile& g, int e) {
  std::vector<Vec2> polygon;
  for (const auto& s : entity_segments(g, e)) polygon.push_back(g.points[s.a]);
  return signed_area(polygon);
}

TEST(ContoursImport, OrientationIsDetectedAndNormalised) {
  // The same outer square and hole triangle, given once in each orientation, with and without a
  // repeated closing vertex; pixel coordinates, y down.
  const Json ccw_once_flipped = Json::parse(R"([[[0,0],[0,100],[100,100],[100,0],[0,0]], [[20,20],[60,20],[20,60]]])");
  const Json cw_once_flipped = Json::parse(R"([[[0,0],[100,0],[100,100],[0,100]], [[20,20],[20,60],[60,20],[20,20]]])");
  double areas[2][2];
  std::vector<Vec2> holes[2];
  int k = 0;
  for (const Json* doc : {&ccw_once_flipped, &cw_once_flipped}) {
    const ContoursImport imported = import_contours("c.json", *doc);
    EXPECT_EQ(imported.model.vertices.size(), 7u);
    EXPECT_EQ(imported.reversed[0], k == 1);
    const GeometryFile g = discretise(imported.model);
    areas[k][0] = entity_loop_area(g, 0);
    areas[k][1] = entity_loop_area(g, 1);
    holes[k] = g.holes;
    ASSERT_EQ(g.regions.size(), 1u);
    ASSERT_TRUE(g.regions[0].seed.has_value());
    // The domain seed is in the square, outside the hole triangle (y flipped: y in [-100, 0]).
    const Vec2 seed = *g.regions[0].seed;
    EXPECT_TRUE(point_in_polygon(seed, {{0, 0}, {100, 0}, {100, -100}, {0, -100}}));
    EXPECT_FALSE(point_in_polygon(seed, {{20, -20}, {60, -20}, {20, -60}}));
    ++k;
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(areas[i][0], 10000, 1e-9);  // outer counter-clockwise
    EXPECT_NEAR(areas[i][1], -800, 1e-9);   // hole clockwise
    ASSERT_EQ(holes[i].size(), 1u);
    EXPECT_TRUE(point_in_polygon(holes[i][0], {{20, -20}, {60, -20}, {20, -60}}));
  }
  // Groups: outer and one per hole.
  const ContoursImport imported = import_contours("c.json", ccw_once_flipped);
  ASSERT_EQ(imported.model.groups.size(), 2u);
  EXPECT_EQ(imported.model.groups[0].name, "outer");
  EXPECT_EQ(imported.model.groups[1].name, "hole-1");
}

TEST(ContoursImport, Errors) {
  expect_input_error([] { import_contours("c.json", Json::parse("[]")); }, {"c.json", "empty"});
  expect_input_error([] { import_contours("c.json", Json::parse("[[[0,0],[1,1],[0,0]]]")); },
                     {"c.json", "contour 0", "2 distinct vertices"});
  expect_input_error([] { import_contours("c.json", Json::parse("[[[0,0],[1,1],[2,2]]]")); }, {"c.json", "no area"});
  expect_input_error([] { import_contours("c.json", Json::parse("[[[0,0],[1,0],[1,1],[1,0],[0,1]]]")); },
                     {"c.json", "contour 0", "repeats vertex 1"});
}

}  // namespace
}  // namespace offsetmesh::data_input::test
