// The pre_process executable as a user runs it: exit codes (0, 1 bad geometry, 2 usage), error
// messages naming the file, entity and coordinates, no partial output on failure, and the same
// files for the same geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "formats/geometry_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "tests/support/test_paths.hpp"
#include "formats/region_index_file.hpp"

namespace offsetmesh {
namespace {

namespace fs = std::filesystem;

GeometryFile two_squares(double offset) {
  GeometryFile g;
  g.source = "squares.json";
  g.h0 = 0.5;
  g.groups = {{1, "wall"}};
  g.entities = {"'left'", "'right'"};
  for (int k = 0; k < 2; ++k) {
    const double x0 = k * offset, y0 = k * offset;
    const int first = static_cast<int>(g.points.size());
    for (Vec2 p : {Vec2{x0, y0}, Vec2{x0 + 2, y0}, Vec2{x0 + 2, y0 + 2}, Vec2{x0, y0 + 2}}) {
      g.points.push_back(p);
      g.spacing.push_back(0.5);
    }
    for (int i = 0; i < 4; ++i) g.segments.push_back({first + i, first + (i + 1) % 4, 1, k});
  }
  return g;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Seeds and hole points that do not do what they say: each is a warning naming the seed or the
// hole point and its coordinates, printed under -q too (the drivers run every stage with -q).
TEST(PreProcessTool, MisplacedSeedsAndHolePointsAreWarnedAboutEvenWhenQuiet) {
  const std::string w = test::scratch_dir("PreProcessTool.MisplacedSeeds");
  // The square [0, 10]^2 around a hole [4, 6]^2; hole points: in the hole, and on the left side;
  // region seeds: outside, two in the same face, one in the hole.
  std::ofstream(w + "/s.poly") << "8 2 0 0\n1 0 0\n2 10 0\n3 10 10\n4 0 10\n5 4 4\n6 6 4\n7 6 6\n8 4 6\n"
                                  "8 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n"
                                  "2\n1 5 5\n2 0 5\n"
                                  "4\n1 20 20 1 0\n2 2 2 2 0\n3 2.5 2.5 3 0\n4 5.2 5.2 4 0\n";
  ASSERT_EQ(test::run_command(test::tool("data_input") + " " + w + "/s.poly -o " + w + " -q", w + "/data_input.log"), 0)
      << read_all(w + "/data_input.log");
  ASSERT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions -q", w + "/log"), 0)
      << read_all(w + "/log");
  const std::string log = read_all(w + "/log");
  for (const std::string expected :
       {"hole point 2 of 2 at (0, 5) lies on a segment and removes nothing",
        "region 'region-1': seed point (20, 20) lies outside every loop; region ignored",
        "regions 'region-2' (seed point (2, 2)) and 'region-3' (seed point (2.5, 2.5)) name the same face",
        "region 'region-4': seed point (5.2, 5.2) lies in a hole"})
    EXPECT_NE(log.find(expected), std::string::npos) << expected << "\n" << log;
}

// A hole contour of a contours file lying outside the outer contour is dropped, with a warning
// naming the contour and its first vertex, under -q too.
TEST(PreProcessTool, HoleContourOutsideTheOuterContourIsDroppedWithAWarning) {
  const std::string w = test::scratch_dir("PreProcessTool.HoleContourOutside");
  std::ofstream(w + "/c.json") << "[[[0,0],[100,0],[100,100],[0,100]], [[40,40],[60,40],[60,60],[40,60]],"
                                  " [[150,40],[170,40],[170,60],[150,60]]]";
  ASSERT_EQ(test::run_command(test::tool("data_input") + " " + w + "/c.json -o " + w + " -q", w + "/log"), 0)
      << read_all(w + "/log");
  EXPECT_NE(read_all(w + "/log").find("contour 2 (hole 2) lies outside contour 0 (outer): its first vertex at (150, 40)"),
            std::string::npos)
      << read_all(w + "/log");
  ASSERT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions -q", w + "/log"), 0)
      << read_all(w + "/log");
  const auto index = read_region_index_file(w + "/regions/index.json");
  ASSERT_EQ(index.regions.size(), 1u);
  EXPECT_NEAR(index.domain_area, 100.0 * 100.0 - 20.0 * 20.0, 1e-9);  // the square minus hole 1 only
}

// Two squares given as separate closed outlines sharing the side x = 1: one interface between two
// regions (before: the two copies of the side were discretised apart and pre_process refused a
// T-junction at a point the user never wrote).
TEST(PreProcessTool, AdjacentOutlinesSharingAnEdgeAreTwoRegions) {
  const std::string w = test::scratch_dir("PreProcessTool.AdjacentOutlines");
  std::ofstream(w + "/sq.json")
      << R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 20,
 "entities": [
  {"name": "left", "type": "polyline", "closed": true, "group": "wall", "points": [[0,0],[1,0],[1,1],[0,1]]},
  {"name": "right", "type": "polyline", "closed": true, "group": "wall", "points": [[1,0],[2,0],[2,1],[1,1]]}],
 "materials": {"m": {"k": 1.0}},
 "boundary_conditions": [{"group": "wall", "type": "dirichlet", "T": "0"}]})";
  ASSERT_EQ(test::run_command(test::tool("data_input") + " " + w + "/sq.json -o " + w + " -q", w + "/log"), 0)
      << read_all(w + "/log");
  ASSERT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions -q", w + "/log"), 0)
      << read_all(w + "/log");
  const auto index = read_region_index_file(w + "/regions/index.json");
  ASSERT_EQ(index.regions.size(), 2u);
  for (const auto& r : index.regions) EXPECT_NEAR(r.area, 1.0, 1e-12) << r.name;
}

// Internally tangent circles: the same regions whatever their start_deg (before: 0 meshed, 45,
// 90 and 180 were refused as crossing loops near the touching point).
TEST(PreProcessTool, TangentCirclesGiveTheSameRegionsWhateverTheirStartAngle) {
  const std::string w = test::scratch_dir("PreProcessTool.TangentCircles");
  std::vector<std::string> boundaries;
  for (const char* start : {"0", "45", "90", "180"}) {
    const std::string dir = w + "/start-" + start;
    fs::create_directories(dir);
    std::ofstream(dir + "/tc.json")
        << R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 20,
 "entities": [
  {"name": "big", "type": "circle", "center": [0,0], "radius": 1, "group": "wall", "start_deg": 30},
  {"name": "small", "type": "circle", "center": [0.5,0], "radius": 0.5, "group": "wall", "start_deg": )"
        << start << R"(}],
 "materials": {"m": {"k": 1.0}},
 "boundary_conditions": [{"group": "wall", "type": "dirichlet", "T": "0"}]})";
    ASSERT_EQ(test::run_command(test::tool("data_input") + " " + dir + "/tc.json -o " + dir + " -q", dir + "/log"), 0)
        << read_all(dir + "/log");
    ASSERT_EQ(test::run_command(test::tool("pre_process") + " " + dir + "/geometry.json -o " + dir + "/regions -q", dir + "/log"), 0)
        << start << ": " << read_all(dir + "/log");
    const auto index = read_region_index_file(dir + "/regions/index.json");
    ASSERT_EQ(index.regions.size(), 2u) << start;
    EXPECT_NEAR(index.domain_area, M_PI, 0.01) << start;
    boundaries.push_back(read_all(dir + "/regions/region-1.boundary.json") + read_all(dir + "/regions/region-2.boundary.json"));
  }
  for (std::size_t i = 1; i < boundaries.size(); ++i) EXPECT_EQ(boundaries[i], boundaries[0]) << "start " << i;
}

