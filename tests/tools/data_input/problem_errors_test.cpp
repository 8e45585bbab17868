// Every invalid-problem error: exit-1 InputErrors whose message names the file, the entity and,
// for geometry, the coordinates. Plus the system file a valid problem produces.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/tools/data_input/test_helpers.hpp"

namespace offsetmesh::data_input::test {
namespace {

std::string problem(const std::string& entities, const std::string& rest = "") {
  return R"({"format": "offsetmesh-problem", "version": 1, "entities": [)" + entities + "]" + rest + "}";
}
void expect_problem_error(const std::string& text, const std::vector<std::string>& parts) {
  expect_input_error([&] { geometry_from_text(text); }, parts);
}

const std::string square = R"({"name": "sq", "type": "rectangle", "min": [0, 0], "max": [10, 10]})";

TEST(ProblemErrors, HeaderAndUnknownEntityType) {
  expect_problem_error(R"({"format": "offsetmesh-geometry", "version": 1, "entities": []})", {"test-problem.json", "offsetmesh-problem"});
  expect_problem_error(problem(R"({"name": "tri", "type": "triangle", "points": [[0,0],[1,0],[0,1]]})"),
                       {"test-problem.json", "entities[0]", "'tri'", "unknown type 'triangle'"});
  expect_problem_error(problem(R"({"type": "circle", "center": [0,0], "radius": 1})"), {"entities[0]", "name"});
  expect_problem_error(problem(""), {"no entities"});
}

TEST(ProblemErrors, LoopsThatDoNotChainGiveTheGapAndCoordinates) {
  const std::string entities = R"({"name": "a", "type": "polyline", "points": [[0,0],[10,0]]},
    {"name": "b", "type": "polyline", "points": [[10,0.5],[10,10],[0,10]]},
    {"name": "c", "type": "polyline", "points": [[0,10],[0,0]]})";
  expect_problem_error(problem(entities, R"(, "loops": [{"name": "L", "entities": ["a", "b", "c"]}])"),
                       {"test-problem.json", "loop 'L'", "polyline 'a'", "polyline 'b'", "0.5", "(10, 0)", "(10, 0.5)"});
  // Chains, but does not close.
  const std::string open = R"({"name": "a", "type": "polyline", "points": [[0,0],[10,0]]},
    {"name": "b", "type": "polyline", "points": [[10,0],[10,10],[0,10]]},
    {"name": "c", "type": "polyline", "points": [[0,10],[0,1]]})";
  expect_problem_error(problem(open, R"(, "loops": [{"name": "L", "entities": ["a", "b", "c"]}])"),
                       {"loop 'L' does not close", "gap 1", "(0, 1)", "(0, 0)"});
  // The third entity does not meet the second.
  const std::string broken = R"({"name": "a", "type": "polyline", "points": [[0,0],[10,0]]},
    {"name": "b", "type": "polyline", "points": [[10,0],[10,10]]},
    {"name": "c", "type": "polyline", "points": [[3,10],[0,0]]})";
  expect_problem_error(problem(broken, R"(, "loops": [{"name": "L", "entities": ["a", "b", "c"]}])"),
                       {"loop 'L'", "polyline 'c' does not chain to polyline 'b'", "gap 7", "(10, 10)", "(3, 10)"});
  // A loop of one open entity; a loop naming an unknown entity.
  expect_problem_error(problem(R"({"name": "a", "type": "arc", "center": [0,0], "radius": 1, "start_deg": 0, "end_deg": 90})",
                               R"(, "loops": [{"name": "L", "entities": ["a"]}])"),
                       {"loop 'L'", "arc 'a' is open"});
  expect_problem_error(problem(square, R"(, "loops": [{"name": "L", "entities": ["nope"]}])"), {"loop 'L'", "'nope' is not defined"});
}

TEST(ProblemErrors, DegenerateGeometry) {
  expect_problem_error(problem(R"({"name": "p", "type": "polyline", "points": [[0,0],[1,0],[1,0],[0,1]], "closed": true})"),
                       {"polyline 'p'", "zero-length segment", "(1, 0)"});
  expect_problem_error(problem(R"({"name": "p", "type": "polyline", "points": [[0,0],[2,0],[1,1],[2,0],[0,2]], "closed": true})"),
                       {"polyline 'p'", "duplicate point (2, 0)"});
  expect_problem_error(problem(R"({"name": "c", "type": "circle", "center": [0,0], "radius": 0})"), {"circle 'c'", "radius"});
  expect_problem_error(problem(R"({"name": "r", "type": "rectangle", "min": [0,0], "max": [0,5]})"), {"rectangle 'r'", "width"});
  expect_problem_error(problem(R"({"name": "a", "type": "arc", "points": [[0,0],[1,1],[2,2]]})"), {"arc 'a'", "collinear", "(1, 1)"});
  expect_problem_error(problem(R"({"name": "s", "type": "bspline", "degree": 4, "control_points": [[0,0],[1,1],[2,0],[3,1],[4,0]]})"),
                       {"bspline 's'", "degree 4"});
  expect_problem_error(problem(R"({"name": "s", "type": "bspline", "degree": 3, "control_points": [[0,0],[1,1],[2,0]]})"),
                       {"bspline 's'", "too few"});
}

