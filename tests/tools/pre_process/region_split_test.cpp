// pre_process on geometry files built in code: loops, nesting, orientation, shared interfaces,
// slits, free vertices, hole seeds, concavities, region naming, and every invalid-geometry error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "formats/boundary_file.hpp"
#include "libcommon/error.hpp"
#include "tests/support/test_paths.hpp"
#include "formats/region_index_file.hpp"
#include "tools/pre_process/region_split.hpp"

namespace offsetmesh {
namespace {

using pre_process::split_regions;

// Builds geometry files: closed loops and open chains of straight segments.
struct GeometryBuilder {
  GeometryFile g;
  GeometryBuilder(const std::string& source = "test.json") {
    g.source = source;
    g.h0 = 1;
    g.groups = {{1, "wall"}};
  }
  int point(Vec2 p) {
    g.points.push_back(p);
    g.spacing.push_back(g.h0);
    return static_cast<int>(g.points.size()) - 1;
  }
  int entity(const std::string& name) {
    g.entities.push_back("'" + name + "'");
    return static_cast<int>(g.entities.size()) - 1;
  }
  // Points are reused when an identical point exists (as data_input shares vertices).
  int shared_point(Vec2 p) {
    for (int i = 0; i < static_cast<int>(g.points.size()); ++i)
      if (g.points[i] == p) return i;
    return point(p);
  }
  void chain(const std::vector<Vec2>& pts, const std::string& name, bool closed, int group = 1) {
    const int e = entity(name);
    std::vector<int> ids;
    for (Vec2 p : pts) ids.push_back(shared_point(p));
    const int n = static_cast<int>(ids.size());
    for (int i = 0; i + 1 < n + (closed ? 1 : 0); ++i) g.segments.push_back({ids[i], ids[(i + 1) % n], group, e});
  }
  void loop(const std::vector<Vec2>& pts, const std::string& name, int group = 1) { chain(pts, name, true, group); }
  // A closed loop of new points (no search for shared ones: for large loops).
  void fresh_loop(const std::vector<Vec2>& pts, const std::string& name, int group = 1) {
    const int e = entity(name);
    const int first = static_cast<int>(g.points.size()), n = static_cast<int>(pts.size());
    for (Vec2 p : pts) point(p);
    for (int i = 0; i < n; ++i) g.segments.push_back({first + i, first + (i + 1) % n, group, e});
  }
  void square(double x0, double y0, double size, const std::string& name, int group = 1) {
    loop({{x0, y0}, {x0 + size, y0}, {x0 + size, y0 + size}, {x0, y0 + size}}, name, group);
  }
};

double loop_signed_area(const BoundaryLoop& loop) { return signed_area(loop.points); }

// Every segment (as an unordered pair of point ids) with the number of loop segments using it.
std::map<std::pair<long, long>, int> loop_segment_uses(const std::vector<BoundaryFile>& regions) {
  std::map<std::pair<long, long>, int> uses;
  for (const BoundaryFile& r : regions)
    for (const BoundaryLoop& l : r.loops)
      for (std::size_t i = 0; i < l.point_ids.size(); ++i) {
        long a = l.point_ids[i], b = l.point_ids[(i + 1) % l.point_ids.size()];
        ++uses[{std::min(a, b), std::max(a, b)}];
      }
  return uses;
}

// Orientation and consistency invariants every region must satisfy.
void expect_well_formed(const std::vector<BoundaryFile>& regions) {
  for (const BoundaryFile& r : regions) {
    ASSERT_FALSE(r.loops.empty());
    EXPECT_TRUE(r.loops[0].outer);
    EXPECT_LT(loop_signed_area(r.loops[0]), 0) << "outer loop of region " << r.region_id << " must be clockwise";
    double area = -loop_signed_area(r.loops[0]);
    for (std::size_t k = 1; k < r.loops.size(); ++k) {
      EXPECT_FALSE(r.loops[k].outer);
      EXPECT_GT(loop_signed_area(r.loops[k]), 0) << "hole loop of region " << r.region_id << " must be counter-clockwise";
      area -= loop_signed_area(r.loops[k]);
    }
    EXPECT_NEAR(r.area, area, 1e-12 * std::fabs(area));
    for (const BoundaryLoop& l : r.loops) {
      EXPECT_EQ(l.points.size(), l.point_ids.size());
      EXPECT_EQ(l.points.size(), l.spacing.size());
      EXPECT_EQ(l.points.size(), l.groups.size());
    }
  }
}

TEST(PreProcessRegions, SquareWithTwoHoles) {
  GeometryBuilder b;
  b.square(0, 0, 10, "outer");
  b.square(2, 2, 2, "hole A", 2);
  b.square(6, 6, 2, "hole B", 3);
  b.g.holes = {{3, 3}, {7, 7}};
  const auto split = split_regions(b.g, "two_holes.json");
  ASSERT_EQ(split.regions.size(), 1u);
  expect_well_formed(split.regions);
  const BoundaryFile& r = split.regions[0];
  EXPECT_EQ(r.loops.size(), 3u);
  EXPECT_DOUBLE_EQ(r.area, 92.0);
  EXPECT_DOUBLE_EQ(split.index.domain_area, 92.0);
  // Hole loops keep their boundary groups; the region's group list names them.
  std::set<int> hole_groups;
  for (std::size_t k = 1; k < r.loops.size(); ++k) hole_groups.insert(r.loops[k].groups[0]);
  EXPECT_EQ(hole_groups, (std::set<int>{2, 3}));
  // Without hole seeds, the hole faces are regions of their own.
  b.g.holes.clear();
  const auto all = split_regions(b.g, "two_holes.json");
  ASSERT_EQ(all.regions.size(), 3u);
  EXPECT_DOUBLE_EQ(all.regions[0].area, 92.0);  // ranked by decreasing area
  EXPECT_DOUBLE_EQ(all.index.domain_area, 100.0);
}

TEST(PreProcessRegions, NestedSquaresShareInterfaceNodes) {
  GeometryBuilder b;
  b.square(0, 0, 10, "outer");
  b.square(2, 2, 6, "middle", 0);
  b.square(4, 4, 2, "inner", 0);
  b.g.regions = {{"core", "tumour", Vec2{5, 5}, std::nullopt, 0.1}, {"shell", "muscle", std::nullopt, 0, std::nullopt}};
  b.g.default_material = "fat";
  const auto split = split_regions(b.g, "nested.json");
  ASSERT_EQ(split.regions.size(), 3u);
  expect_well_formed(split.regions);
  EXPECT_DOUBLE_EQ(split.regions[0].area, 64.0);
  EXPECT_DOUBLE_EQ(split.regions[1].area, 32.0);
  EXPECT_DOUBLE_EQ(split.regions[2].area, 4.0);
  EXPECT_EQ(split.regions[0].region_name, "shell");
  EXPECT_EQ(split.regions[0].material.name, "muscle");
  // The middle ring is named by nobody: it takes the material of the enclosing named face.
  EXPECT_EQ(split.regions[1].material.name, "muscle");
  EXPECT_EQ(split.regions[1].region_name, "muscle-2");
  EXPECT_EQ(split.regions[2].region_name, "core");
  ASSERT_TRUE(split.regions[2].max_size.has_value());
  EXPECT_DOUBLE_EQ(*split.regions[2].max_size, 0.1);
  // Interfaces: the middle square is region 1's hole and region 2's outer loop, same ids and
  // coordinates, opposite directions.
  const BoundaryLoop& hole = split.regions[0].loops.at(1);
  const BoundaryLoop& outer = split.regions[1].loops.at(0);
  ASSERT_EQ(hole.point_ids.size(), outer.point_ids.size());
  std::map<long, Vec2> by_id;
  for (std::size_t i = 0; i < hole.point_ids.size(); ++i) by_id[hole.point_ids[i]] = hole.points[i];
  for (std::size_t i = 0; i < outer.point_ids.size(); ++i) {
    ASSERT_TRUE(by_id.count(outer.point_ids[i]));
    EXPECT_EQ(by_id[outer.point_ids[i]], outer.points[i]);
  }
  for (const auto& [segment, n] : loop_segment_uses(split.regions)) {
    const bool outer_box = b.g.points[segment.first].x == 0 || b.g.points[segment.first].x == 10 ||
                           b.g.points[segment.first].y == 0 || b.g.points[segment.first].y == 10;
    EXPECT_EQ(n, outer_box ? 1 : 2);
  }
  EXPECT_EQ(loop_segment_uses(split.regions).size(), 12u);
  EXPECT_EQ(split.regions[1].loops.at(0).groups[0], 0);  // pure interface
}

TEST(PreProcessRegions, PolyGraphWithSharedEdgeSlitAndFreeVertex) {
  GeometryBuilder b("graph.poly");
  // Square 0..4 with a dividing segment x = 2 whose lower end lies on the bottom edge's interior
  // (Triangle splits the edge there), a dangling slit in the left half, a free vertex in the right.
  b.chain({{0, 0}, {4, 0}, {4, 4}, {2, 4}, {0, 4}}, "boundary", true);
  b.chain({{2, 0}, {2, 4}}, "divider", false, 0);
  b.chain({{0.5, 1}, {1, 2}, {1.5, 1}}, "slit", false, 5);
  b.g.fixed_points = {b.point({3, 3}), b.point({7, 7})};  // the second is outside: dropped
  b.g.regions = {{"left", "a", Vec2{1, 3}, std::nullopt, std::nullopt}, {"right", "b", Vec2{3, 1}, std::nullopt, 0.5}};
  const auto split = split_regions(b.g, "graph.poly");
  ASSERT_EQ(split.regions.size(), 2u);
  expect_well_formed(split.regions);
  EXPECT_DOUBLE_EQ(split.regions[0].area, 8.0);
  EXPECT_DOUBLE_EQ(split.regions[1].area, 8.0);
  EXPECT_DOUBLE_EQ(split.index.domain_area, 16.0);
  const BoundaryFile& left = split.regions[0].region_name == "left" ? split.regions[0] : split.regions[1];
  const BoundaryFile& right = split.regions[0].region_name == "left" ? split.regions[1] : split.regions[0];
  EXPECT_EQ(left.material.name, "a");
  EXPECT_EQ(right.material.name, "b");
  ASSERT_EQ(left.slits.size(), 1u);
  EXPECT_EQ(left.slits[0].points.size(), 3u);
  EXPECT_EQ(left.slits[0].groups, (std::vector<int>{5, 5}));
  EXPECT_TRUE(right.slits.empty());
  ASSERT_EQ(right.fixed_nodes.size(), 1u);
  EXPECT_EQ(right.fixed_nodes[0], Vec2(3, 3));
  EXPECT_TRUE(left.fixed_nodes.empty());
  // Each region's outer loop has 4 corners + (2,0) + (2,4) where applicable: the split bottom edge.
  EXPECT_EQ(left.loops[0].points.size(), 4u);
  EXPECT_EQ(right.loops[0].points.size(), 4u);
  int shared = 0;
  for (const auto& [segment, n] : loop_segment_uses(split.regions)) shared += n == 2;
  EXPECT_EQ(shared, 1) << "the divider is the only interface";
}

TEST(PreProcessRegions, HoleSeedRemovesFaceButNotIslandInsideIt) {
  GeometryBuilder b("island.poly");
  b.square(0, 0, 10, "outer");
  b.square(2, 2, 6, "lake");
  b.square(4, 4, 2, "island");
  b.g.holes = {{3, 5}};  // in the lake ring
  const auto split = split_regions(b.g, "island.poly");
  ASSERT_EQ(split.regions.size(), 2u);
  expect_well_formed(split.regions);
  EXPECT_DOUBLE_EQ(split.regions[0].area, 64.0);
  EXPECT_DOUBLE_EQ(split.regions[1].area, 4.0);
  EXPECT_DOUBLE_EQ(split.index.domain_area, 68.0);
}

TEST(PreProcessRegions, ConcavityAndConvexHull) {
  GeometryBuilder b("u.poly");
  // A U shape: the notch is a concavity, not part of the domain.
  b.loop({{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}, "U");
  auto split = split_regions(b.g, "u.poly");
  ASSERT_EQ(split.regions.size(), 1u);
  expect_well_formed(split.regions);
  EXPECT_DOUBLE_EQ(split.regions[0].area, 7.0);
  EXPECT_EQ(split.regions[0].loops[0].points.size(), 8u);
  // With the convex hull the notch closes into a second region bounded by a hull segment.
  b.g.convex_hull = true;
  split = split_regions(b.g, "u.poly");
  ASSERT_EQ(split.regions.size(), 2u);
  expect_well_formed(split.regions);
  EXPECT_DOUBLE_EQ(split.index.domain_area, 9.0);
  EXPECT_DOUBLE_EQ(split.regions[1].area, 2.0);
  bool hull_group = false;
  for (const BoundaryGroup& g : split.index.groups) hull_group = hull_group || g.name == "convex_hull";
  EXPECT_TRUE(hull_group);
}

TEST(PreProcessRegions, RegionByLoopEntityOnSharedEdges) {
  GeometryBuilder b;
  // Two rectangles sharing an edge; the right one is named by its loop entity, whose own segments
  // do not include the shared edge (it belongs to the left loop).
  b.loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, "left");
  b.chain({{1, 0}, {3, 0}, {3, 1}, {1, 1}}, "right", false);
  b.g.regions = {{"R", "steel", std::nullopt, 1, std::nullopt}};
  const auto split = split_regions(b.g, "two.json");
  ASSERT_EQ(split.regions.size(), 2u);
  EXPECT_EQ(split.regions[0].region_name, "R");
  EXPECT_EQ(split.regions[0].material.name, "steel");
  EXPECT_DOUBLE_EQ(split.regions[0].area, 2.0);
  EXPECT_EQ(split.regions[1].material.name, "default");
}

TEST(PreProcessRegions, TouchingHoleAndDanglingBridge) {
  GeometryBuilder b("touch.poly");
  // A hole touching the outer loop at a vertex, and a bridge segment from the outer loop to a
  // second hole: both are legal in a .poly; the face gets one outer loop and two holes.
  b.loop({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, "outer");
  b.loop({{10, 5}, {8, 4}, {8, 6}}, "touching");
  b.loop({{2, 2}, {4, 2}, {4, 4}, {2, 4}}, "second");
  b.chain({{0, 0}, {2, 2}}, "bridge", false);
  b.g.holes = {{8.5, 5}, {3, 3}};
  const auto split = split_regions(b.g, "touch.poly");
  ASSERT_EQ(split.regions.size(), 1u);
  expect_well_formed(split.regions);
  EXPECT_EQ(split.regions[0].loops.size(), 3u);
  EXPECT_EQ(split.regions[0].slits.size(), 1u);
  EXPECT_DOUBLE_EQ(split.regions[0].area, 100.0 - 2.0 - 4.0);
}

TEST(PreProcessRegions, SourcesAndMaterialIdsFromSystem) {
  GeometryBuilder b;
  b.square(0, 0, 10, "outer");
  b.square(4, 4, 2, "inner", 0);
  b.g.regions = {{"core", "tumour", Vec2{5, 5}, std::nullopt, std::nullopt}};
  SystemFile system;
  system.materials = {{7, "default"}, {3, "tumour"}};
  Source s;
  s.type = SourceType::disc;
  s.center = {5, 5.5};
  s.radius = 0.2;
  s.name = "antenna";
  system.sources.push_back(s);
  s.type = SourceType::point;
  s.center = {1, 1};
  s.name = "probe";
  system.sources.push_back(s);
  s.center = {20, 1};
  s.name = "outside";
  system.sources.push_back(s);
  const auto split = split_regions(b.g, "src.json", &system);
  ASSERT_EQ(split.regions.size(), 2u);
  EXPECT_EQ(split.regions[0].material.id, 7);
  EXPECT_EQ(split.regions[1].material.id, 3);
  ASSERT_EQ(split.index.sources.size(), 3u);
  EXPECT_EQ(split.index.sources[0].region, 2);
  EXPECT_EQ(split.index.sources[1].region, 1);
  EXPECT_EQ(split.index.sources[2].region, 0);
}

// The geometry's material table numbers the materials, with or without a system file; a system
// file that numbers them otherwise is refused naming both files and the material.
TEST(PreProcessRegions, MaterialIdsFromGeometryTableAndSystemMustAgree) {
  GeometryBuilder b;
  b.square(0, 0, 10, "outer");
  b.square(4, 4, 2, "inner", 0);
  b.g.regions = {{"core", "tumour", Vec2{5, 5}, std::nullopt, std::nullopt}};
  b.g.materials = {{7, "default"}, {3, "tumour"}};
  const auto alone = split_regions(b.g, "g.json");
  ASSERT_EQ(alone.regions.size(), 2u);
  EXPECT_EQ(alone.regions[0].material.id, 7);
  EXPECT_EQ(alone.regions[1].material.id, 3);
  EXPECT_EQ(alone.index.regions[1].material_id, 3);
  SystemFile system;
  system.materials = {{7, "default"}, {3, "tumour"}};
  const auto with = split_regions(b.g, "g.json", &system, "s.json");
  EXPECT_EQ(with.regions[1].material.id, 3);
  system.materials = {{3, "default"}, {7, "tumour"}};
  try {
    split_regions(b.g, "g.json", &system, "s.json");
    ADD_FAILURE() << "a system numbering the materials otherwise must be refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("g.json and s.json disagree on material"), std::string::npos) << m;
  }
  system.materials = {{7, "default"}, {3, "tumour"}};
  system.groups = {{1, "rim"}};
  b.g.groups = {{1, "outer"}};
  EXPECT_THROW(split_regions(b.g, "g.json", &system, "s.json"), InputError);
}

TEST(PreProcessRegions, WritesBoundaryFilesAndIndex) {
  GeometryBuilder b;
  b.square(0, 0, 10, "outer");
  b.square(4, 4, 2, "inner", 0);
  const auto split = split_regions(b.g, "w.json");
  const std::string dir = test::scratch_dir("PreProcessRegions.Writes");
  // A stale file from a larger earlier split must not survive.
  pre_process::write_region_split(split, dir);
  std::filesystem::copy_file(dir + "/region-1.boundary.json", dir + "/region-3.boundary.json");
  pre_process::write_region_split(split, dir);
  EXPECT_FALSE(std::filesystem::exists(dir + "/region-3.boundary.json"));
  const RegionIndex index = read_region_index_file(dir + "/index.json");
  ASSERT_EQ(index.regions.size(), 2u);
  EXPECT_EQ(index.regions[1].boundary, "region-2.boundary.json");
  EXPECT_EQ(index.regions[1].mesh, "region-2.mesh.json");
  EXPECT_DOUBLE_EQ(index.domain_area, 100.0);
  for (const auto& entry : index.regions) {
    const BoundaryFile bf = read_boundary_file(dir + "/" + entry.boundary);
    EXPECT_EQ(bf.region_id, entry.id);
    EXPECT_DOUBLE_EQ(bf.area, entry.area);
    EXPECT_EQ(bf.loops.size(), entry.id == 1 ? 2u : 1u);
  }
}

// The error names the entity and the coordinates.
void expect_error(const GeometryFile& g, const std::vector<std::string>& fragments) {
  try {
    split_regions(g, "bad.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const std::string& f : fragments) EXPECT_NE(message.find(f), std::string::npos) << message << "\nlacks: " << f;
  }
}

TEST(PreProcessErrors, OpenLoop) {
  GeometryBuilder b;
  b.chain({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, "fence", false);
  expect_error(b.g, {"bad.json", "open loop", "'fence'", "(0, 0)"});
}

TEST(PreProcessErrors, SelfIntersectingLoop) {
  GeometryBuilder b;
  b.loop({{0, 0}, {2, 2}, {2, 0}, {0, 2}}, "bow tie");
  expect_error(b.g, {"self-intersecting loop", "'bow tie'", "(1, 1)"});
}

TEST(PreProcessErrors, LoopThroughSamePointTwice) {
  GeometryBuilder b;
  b.loop({{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}}, "figure eight");
  expect_error(b.g, {"self-intersecting loop", "'figure eight'", "(1, 1)"});
}

TEST(PreProcessErrors, CrossingLoops) {
  GeometryBuilder b;
  b.square(0, 0, 2, "first");
  b.square(1, 1, 2, "second");
  expect_error(b.g, {"crossing loops", "'first'", "'second'", "(2, 1)"});
}

TEST(PreProcessErrors, TJunctionInNativeProblem) {
  GeometryBuilder b;
  b.square(0, 0, 2, "box");
  b.chain({{1, 0}, {1, 2}}, "wall", false);
  b.g.segments.push_back({b.shared_point({1, 2}), b.shared_point({1, 3}), 1, 1});
  expect_error(b.g, {"'wall'", "'box'", "(1, 0)", "interior"});
}

TEST(PreProcessErrors, ZeroLengthSegment) {
  GeometryBuilder b;
  b.square(0, 0, 2, "box");
  b.g.segments.push_back({2, 2, 1, 0});
  expect_error(b.g, {"zero-length segment", "'box'", "(2, 2)"});
}

TEST(PreProcessErrors, DuplicatePoint) {
  GeometryBuilder b;
  b.square(0, 0, 2, "box");
  // A second point at (2, 0) joined to the first: a repeated vertex in the loop.
  const int dup = b.point({2, 0});
  b.g.segments[1].a = dup;
  b.g.segments.push_back({1, dup, 1, 0});
  expect_error(b.g, {"duplicate point", "'box'", "(2, 0)"});
}

TEST(PreProcessErrors, DuplicateSegment) {
  GeometryBuilder b;
  b.square(0, 0, 2, "box");
  b.g.segments.push_back({1, 0, 1, 0});
  expect_error(b.g, {"duplicate segment", "'box'", "(0, 0)"});
}

TEST(PreProcessErrors, NothingEnclosed) {
  GeometryBuilder b;
  b.square(0, 0, 2, "box");
  b.g.holes = {{1, 1}};
  expect_error(b.g, {"enclose no region"});
}

}  // namespace
}  // namespace offsetmesh

namespace offsetmesh {
namespace {

// A large geometry (a 200k-segment circle with 40 000 small square holes): the grid-based checks
// and the ray-cast nesting keep this well under a second; a pairwise scan would take minutes.
TEST(PreProcessScaling, ManyHolesAndSegments) {
  GeometryBuilder b("big.poly");
  const int n = 200000;
  const double radius = 1000;
  std::vector<Vec2> circle;
  for (int i = 0; i < n; ++i) circle.push_back({radius * std::cos(2 * M_PI * i / n), radius * std::sin(2 * M_PI * i / n)});
  b.fresh_loop(circle, "circle");
  double holes_area = 0;
  for (int i = -100; i < 100; ++i)
    for (int j = -100; j < 100; ++j) {
      const double x = 6.0 * i, y = 6.0 * j;
      if (x * x + y * y > 0.8 * radius * radius) continue;
      b.fresh_loop({{x, y}, {x + 1, y}, {x + 1, y + 1}, {x, y + 1}}, "hole", 2);
      b.g.holes.push_back({x + 0.5, y + 0.5});
      holes_area += 1;
    }
  const auto split = split_regions(b.g, "big.poly");
  ASSERT_EQ(split.regions.size(), 1u);
  EXPECT_EQ(split.regions[0].loops.size(), 1 + b.g.holes.size());
  const double circle_area = -signed_area(split.regions[0].loops[0].points);
  EXPECT_NEAR(split.regions[0].area, circle_area - holes_area, 1e-9 * circle_area);
}

}  // namespace
}  // namespace offsetmesh