TEST(PreProcessTool, UsageErrorsExitTwo) {
  const std::string w = test::scratch_dir("PreProcessTool.Usage");
  EXPECT_EQ(test::run_command(test::tool("pre_process"), w + "/log"), 2);
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " x.json", w + "/log"), 2);  // no -o
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " x.json -o -", w + "/log"), 2);
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " x.json -o " + w + " --bogus", w + "/log"), 2);
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " --help", w + "/log"), 0);
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " --version", w + "/log"), 0);
}

TEST(PreProcessTool, CrossingLoopsExitOneWithoutOutput) {
  const std::string w = test::scratch_dir("PreProcessTool.Crossing");
  write_geometry_file(w + "/geometry.json", two_squares(1.0));
  const std::string log = w + "/log";
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions", log), 1);
  const std::string message = read_file_text(log);
  for (const char* part : {"geometry.json", "crossing loops", "'left'", "'right'", "(2, 1)"})
    EXPECT_NE(message.find(part), std::string::npos) << message << "\nlacks " << part;
  EXPECT_FALSE(fs::exists(w + "/regions/index.json"));
  EXPECT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/missing.json -o " + w + "/regions", log), 1);
}

// A hand-written geometry file: the square of side `side` with its lower-left corner at `corner`,
// as text (the writer refuses what the reader must refuse).
std::string square_geometry_text(double corner, double side) {
  auto num = [](double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
  };
  const std::string a = num(corner), b = num(corner + side), h = num(side / 4), c = num(corner + side / 2);
  return "{\"format\":\"offsetmesh-geometry\",\"version\":1,\"source\":\"sq.json\",\"h0\":" + h +
         ",\"groups\":[{\"id\":1,\"name\":\"wall\"}],\"entities\":[\"rectangle 'sq'\"],\"points\":[[" + a + "," + a + "],[" + b +
         "," + a + "],[" + b + "," + b + "],[" + a + "," + b + "]],\"spacing\":[" + h + "," + h + "," + h + "," + h +
         "],\"segments\":[[0,1,1,0],[1,2,1,0],[2,3,1,0],[3,0,1,0]],\"regions\":[{\"name\":\"r\",\"material\":\"default\",\"seed\":[" +
         c + "," + c + "]}]}\n";
}