TEST(ProblemErrors, IntegersBeyond32BitsAreRefusedNotTruncated) {
  // 2^32 + 20 would become 20, 2^32 + 5 steps 5, and 3e9 steps a negative count.
  expect_problem_error(R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 4294967316, "entities": [)" +
                           square + "]}",
                       {"boundary_resolution", "4294967316", "out of range", "2147483647"});
  const std::string transient = R"(, "time": {"mode": "transient", "dt": 0.1, "steps": )";
  expect_problem_error(problem(square, transient + "4294967301}"), {"steps", "4294967301", "out of range"});
  expect_problem_error(problem(square, transient + "3000000000}"), {"steps", "3000000000", "out of range"});
  expect_problem_error(problem(square, transient + "18446744073709551615}"), {"steps", "too large"});
  expect_problem_error(problem(square, R"(, "time": {"mode": "transient", "dt": 0.1, "steps": 3, "output_every": 4294967297})"),
                       {"output_every", "4294967297"});
  expect_problem_error(R"({"format": "offsetmesh-problem", "version": 4294967297, "entities": []})", {"version 4294967297"});
}

TEST(ProblemErrors, NamesOfMaterialsGroupsAndExpressions) {
  expect_problem_error(problem(square, R"(, "regions": [{"name": "plate", "material": "steel", "loop": "sq"}])"),
                       {"region 'plate'", "material 'steel' is not defined"});
  expect_problem_error(problem(square, R"(, "materials": {"steel": {}}, "regions": [{"material": "steel", "loop": "nope"}])"),
                       {"'nope' is not a loop"});
  expect_problem_error(problem(square, R"(, "boundary_conditions": [{"group": "rim", "type": "dirichlet", "T": 0}])"),
                       {"group 'rim'", "no such boundary group", "sq"});
  expect_problem_error(problem(square, R"(, "boundary_conditions": [{"group": "sq", "type": "dirichlet", "T": "sin(x"}])"),
                       {"boundary_conditions[0].T", "sin(x"});
  expect_problem_error(problem(square, R"(, "boundary_conditions": [{"group": "sq", "type": "dirichlet", "T": "z*2"}])"),
                       {"z*2", "variables: x, y, t"});
  expect_problem_error(problem(square, R"(, "boundary_conditions": [{"group": "sq", "type": "convective", "h": 1}])"),
                       {"unknown type 'convective'"});
  expect_problem_error(problem(square, R"(, "materials": {"m": {"k": [[1, 2], [0, 1]]}})"), {"material 'm'", "symmetric"});
  expect_problem_error(problem(square, R"(, "time": {"mode": "transient", "steps": 3})"), {"dt", "fourier"});
  expect_problem_error(problem(square, R"(, "sources": [{"type": "area", "material": "lead", "strength": 1}])"),
                       {"source 'source-1'", "material 'lead'"});
}

// "interface" names the edges between two materials downstream (boundary group 0): a user's group
// of that name is refused where it is given, not by post_process two stages later.
TEST(ProblemErrors, TheInterfaceGroupNameIsReserved) {
  const std::string named_interface = R"({"name": "interface", "type": "rectangle", "min": [0, 0], "max": [10, 10]})";
  expect_problem_error(problem(named_interface), {"test-problem.json", "entities[0]", "'interface' is reserved"});
  const std::string grouped = R"({"name": "sq", "type": "rectangle", "min": [0, 0], "max": [10, 10], "group": "interface"})";
  expect_problem_error(problem(grouped), {"entities[0].group", "'interface' is reserved"});
  expect_problem_error(problem(square, R"(, "groups": {"interface": ["sq"]})"), {"groups.interface", "'interface' is reserved"});
  EXPECT_NO_THROW(geometry_from_text(problem(named_interface.substr(0, named_interface.size() - 1) + R"(, "group": "rim"})")));
}

TEST(ProblemSystem, MaterialsGroupsConditionsSourcesTimeAndExact) {
  const auto imported = problem_from_text(problem(
      R"({"name": "sq", "type": "rectangle", "min": [0, 0], "max": [10, 10], "group": "outer"},
         {"name": "hole", "type": "circle", "center": [5, 5], "radius": 1})",
      R"(, "physics_resolution": 12,
         "regions": [{"name": "plate", "material": "steel", "loop": "sq"}],
         "holes": ["hole"],
         "materials": {"steel": {"c": 2, "k": [[3, 0.5], [0.5, 2]], "omega": 0.1, "Ta": 37}},
         "boundary_conditions": [{"group": "outer", "type": "dirichlet", "T": "x*y"},
                                 {"group": "hole", "type": "robin", "h": 10, "Tamb": "2*_pi"}],
         "sources": [{"type": "disc", "center": [2, 2], "radius": 1, "strength": 5},
                     {"type": "point", "at": [8, 8], "strength": 1}],
         "time": {"mode": "transient", "dt": 0.1, "end_time": 2, "theta": 0.5, "initial": 37},
         "exact": "x + y", "mesh": {"placement": "paper"})"));
  const SystemFile& s = imported.system;
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "steel");
  EXPECT_EQ(s.materials[0].k[1], 0.5);
  EXPECT_EQ(s.materials[0].Ta, 37);
  ASSERT_EQ(s.groups.size(), 2u);
  EXPECT_EQ(s.groups[0].name, "outer");
  EXPECT_EQ(s.groups[1].name, "hole");
  ASSERT_EQ(s.boundary_conditions.size(), 2u);
  EXPECT_FALSE(s.boundary_conditions[0].value.is_constant);
  EXPECT_EQ(s.boundary_conditions[0].value.expr, "x*y");
  EXPECT_EQ(s.boundary_conditions[1].type, BcType::robin);
  EXPECT_TRUE(s.boundary_conditions[1].Tamb.is_constant);
  // muparser 2.3.3 defines _pi to 12 decimals only.
  EXPECT_NEAR(s.boundary_conditions[1].Tamb.constant, 2 * M_PI, 1e-11);
  ASSERT_EQ(s.sources.size(), 2u);
  EXPECT_EQ(s.sources[1].type, SourceType::point);
  EXPECT_TRUE(s.time.transient);
  EXPECT_EQ(*s.time.dt, 0.1);
  EXPECT_EQ(s.physics_resolution, 12);
  EXPECT_EQ(*s.exact, "x + y");
  ASSERT_TRUE(imported.mesh.has_value());
  EXPECT_EQ((*imported.mesh)["placement"], "paper");
  // The region's seed is inside the square and outside the hole; the hole's seed inside the hole.
  const GeometryFile g = discretise(imported.model);
  ASSERT_TRUE(g.regions[0].seed.has_value());
  EXPECT_GT(distance(*g.regions[0].seed, {5, 5}), 1.0);
  ASSERT_EQ(g.holes.size(), 1u);
  EXPECT_LT(distance(g.holes[0], {5, 5}), 1.0);
  EXPECT_EQ(g.regions[0].loop_entity, 0);
}

}  // namespace
}  // namespace offsetmesh::data_input::test

