// Materials and boundary groups are joined by name across the stage files (formats/README.md,
// "Names and ids"). On data/hyperthermia (seven regions, six materials whose system-file order is
// not the regions' order) the pipeline run by hand with and without `pre_process --system` gives
// the same grid and the same solution, and a system file numbering the materials differently is
// refused by every stage that reads it beside a meshed file, naming both files and the material,
// leaving the earlier outputs as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "formats/grid_file.hpp"
#include "formats/solution_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ToolRun {
  int status = 0;
  std::string err;
};

ToolRun run(const std::string& dir, const std::string& command) {
  ToolRun r;
  r.status = run_command(command + " 2>" + dir + "/stderr.txt");
  r.err = read_file_text(dir + "/stderr.txt");
  return r;
}

// data_input, pre_process (with or without --system), mesh2d on each region, post_process, fem2d.
void mesh_and_solve(const std::string& w, bool with_system) {
  const std::string problem = source_dir() + "/data/hyperthermia/problem.json";
  fs::create_directories(w);
  ASSERT_EQ(run(w, tool("data_input") + " " + problem + " -o " + w + " -q").status, 0);
  const ToolRun pre = run(w, tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions -q" +
                             (with_system ? " --system " + w + "/system.json" : ""));
  ASSERT_EQ(pre.status, 0) << pre.err;
  const json index = json::parse(read_file_text(w + "/regions/index.json"));
  ASSERT_EQ(index["regions"].size(), 7u);
  for (const json& r : index["regions"]) {
    const std::string k = std::to_string(r["id"].get<int>());
    ASSERT_EQ(run(w, tool("mesh2d") + " " + w + "/regions/region-" + k + ".boundary.json -o " + w + "/regions/region-" + k +
                         ".mesh.json -q").status,
              0);
  }
  ASSERT_EQ(run(w, tool("post_process") + " " + w + "/regions/index.json -o " + w + " -q --exports msh").status, 0);
  const ToolRun solve = run(w, tool("fem2d") + " " + w + "/grid.json " + w + "/system.json -o " + w + "/solution.json -q");
  ASSERT_EQ(solve.status, 0) << solve.err;
}

std::map<std::string, std::string> file_contents(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "stderr.txt") out[e.path().string()] = read_file_text(e.path().string());
  return out;
}

// Each test has its own folder (ctest runs them in parallel), meshed and solved with --system.
class HyperthermiaNames : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = scratch_dir(std::string("names_join_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    mesh_and_solve(root_ + "/with", true);
  }
  std::string root_;
};

TEST_F(HyperthermiaNames, GridAndSolutionDoNotDependOnPreProcessSystem) {
  mesh_and_solve(root_ + "/without", false);
  const std::string a = root_ + "/with", b = root_ + "/without";
  ASSERT_TRUE(fs::exists(a + "/solution.json") && fs::exists(b + "/solution.json"));
  EXPECT_EQ(read_file_text(a + "/grid.json"), read_file_text(b + "/grid.json"));
  // The grid's material ids are the system file's.
  const Grid grid = read_grid_file(a + "/grid.json");
  const json system = json::parse(read_file_text(a + "/system.json"));
  std::map<int, std::string> system_name;
  for (const json& m : system["materials"]) system_name[m["id"].get<int>()] = m["name"].get<std::string>();
  ASSERT_EQ(grid.materials.size(), 6u);
  for (const MaterialRef& m : grid.materials) EXPECT_EQ(system_name[m.id], m.name) << "material " << m.id;
  const Solution sa = read_solution_file(a + "/solution.json"), sb = read_solution_file(b + "/solution.json");
  ASSERT_EQ(sa.steps.size(), 1u);
  ASSERT_EQ(sb.steps.size(), 1u);
  EXPECT_EQ(sa.steps[0].T, sb.steps[0].T);  // bit for bit
}

