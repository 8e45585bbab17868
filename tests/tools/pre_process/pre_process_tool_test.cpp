// The pre_process executable as a user runs it: exit codes (0, 1 bad geometry, 2 usage), error
// messages naming the file, entity and coordinates, no partial output on failure, and the same
// files for the same geometry.
#include <gtest/gtest.h>

#include <filesystem>

#include "formats/geometry_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/pre_process/region_index.hpp"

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

TEST(PreProcessTool, WritesRegionsDeterministically) {
  const std::string w = test::scratch_dir("PreProcessTool.Writes");
  write_geometry_file(w + "/geometry.json", two_squares(3.0));
  for (const char* out : {"/a", "/b"})
    ASSERT_EQ(test::run_command(test::tool("pre_process") + " " + w + "/geometry.json -o " + w + out + " -q", w + "/log"), 0)
        << read_file_text(w + "/log");
  const pre_process::RegionIndex index = pre_process::read_region_index(w + "/a/index.json");
  ASSERT_EQ(index.regions.size(), 2u);
  EXPECT_DOUBLE_EQ(index.domain_area, 8.0);
  for (const char* f : {"/index.json", "/region-1.boundary.json", "/region-2.boundary.json"})
    EXPECT_EQ(read_file_text(w + "/a" + f), read_file_text(w + "/b" + f)) << f;
}

}  // namespace
}  // namespace offsetmesh