namespace offsetmesh::data_input::test {
namespace {

TEST(ProblemRegions, RegionsSharingAnInterfaceAndANestedInclusion) {
  // Two regions split by a shared arc, an inclusion inside the west one; each region's seed lies
  // in the face its loop bounds directly, and the shared arc is discretised once.
  const auto g = geometry_from_text(R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 40,
    "entities": [
      {"name": "left", "type": "polyline", "points": [[5, 0], [0, 0], [0, 10], [5, 10]]},
      {"name": "right", "type": "polyline", "points": [[5, 0], [10, 0], [10, 10], [5, 10]]},
      {"name": "divider", "type": "arc", "points": [[5, 0], [6, 5], [5, 10]]},
      {"name": "inclusion", "type": "circle", "center": [2.5, 5], "radius": 1}],
    "loops": [{"name": "L", "entities": ["left", "divider"]}, {"name": "R", "entities": ["divider", "right"]}],
    "materials": {"a": {}, "b": {}, "c": {}},
    "regions": [{"name": "west", "material": "a", "loop": "L"}, {"name": "east", "material": "b", "loop": "R"},
                {"name": "core", "material": "c", "loop": "inclusion"}]})");
  ASSERT_EQ(g.regions.size(), 3u);
  const Vec2 west = *g.regions[0].seed, east = *g.regions[1].seed, core = *g.regions[2].seed;
  // The divider runs from (5, 0) through (6, 5) to (5, 10): west of it is x < 5, east x > 6.
  EXPECT_LT(west.x, 5.0);
  EXPECT_GT(distance(west, {2.5, 5}), 1.0);
  EXPECT_GT(east.x, 6.0);
  EXPECT_LT(distance(core, {2.5, 5}), 1.0);
  // The divider is discretised once: ceil(length / h0) segments, not twice that.
  int divider_points = 0;
  for (const auto& s : g.segments) divider_points += s.entity == 2;
  const double arc_length = [&] {
    double sum = 0;
    for (const auto& s : entity_segments(g, 2)) sum += segment_length(g, s);
    return sum;
  }();
  EXPECT_EQ(divider_points, int(std::ceil(arc_length / g.h0 - 1e-6)));
}

}  // namespace
}  // namespace offsetmesh::data_input::test