// The coordinate range data_input refuses to leave (|x|, |y| <= 1e30, extent >= 1e-30 and >= 1e-9
// times the largest coordinate) holds for a geometry file handed straight to pre_process: exit 1,
// the file, the point and its entity named, a request to rescale, and no output.
TEST(PreProcessTool, CoordinatesBeyondTheComputedRangeAreRefusedNamingThePointAndEntity) {
  const std::string w = test::scratch_dir("PreProcessTool.Range");
  struct Case {
    double corner, side;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {0.0, 1e300, {"points[1]", "rectangle 'sq'", "(1e+300, 0)", "1e+30", "rescale"}},
      {-1e300, 1.0, {"points[0]", "rectangle 'sq'", "(-1e+300, -1e+300)", "rescale"}},
      {0.0, 1e-31, {"extent 1e-31", "below 1e-30", "rescale"}},
      {1e12, 0.1, {"extent 0.1", "1e-09 times its largest coordinate 1e+12", "rescale"}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string dir = w + "/" + std::to_string(k);
    fs::create_directories(dir);
    std::ofstream(dir + "/geometry.json") << square_geometry_text(cases[k].corner, cases[k].side);
    const std::string log = dir + "/log";
    EXPECT_EQ(test::run_command(test::tool("pre_process") + " " + dir + "/geometry.json -o " + dir + "/regions", log), 1) << k;
    const std::string message = read_file_text(log);
    EXPECT_NE(message.find(dir + "/geometry.json"), std::string::npos) << message;
    for (const std::string& part : cases[k].parts) EXPECT_NE(message.find(part), std::string::npos) << message << "\nlacks " << part;
    EXPECT_EQ(message.find("inconsistent"), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(dir + "/regions/index.json")) << k;
  }
  // Just inside the range, the same square is split into its region.
  for (const auto& [corner, side] : {std::pair{0.0, 1e25}, std::pair{0.0, 1e-25}, std::pair{1e8, 1.0}}) {
    const std::string dir = w + "/inside";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir + "/geometry.json") << square_geometry_text(corner, side);
    EXPECT_EQ(test::run_command(test::tool("pre_process") + " " + dir + "/geometry.json -o " + dir + "/regions -q", dir + "/log"), 0)
        << corner << " " << side << ": " << read_file_text(dir + "/log");
    EXPECT_TRUE(fs::exists(dir + "/regions/index.json"));
  }
}

TEST(PreProcessTool, WritesRegionsDeterministically) {
  const std::string w = test::scratch_dir("PreProcessTool.Writes");
  write_geometry_file(w + "/geometry.json", two_squares(3.0));
  for (const char* out : {"/a", "/b"})
    ASSERT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + out + " -q", w + "/log"), 0)
        << read_file_text(w + "/log");
  const RegionIndex index = read_region_index_file(w + "/a/index.json");
  ASSERT_EQ(index.regions.size(), 2u);
  EXPECT_DOUBLE_EQ(index.domain_area, 8.0);
  for (const char* f : {"/index.json", "/region-1.boundary.json", "/region-2.boundary.json"})
    EXPECT_EQ(read_file_text(w + "/a" + f), read_file_text(w + "/b" + f)) << f;
}

}  // namespace
}  // namespace offsetmesh