TEST_F(HyperthermiaNames, SystemNumberingMaterialsDifferentlyIsRefusedByEveryStage) {
  const std::string w = root_ + "/with";
  ASSERT_TRUE(fs::exists(w + "/solution.json"));
  // muscle and antenna-1 swap ids: same materials, another numbering.
  json system = json::parse(read_file_text(w + "/system.json"));
  for (json& m : system["materials"]) {
    if (m["name"] == "muscle") m["name"] = "antenna-1";
    else if (m["name"] == "antenna-1") m["name"] = "muscle";
  }
  const std::string bad = root_ + "/swapped-system.json";
  write_file_atomic(bad, system.dump(1));
  const auto before = file_contents(w);
  const std::string scratch = root_ + "/swapped-out";
  fs::create_directories(scratch);
  const std::map<std::string, std::string> commands = {
      {"pre_process", tool("pre_process") + " " + w + "/geometry.json -o " + scratch + "/regions --system " + bad},
      {"post_process", tool("post_process") + " " + w + "/regions/index.json -o " + scratch + " --system " + bad},
      {"fem2d", tool("fem2d") + " " + w + "/grid.json " + bad + " -o " + w + "/solution.json"},
      {"assess", tool("assess") + " " + w + "/grid.json " + w + "/solution.json " + bad + " -o " + w},
  };
  for (const auto& [stage, command] : commands) {
    const ToolRun r = run(scratch, command);
    EXPECT_EQ(r.status, 1) << stage << ": " << r.err;
    EXPECT_NE(r.err.find("disagree on material"), std::string::npos) << stage << ": " << r.err;
    EXPECT_NE(r.err.find("swapped-system.json"), std::string::npos) << stage << ": " << r.err;
    EXPECT_NE(r.err.find("'muscle'"), std::string::npos) << stage << ": " << r.err;
    EXPECT_NE(r.err.find("'antenna-1'"), std::string::npos) << stage << ": " << r.err;
  }
  EXPECT_EQ(file_contents(w), before) << "a refused stage changed the earlier outputs";
}

// A geometry written before the material table existed: pre_process without --system numbers the
// materials by first mention (muscle = 1), which is not the system file's numbering; fem2d then
// refuses the grid instead of solving with swapped materials.
TEST_F(HyperthermiaNames, OldGeometryWithoutTableCannotSolveWithTheWrongMaterial) {
  const std::string w = root_ + "/old";
  fs::create_directories(w);
  json geometry = json::parse(read_file_text(root_ + "/with/geometry.json"));
  geometry.erase("materials");
  write_file_atomic(w + "/geometry.json", geometry.dump());
  fs::copy_file(root_ + "/with/system.json", w + "/system.json", fs::copy_options::overwrite_existing);
  const ToolRun pre = run(w, tool("pre_process") + " " + w + "/geometry.json -o " + w + "/regions -q");
  ASSERT_EQ(pre.status, 0) << pre.err;
  const json index = json::parse(read_file_text(w + "/regions/index.json"));
  for (const json& r : index["regions"]) {
    const std::string k = std::to_string(r["id"].get<int>());
    ASSERT_EQ(run(w, tool("mesh2d") + " " + w + "/regions/region-" + k + ".boundary.json -o " + w + "/regions/region-" + k +
                         ".mesh.json -q").status,
              0);
  }
  ASSERT_EQ(run(w, tool("post_process") + " " + w + "/regions/index.json -o " + w + " -q --exports msh").status, 0);
  const ToolRun solve = run(w, tool("fem2d") + " " + w + "/grid.json " + w + "/system.json -o " + w + "/solution.json -q");
  EXPECT_EQ(solve.status, 1) << solve.err;
  EXPECT_NE(solve.err.find("disagree on material"), std::string::npos) << solve.err;
  EXPECT_FALSE(fs::exists(w + "/solution.json"));
}

// The plate's physics commands of docs/quick-start.md: the geometry-only default stays geometry
// only (physics resolution 0) although the problem now has conditions, and the first physics
// command solves (it stopped on the insulated holes' missing condition).
TEST(PlateDocCommands, GeometryOnlyByDefaultAndThePhysicsLoopRuns) {
  const std::string dir = scratch_dir("names_join_plate");
  const std::string adapt = source_dir() + "/scripts/adapt " + source_dir() +
                            "/data/plate/problem.json -q -o ";
  const ToolRun geometry = run(dir, adapt + dir + "/geometry");
  ASSERT_EQ(geometry.status, 0) << geometry.err;
  EXPECT_FALSE(json::parse(read_file_text(dir + "/geometry/report.json"))["physics"].get<bool>());
  EXPECT_FALSE(fs::exists(dir + "/geometry/solution.json"));
  const ToolRun physics = run(dir, adapt + dir + "/physics --physics-resolution 20 --max-iterations 2");
  ASSERT_EQ(physics.status, 0) << physics.err;
  EXPECT_TRUE(json::parse(read_file_text(dir + "/physics/report.json"))["physics"].get<bool>());
  const Solution s = read_solution_file(dir + "/physics/solution.json");
  ASSERT_EQ(s.steps.size(), 1u);
  double hottest = 0;
  for (double t : s.steps[0].T) hottest = std::max(hottest, t);
  EXPECT_GT(hottest, 0.0) << "the uniform source heats the plate above the rim's T = 0";
}

}  // namespace
}  // namespace offsetmesh::test
