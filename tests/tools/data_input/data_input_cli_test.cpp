// The data_input executable: outputs, overrides, exit statuses 0 / 1 / 2 and messages.
#include <gtest/gtest.h>

#include <algorithm>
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
  // The 2 mm slot is narrower than 2.5 h0 (--gap-spacings' default): its straight sides get at most
  // 1 / 2.5 of its width, away from its round ends (x from -32 to 2), where the path along the
  // boundary to the other side is short (the same feature bending).
  for (const auto& seg : g.segments)
    if (g.entities[seg.entity] == "polyline 'slot-bottom'" &&
        std::min(g.points[seg.a].x, g.points[seg.b].x) >= -30 && std::max(g.points[seg.a].x, g.points[seg.b].x) <= 0) {
      EXPECT_LE(segment_length(g, seg), 2.0 / 2.5 + 1e-9);
    }
}

// A strip 1 wide and 100 long at h0 = 2: with --gap-spacings G the long sides get segments of at most
// 1 / G, so that G boundary spacings (about G elements) span the strip. Within about one width of the
// strip's ends the other side is near along the boundary too (FeatureSizeOptions::path_ratio), so
// the spacing grades up there.
TEST(DataInputCli, GapSpacingsSetsTheSpacingsAcrossAThinStrip) {
  const std::string dir = scratch_dir("data_input_cli_gap_spacings");
  write_file_atomic(dir + "/strip.json", R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50,
    "entities": [{"name": "strip", "type": "rectangle", "min": [0, 0], "max": [100, 1]}]})");
  for (const double gap_spacings : {2.5, 3.0}) {
    const std::string w = dir + "/w" + std::to_string(int(gap_spacings * 10));
    const std::string option = gap_spacings == 2.5 ? "" : " --gap-spacings 3";  // 2.5: the default
    ASSERT_EQ(run_command(tool("data_input") + " " + dir + "/strip.json -o " + w + option + " -q", dir + "/log"), 0)
        << read_file_text(dir + "/log");
    const GeometryFile g = read_geometry_file(w + "/geometry.json");
    ASSERT_DOUBLE_EQ(g.h0, 2.0);
    int long_side_segments = 0;
    double longest = 0;
    for (const auto& seg : g.segments) {
      const Vec2 a = g.points[seg.a], b = g.points[seg.b];
      if (a.y != b.y) continue;  // the strip's two ends, 1 long
      ++long_side_segments;
      if (std::min(a.x, b.x) >= 2 && std::max(a.x, b.x) <= 98) longest = std::max(longest, segment_length(g, seg));
    }
    EXPECT_LE(longest, 1.0 / gap_spacings * (1 + 1e-9)) << "--gap-spacings " << gap_spacings;
    // Not much finer than asked: the count follows G.
    EXPECT_LE(long_side_segments, 2 * 100 * gap_spacings * 1.1) << "--gap-spacings " << gap_spacings;
    EXPECT_GE(long_side_segments, 2 * 96 * gap_spacings) << "--gap-spacings " << gap_spacings;
  }
  // Usage errors (exit 2, the option named): below one spacing across, or not a number.
  for (const char* bad : {"0.5", "many"}) {
    EXPECT_EQ(run_command(tool("data_input") + " " + dir + "/strip.json -o " + dir + "/bad --gap-spacings " + bad,
                          dir + "/usage.log"),
              2)
        << bad;
    EXPECT_NE(read_file_text(dir + "/usage.log").find("--gap-spacings"), std::string::npos) << read_file_text(dir + "/usage.log");
    EXPECT_FALSE(fs::exists(dir + "/bad/geometry.json"));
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

// OpenCASCADE is loaded only for an IGES file (its module, liboffsetmesh_iges.so): the executable
// itself does not need its libraries, and an IGES file still imports through the module.
TEST(DataInputCli, OpenCascadeIsLoadedOnlyForIges) {
  const std::string dir = scratch_dir("data_input_cli_occt");
  ASSERT_EQ(run_command("LD_TRACE_LOADED_OBJECTS=1 " + tool("data_input"), dir + "/libs"), 0);
  const std::string libs = read_file_text(dir + "/libs");
  EXPECT_NE(libs.find("libc.so"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libTK"), std::string::npos) << "data_input links OpenCASCADE:\n" << libs;
  ASSERT_EQ(run_command(tool("data_input") + " " + source_dir() + "/data/plate/plate.igs -q -o " + dir + "/w", dir + "/log"), 0)
      << read_file_text(dir + "/log");
  EXPECT_EQ(read_geometry_file(dir + "/w/geometry.json").holes.size(), 5u);
}

}  // namespace
}  // namespace offsetmesh::data_input::test

namespace offsetmesh::data_input::test {
namespace {

// Coordinates near 1e300 or 1e-300 gave "the segment graph is inconsistent" from pre_process (or a
// crash of mesh2d near 1e150): data_input refuses them, naming the file and the entity, and says
// to rescale. Coordinates of 1e20 and a domain of extent 1e-20 stay accepted.
TEST(DataInputCli, CoordinatesBeyondTheComputedRangeAreRefusedNamingTheEntity) {
  const std::string dir = scratch_dir("data_input_cli_coordinate_range");
  auto run = [&](const std::string& name, double lo, double hi) {
    char text[512];
    std::snprintf(text, sizeof text,
                  R"({"format": "offsetmesh-problem", "version": 1, "entities": [{"name": "sq", "type": "rectangle", "min": [%.17g, %.17g], "max": [%.17g, %.17g]}]})",
                  lo, lo, hi, hi);
    write_file_atomic(dir + "/" + name + ".json", text);
    const int status = run_command(tool("data_input") + " " + dir + "/" + name + ".json -o " + dir + "/" + name + " -q",
                                   dir + "/" + name + ".log");
    return std::make_pair(status, read_file_text(dir + "/" + name + ".log"));
  };
  const auto huge = run("huge", 0, 1e300);
  EXPECT_EQ(huge.first, 1) << huge.second;
  for (const char* part : {"huge.json", "rectangle 'sq'", "1e+300", "1e+30", "rescale"})
    EXPECT_NE(huge.second.find(part), std::string::npos) << part << " in " << huge.second;
  const auto tiny = run("tiny", 0, 1e-300);
  EXPECT_EQ(tiny.first, 1) << tiny.second;
  for (const char* part : {"tiny.json", "extent 1e-300", "rescale"})
    EXPECT_NE(tiny.second.find(part), std::string::npos) << part << " in " << tiny.second;
  const auto offset = run("offset", 1e12, 1e12 + 1e-3);  // the digits of the points would be lost
  EXPECT_EQ(offset.first, 1) << offset.second;
  EXPECT_NE(offset.second.find("times its largest coordinate"), std::string::npos) << offset.second;
  EXPECT_EQ(run("large", 0, 1e20).first, 0);
  EXPECT_EQ(run("small", 0, 1e-20).first, 0);
}

}  // namespace
}  // namespace offsetmesh::data_input::test
