// The mesh2d executable: a boundary file in, a region mesh out (read back and checked), exit
// codes 0 / 1 (bad input, message naming the problem) / 2 (usage), no partial output on failure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "formats/density_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"

namespace offsetmesh::mesh2d {
namespace {

namespace fs = std::filesystem;
using offsetmesh::test::run_command;
using offsetmesh::test::scratch_dir;
using offsetmesh::test::tool;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Mesh2dTool, MeshesAPlateAndWritesTheRegionMesh) {
  const std::string dir = scratch_dir("mesh2d_tool_plate");
  BoundaryFile b = test::plate_region(0.05);
  write_boundary_file(dir + "/region-1.boundary.json", b);
  const std::string out = dir + "/region-1.mesh.json";
  ASSERT_EQ(run_command(tool("mesh2d") + " " + dir + "/region-1.boundary.json -o " + out + " -v", dir + "/log.txt"), 0)
      << slurp(dir + "/log.txt");
  const RegionMesh m = read_region_mesh_file(out);
  EXPECT_GT(m.triangles.size(), 1000u);
  EXPECT_EQ(m.origin.size(), m.nodes.size());
  double area = 0;
  for (const Triangle& t : m.triangles) area += 0.5 * orient2d(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
  EXPECT_NEAR(area, b.area, 1e-9 * b.area);
  // -v reports the phases and the quality.
  const std::string log = slurp(dir + "/log.txt");
  EXPECT_NE(log.find("triangulate"), std::string::npos) << log;
  EXPECT_NE(log.find("mean radius ratio"), std::string::npos) << log;

  // A density file makes the mesh finer: h = 0.02 everywhere (physics-dominated after layer 1).
  DensityField d;
  d.nodes = {{-1, -1}, {3, -1}, {3, 2}, {-1, 2}};
  d.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.h = {0.02, 0.02, 0.02, 0.02};
  write_density_file(dir + "/density.json", d);
  ASSERT_EQ(run_command(tool("mesh2d") + " " + dir + "/region-1.boundary.json -o " + dir + "/fine.mesh.json --density " +
                            dir + "/density.json --placement paper",
                        dir + "/log2.txt"),
            0)
      << slurp(dir + "/log2.txt");
  EXPECT_GT(read_region_mesh_file(dir + "/fine.mesh.json").triangles.size(), 3 * m.triangles.size());
}

// The option lines of a CLI11 help text: those starting "  -".
std::vector<std::string> option_lines(const std::string& help) {
  std::vector<std::string> lines;
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  -", 0) == 0) lines.push_back(line);
  return lines;
}

// Two tiers: --help lists at most 12 options (what a user needs) and names the tuning groups;
// --help-all lists those and every tuning option, with its default; no help string is a bare
// section number of the paper.
TEST(Mesh2dTool, HelpShowsTheUserOptionsAndHelpAllTheTuningGroups) {
  const std::string dir = scratch_dir("mesh2d_tool_help");
  ASSERT_EQ(run_command(tool("mesh2d") + " --help", dir + "/help.txt"), 0);
  ASSERT_EQ(run_command(tool("mesh2d") + " --help-all", dir + "/help-all.txt"), 0);
  const std::string help = slurp(dir + "/help.txt"), all = slurp(dir + "/help-all.txt");
  const std::vector<std::string> user = option_lines(help), every = option_lines(all);
  EXPECT_LE(user.size(), 12u) << help;
  EXPECT_GE(every.size(), 35u) << all;
  for (const std::string& line : user) EXPECT_NE(all.find(line), std::string::npos) << line;
  for (const char* tuning : {"--snap-fraction", "--quality-mean-guard", "--geometry-weight-first", "--max-layers"}) {
    EXPECT_EQ(help.find(tuning), std::string::npos) << tuning;
    EXPECT_NE(all.find(tuning), std::string::npos) << tuning;
  }
  EXPECT_NE(help.find("--help-all"), std::string::npos) << help;
  EXPECT_NE(help.find("Quality pass"), std::string::npos) << help;
  const std::regex section_number(R"(\n\s+[0-9]\.[0-9](\.[0-9])?[:,])");
  EXPECT_FALSE(std::regex_search(all, section_number)) << all;
}

TEST(Mesh2dTool, ExitCodes) {
  const std::string dir = scratch_dir("mesh2d_tool_exit");
  write_boundary_file(dir + "/b.json", test::square_region(0.1));
  EXPECT_EQ(run_command(tool("mesh2d") + " --help", dir + "/help.txt"), 0);
  EXPECT_NE(slurp(dir + "/help.txt").find("--placement"), std::string::npos);
  EXPECT_EQ(run_command(tool("mesh2d") + " --help-all", dir + "/help-all.txt"), 0);
  EXPECT_NE(slurp(dir + "/help-all.txt").find("--snap-fraction"), std::string::npos);
  EXPECT_EQ(run_command(tool("mesh2d") + " " + dir + "/b.json", dir + "/log.txt"), 2);  // no -o
  EXPECT_EQ(run_command(tool("mesh2d") + " " + dir + "/b.json -o " + dir + "/m.json --placement sideways", dir + "/log.txt"), 2);
  // A bad size expression: exit 1, the message names it, no output file.
  EXPECT_EQ(run_command(tool("mesh2d") + " " + dir + "/b.json -o " + dir + "/m.json --size-expr '0.1+('", dir + "/log.txt"), 1);
  EXPECT_NE(slurp(dir + "/log.txt").find("size expression"), std::string::npos) << slurp(dir + "/log.txt");
  EXPECT_FALSE(fs::exists(dir + "/m.json"));
  // The resource guard.
  EXPECT_EQ(run_command(tool("mesh2d") + " " + dir + "/b.json -o " + dir + "/m.json --size-expr 0.0001 --max-nodes 1e5", dir + "/log.txt"), 1);
  EXPECT_NE(slurp(dir + "/log.txt").find("--max-nodes"), std::string::npos) << slurp(dir + "/log.txt");
  EXPECT_FALSE(fs::exists(dir + "/m.json"));
  // A broken boundary file.
  std::ofstream(dir + "/broken.json") << "{\"format\": \"nonsense\"}";
  EXPECT_EQ(run_command(tool("mesh2d") + " " + dir + "/broken.json -o " + dir + "/m.json", dir + "/log.txt"), 1);
}

TEST(Mesh2dTool, OptionsWithoutEffectUnderTheChosenModeAreRefused) {
  const std::string dir = scratch_dir("mesh2d_tool_no_effect");
  write_boundary_file(dir + "/b.json", test::plate_region(0.1));
  const std::string base = tool("mesh2d") + " " + dir + "/b.json -o " + dir + "/m.json ";
  struct Case {
    std::string options, named;
  };
  const std::vector<Case> refused{{"--snap-fraction 0.2", "--snap-fraction"},
                                  {"--placement staggered --snap-fraction 0.9", "--snap-fraction"},
                                  {"--placement paper --staggered-fan-angle 30", "--staggered-fan-angle"},
                                  {"--quality paper --quality-angle 20", "--quality-angle"},
                                  {"--quality paper --quality-mean-sweeps 3", "--quality-mean-sweeps"},
                                  {"--fixed-fill 0 --fixed-fill-min 1", "--fixed-fill-min"}};
  for (const Case& c : refused) {
    EXPECT_EQ(run_command(base + c.options, dir + "/log.txt"), 2) << c.options;
    const std::string log = slurp(dir + "/log.txt");
    EXPECT_NE(log.find(c.named + " acts only"), std::string::npos) << c.options << ": " << log;
    EXPECT_FALSE(fs::exists(dir + "/m.json")) << c.options;
  }
  // Where it acts, the snap fraction changes the mesh.
  ASSERT_EQ(run_command(base + "--placement paper --snap-fraction 0.2 -q", dir + "/log.txt"), 0) << slurp(dir + "/log.txt");
  const std::size_t fine = read_region_mesh_file(dir + "/m.json").nodes.size();
  ASSERT_EQ(run_command(base + "--placement paper --snap-fraction 0.9 -q", dir + "/log.txt"), 0) << slurp(dir + "/log.txt");
  EXPECT_NE(read_region_mesh_file(dir + "/m.json").nodes.size(), fine);
}

TEST(Mesh2dTool, LoopsThatBreakTheLayoutAreRefusedNamingFileAndLoop) {
  // A hand-edited boundary file: each loop is valid on its own (the reader's checks), the layout
  // is not. Exit 1, the message names the file and the loop, no mesh is written.
  const std::string dir = scratch_dir("mesh2d_tool_layout");
  const auto square = [](double x0, double y0, double x1, double y1) {
    return test::discretise_polygon({{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}}, [](Vec2) { return 0.1; });
  };
  const auto hole = [](Vec2 c, double r) { return test::circle(c, r, 0.1, false); };
  struct Case {
    std::string name;
    BoundaryFile boundary;
    std::string message;
  };
  const std::vector<Case> cases{
      {"outside", test::make_boundary({square(0, 0, 1, 1), hole({0.5, 0.5}, 0.2), hole({2.5, 0.5}, 0.2)}),
       "loops[2] (a hole, first point (2.7"},  // and "lies outside the outer loop loops[0]"
      {"nested", test::make_boundary({square(0, 0, 1, 1), hole({0.5, 0.5}, 0.35), hole({0.5, 0.5}, 0.1)}),
       "lies inside the hole loops[1]"},
      {"crossing", test::make_boundary({square(0, 0, 1, 1), hole({0.95, 0.5}, 0.2)}), "loops[0] and loops[1] cross at"}};
  for (const Case& c : cases) {
    const std::string in = dir + "/" + c.name + ".boundary.json", out = dir + "/" + c.name + ".mesh.json";
    write_boundary_file(in, c.boundary);
    EXPECT_EQ(run_command(tool("mesh2d") + " " + in + " -o " + out, dir + "/log.txt"), 1) << c.name;
    const std::string log = slurp(dir + "/log.txt");
    EXPECT_NE(log.find(in + ": "), std::string::npos) << c.name << ": " << log;
    EXPECT_NE(log.find(c.message), std::string::npos) << c.name << ": " << log;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
}

}  // namespace
}  // namespace offsetmesh::mesh2d
