// The data_input executable: outputs, overrides, exit statuses 0 / 1 / 2 and messages.
#include <gtest/gtest.h>

#include <filesystem>

#include "libcommon/atomic_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/data_input/test_helpers.hpp"

namespace offsetmesh::data_input::test {
namespace {

namespace fs = std::filesystem;
using offsetmesh::test::run_command;
using offsetmesh::test::scratch_dir;
using offsetmesh::test::source_dir;
using offsetmesh::test::tool;

TEST(DataInputCli, PlateExampleWithOverrides) {
  const std::string dir = scratch_dir("data_input_cli_plate");
  const std::string cmd = tool("data_input") + " " + source_dir() + "/data/plate/problem.json -o " + dir +
                          "/w --boundary-resolution 60 --physics-resolution 3 --convex-hull -q";
  ASSERT_EQ(run_command(cmd, dir + "/log"), 0) << read_file_text(dir + "/log");
  const GeometryFile g = read_geometry_file(dir + "/w/geometry.json");
  const SystemFile s = read_system_file(dir + "/w/system.json");
  EXPECT_EQ(g.boundary_resolution, 60);
  EXPECT_NEAR(g.h0, 100.0 / 60, 1e-12);
  EXPECT_TRUE(g.convex_hull);
  EXPECT_EQ(s.physics_resolution, 3);
  EXPECT_EQ(g.holes.size(), 5u);
  // The 2 mm slot is narrower than 2 h0: its straight sides get at most half its width.
  for (const auto& seg : g.segments)
    if (g.entities[seg.entity] == "polyline 'slot-bottom'") {
      EXPECT_LE(segment_length(g, seg), 1.0 + 1e-9);
    }
}

TEST(DataInputCli, ExitStatusesAndMessages) {
  const std::string dir = scratch_dir("data_input_cli_errors");
  write_file_atomic(dir + "/bad.json", R"({"format": "offsetmesh-problem", "version": 1,
    "entities": [{"name": "s", "type": "bspline", "degree": 5, "control_points": [[0,0],[1,1],[2,0],[3,1],[4,0],[5,1]]}]})");
  EXPECT_EQ(run_command(tool("data_input") + " " + dir + "/bad.json -o " + dir + "/w", dir + "/log"), 1);
  const std::string log = read_file_text(dir + "/log");
  EXPECT_NE(log.find("bad.json"), std::string::npos) << log;
  EXPECT_NE(log.find("bspline 's'"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir + "/w/geometry.json"));
  // Malformed JSON names the file and the line.
  write_file_atomic(dir + "/broken.json", "{\"format\": \"offsetmesh-problem\",\n \"version\": 1,,}");
  EXPECT_EQ(run_command(tool("data_input") + " " + dir + "/broken.json -o " + dir + "/w", dir + "/log2"), 1);
  EXPECT_NE(read_file_text(dir + "/log2").find("broken.json"), std::string::npos);
  // Usage: no -o; a bad resolution; --help.
  EXPECT_EQ(run_command(tool("data_input") + " " + source_dir() + "/data/plate/problem.json", dir + "/log3"), 2);
  EXPECT_EQ(run_command(tool("data_input") + " " + source_dir() + "/data/plate/problem.json -o " + dir +
                            "/w --boundary-resolution 0", dir + "/log4"), 2);
  EXPECT_EQ(run_command(tool("data_input") + " --help", dir + "/log5"), 0);
  EXPECT_NE(read_file_text(dir + "/log5").find("--boundary-resolution"), std::string::npos);
}

}  // namespace
}  // namespace offsetmesh::data_input::test
