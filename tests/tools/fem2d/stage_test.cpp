// The fem2d executable end to end: files in, solution / VTU / JSON summary out, and bad input
// (missing properties, grid and system naming a material or group differently, a steady problem
// fixed only up to a constant, k <= 0, NaN, inverted triangles) gives a clear message and exit
// status 1; a usage error exit status 2; a group without a condition is insulated.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "formats/grid_file.hpp"
#include "formats/solution_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/fem2d/test_grids.hpp"
#include "tools/fem2d/heat_model.hpp"

namespace offsetmesh::fem2d::test {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using offsetmesh::test::run_command;
using offsetmesh::test::scratch_dir;
using offsetmesh::test::tool;

Grid two_material_grid(int n) { return square_grid({.n = n, .material = [](Vec2 c) { return c.x < 0.5 ? 1 : 2; }}); }

SystemFile mixed_system() {
  return system_with({material(1, "a", 1.0, 1.0), material(2, "b", 12.0, 3.0, 1.5, 0.1)},
                     {dirichlet(left, constant(0.5)), neumann(top, constant(0.3)), robin(right, constant(2), constant(0.2)),
                      neumann(bottom, constant(0))},
                     {area_source("a", constant(10)), area_source("b", expr("5*x*y"))});
}

struct ToolRun {
  int status = 0;
  std::string out, err;
};

ToolRun run_fem2d(const std::string& dir, const std::string& args) {
  ToolRun r;
  r.status = run_command(tool("fem2d") + " " + args + " >" + dir + "/stdout.txt 2>" + dir + "/stderr.txt");
  r.out = read_file_text(dir + "/stdout.txt");
  r.err = read_file_text(dir + "/stderr.txt");
  return r;
}

TEST(Fem2dStage, SteadyRunWritesSolutionVtuAndSummary) {
  const std::string dir = scratch_dir("fem2d_stage_steady");
  const Grid grid = two_material_grid(16);
  write_grid_file(dir + "/grid.json", grid);
  write_system_file(dir + "/system.json", mixed_system());
  const ToolRun r = run_fem2d(dir, dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json --vtu " + dir +
                                   "/solution.vtu --json --source-scale 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const Solution s = read_solution_file(dir + "/solution.json");
  EXPECT_EQ(s.node_count, grid.nodes.size());
  ASSERT_EQ(s.steps.size(), 1u);
  EXPECT_EQ(s.solver, "fem2d");
  EXPECT_TRUE(fs::file_size(dir + "/solution.vtu") > 1000);
  EXPECT_NE(read_file_text(dir + "/solution.vtu").find("Name=\"temperature\""), std::string::npos);
  const json summary = json::parse(r.out);
  EXPECT_LT(summary["energy_balance"]["relative_imbalance"].get<double>(), 1e-10);
  EXPECT_NEAR(summary["energy_balance"]["sources"].get<double>(), 2 * (10 * 0.5 + 5 * 0.375 * 0.5), 1e-12);
  ASSERT_EQ(summary["materials"].size(), 2u);
  EXPECT_EQ(summary["boundary_groups"].size(), 4u);
  for (const json& m : summary["materials"]) EXPECT_LE(m["T_min"].get<double>(), m["T_max"].get<double>());
}

TEST(Fem2dStage, TransientRunKeepsEveryNthStepAndWritesPvd) {
  const std::string dir = scratch_dir("fem2d_stage_transient");
  write_grid_file(dir + "/grid.json", two_material_grid(8));
  write_system_file(dir + "/system.json", mixed_system());
  const ToolRun r = run_fem2d(dir, dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json --vtu " + dir +
                                   "/solution.vtu --theta 0.5 --dt 0.01 --steps 4 --output-every 2 --initial 0.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const Solution s = read_solution_file(dir + "/solution.json");
  ASSERT_EQ(s.steps.size(), 3u);
  EXPECT_NEAR(s.steps[2].time, 0.04, 1e-14);
  EXPECT_TRUE(fs::exists(dir + "/solution.pvd"));
  EXPECT_TRUE(fs::exists(dir + "/solution-0002.vtu"));
  EXPECT_LT(json::parse(r.out)["energy_balance"]["relative_imbalance"].get<double>(), 1e-10);
  // Restart from the previous solution file.
  const ToolRun again = run_fem2d(dir, dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution2.json --dt 0.01 --steps 1 --initial " +
                                       dir + "/solution.json");
  ASSERT_EQ(again.status, 0) << again.err;
}

// Writes the two files, lets `edit` change their JSON text, runs fem2d and expects exit 1 with a
// message containing `expected`.
void expect_bad_input(const std::string& name, const SystemFile& system, const std::function<void(json&, json&)>& edit,
                      const std::string& expected) {
  const std::string dir = scratch_dir("fem2d_bad_" + name);
  write_grid_file(dir + "/grid.json", two_material_grid(4));
  write_system_file(dir + "/system.json", system);
  json g = json::parse(read_file_text(dir + "/grid.json")), s = json::parse(read_file_text(dir + "/system.json"));
  edit(g, s);
  write_file_atomic(dir + "/grid.json", g.dump());
  write_file_atomic(dir + "/system.json", s.dump());
  const ToolRun r = run_fem2d(dir, dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << "message: " << r.err;
  EXPECT_FALSE(fs::exists(dir + "/solution.json")) << "no output on failure";
}

TEST(Fem2dStage, BadInputIsAClearErrorWithExitStatus1) {
  const auto none = [](json&, json&) {};
  SystemFile missing_material = mixed_system();
  missing_material.materials.pop_back();
  missing_material.sources.pop_back();
  expect_bad_input("missing_material", missing_material, none, "material 2");

  // The grid and the system numbering the materials differently (the grid's 1 is "a", the
  // system's 1 is "b"): joined by id this would solve with swapped properties.
  expect_bad_input("swapped_materials", mixed_system(),
                   [](json&, json& s) { std::swap(s["materials"][0]["name"], s["materials"][1]["name"]); },
                   "disagree on material 1: it is 'a' in ");
  expect_bad_input("renamed_group", mixed_system(),
                   [](json&, json& s) {
                     s["groups"][0]["name"] = "floor";
                     for (json& bc : s["boundary_conditions"])
                       if (bc["group"] == 1) bc["group_name"] = "floor";
                   },
                   "disagree on boundary group 1: it is 'bottom' in ");
  // A steady problem with no Dirichlet or Robin condition and no perfusion: T only up to a constant.
  SystemFile floating = mixed_system();
  floating.boundary_conditions = {neumann(top, constant(0.3))};
  floating.materials[1].omega = 0;
  expect_bad_input("floating", floating, none, "only up to a constant");

  expect_bad_input("k_zero", mixed_system(), [](json&, json& s) { s["materials"][1]["k"] = 0.0; }, "conductivity");
  expect_bad_input("k_negative", mixed_system(), [](json&, json& s) { s["materials"][0]["k"] = -2.0; }, "conductivity");
  expect_bad_input("inverted", mixed_system(), [](json& g, json&) { std::swap(g["triangles"][3][0], g["triangles"][3][1]); },
                   "triangle");
  // A grid that breaks what post_process promises: a duplicated triangle; a Robin edge (group 2,
  // right) that is no triangle's edge, which reached the assembly as "sparsity pattern lacks an entry".
  expect_bad_input("duplicate_triangle", mixed_system(),
                   [](json& g, json&) {
                     g["triangles"].push_back(g["triangles"][5]);
                     g["triangle_material"].push_back(g["triangle_material"][5]);
                     g["triangle_region"].push_back(g["triangle_region"][5]);
                   },
                   "repeats triangles[5]");
  expect_bad_input("edge_not_on_a_triangle", mixed_system(),
                   [](json& g, json&) { g["boundary_edges"].push_back(json::array({0, 24, right})); },
                   "not an edge of any triangle");
  // NaN cannot be written as JSON: the file is edited as text.
  const std::string dir = scratch_dir("fem2d_bad_nan");
  write_grid_file(dir + "/grid.json", two_material_grid(4));
  write_system_file(dir + "/system.json", mixed_system());
  std::string text = read_file_text(dir + "/system.json");
  const auto at = text.find("\"omega\": 1.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "\"omega\": NaN");
  write_file_atomic(dir + "/system.json", text);
  const ToolRun r = run_fem2d(dir, dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("system.json"), std::string::npos) << r.err;
}

// A boundary group without a condition is insulated (zero flux), as formats/system.md says: the
// run succeeds, warns naming the group, and gives the solution of an explicit q = 0 condition.
TEST(Fem2dStage, GroupWithoutConditionIsInsulatedWithAWarning) {
  const std::string dir = scratch_dir("fem2d_insulated");
  write_grid_file(dir + "/grid.json", two_material_grid(8));
  SystemFile implicit = mixed_system();
  implicit.boundary_conditions.pop_back();  // bottom: neumann 0
  write_system_file(dir + "/explicit.json", mixed_system());
  write_system_file(dir + "/implicit.json", implicit);
  const ToolRun a = run_fem2d(dir, dir + "/grid.json " + dir + "/explicit.json -o " + dir + "/explicit-solution.json");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.err.find("insulated"), std::string::npos) << a.err;
  const ToolRun b = run_fem2d(dir, dir + "/grid.json " + dir + "/implicit.json -o " + dir + "/implicit-solution.json");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.err.find("boundary group(s) 1 ('bottom')"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("insulated (zero flux)"), std::string::npos) << b.err;
  const Solution sa = read_solution_file(dir + "/explicit-solution.json");
  const Solution sb = read_solution_file(dir + "/implicit-solution.json");
  ASSERT_EQ(sa.steps.at(0).T.size(), sb.steps.at(0).T.size());
  for (std::size_t i = 0; i < sa.steps[0].T.size(); ++i) EXPECT_NEAR(sa.steps[0].T[i], sb.steps[0].T[i], 1e-12) << i;
}

TEST(Fem2dStage, UnstableExplicitStepIsRefusedWithTheStableBound) {
  const std::string dir = scratch_dir("fem2d_stage_unstable");
  write_grid_file(dir + "/grid.json", two_material_grid(8));
  write_system_file(dir + "/system.json", mixed_system());
  const std::string files = dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json";
  for (const char* theta : {"0", "0.25"}) {
    // About 900 times the stable step of this grid (2.2e-4): the run would reach 1e100 and more.
    const ToolRun r = run_fem2d(dir, files + " --theta " + theta + " --dt 0.2 --steps 50");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("dt = 0.2 is unstable"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("stable bound is dt <= "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/solution.json"));
  }
  // Below the bound the explicit run goes through, and stays within its data's range.
  const ToolRun ok = run_fem2d(dir, files + " --theta 0 --dt 1e-4 --steps 50 --initial 0.5 --json");
  ASSERT_EQ(ok.status, 0) << ok.err;
  const json summary = json::parse(ok.out);  // held: a range-for over a temporary's member dangles
  for (const json& m : summary["materials"]) EXPECT_LT(std::fabs(m["T_max"].get<double>()), 100);
}

TEST(Fem2dStage, TooManyTimeStepsAreRefusedNamingTheCountAndTheOption) {
  const std::string dir = scratch_dir("fem2d_stage_max_steps");
  write_grid_file(dir + "/grid.json", two_material_grid(4));
  write_system_file(dir + "/system.json", mixed_system());
  const std::string files = dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json";
  const ToolRun by_dt = run_fem2d(dir, files + " --dt 1e-7 --end-time 1");
  EXPECT_EQ(by_dt.status, 1) << by_dt.err;
  EXPECT_NE(by_dt.err.find("1e+07 time steps"), std::string::npos) << by_dt.err;
  EXPECT_NE(by_dt.err.find("--max-steps"), std::string::npos) << by_dt.err;
  const ToolRun huge = run_fem2d(dir, files + " --dt 1e-300 --end-time 1");  // 1e300 steps: no int overflow
  EXPECT_EQ(huge.status, 1) << huge.err;
  EXPECT_NE(huge.err.find("1e+300 time steps"), std::string::npos) << huge.err;
  const ToolRun by_steps = run_fem2d(dir, files + " --dt 0.01 --steps 1000000000");
  EXPECT_EQ(by_steps.status, 1) << by_steps.err;
  EXPECT_NE(by_steps.err.find("1e+09 time steps"), std::string::npos) << by_steps.err;
  const ToolRun raised = run_fem2d(dir, files + " --dt 0.01 --steps 20 --max-steps 10");
  EXPECT_EQ(raised.status, 1) << raised.err;
  EXPECT_EQ(run_fem2d(dir, files + " --dt 0.01 --steps 20 --max-steps 20").status, 0);
}

TEST(Fem2dStage, NonFiniteSolutionIsNeverWritten) {
  const std::string dir = scratch_dir("fem2d_stage_non_finite");
  write_grid_file(dir + "/grid.json", two_material_grid(4));
  write_system_file(dir + "/system.json", mixed_system());
  const ToolRun r = run_fem2d(dir, dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json --source-scale 1e308");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("not finite"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/solution.json"));
}

TEST(Fem2dStage, UsageErrorIsExitStatus2) {
  const std::string dir = scratch_dir("fem2d_usage");
  const ToolRun bad_solver = run_fem2d(dir, "a.json b.json -o c.json --solver banded");
  EXPECT_EQ(bad_solver.status, 2);
  // Checked by the parser, as mesh2d's choices are: the message names the option and its choices.
  EXPECT_NE(bad_solver.err.find("--solver: banded not in {auto,direct,amg}"), std::string::npos) << bad_solver.err;
  EXPECT_EQ(run_fem2d(dir, "--no-such-option").status, 2);
}

TEST(Fem2dModel, LibraryRejectsBadProperties) {
  const Grid grid = two_material_grid(4);
  SystemFile s = mixed_system();
  s.materials[0].k[1] = 0.3;  // not symmetric
  EXPECT_THROW(build_heat_model(grid, s, ModelOptions{}), InputError);
  s = mixed_system();
  s.materials[1].omega = -1;
  EXPECT_THROW(build_heat_model(grid, s, ModelOptions{}), InputError);
  s = mixed_system();
  s.boundary_conditions = {neumann(left, constant(0)), neumann(top, constant(0)), neumann(right, constant(0)),
                           neumann(bottom, constant(0))};
  s.materials[1].omega = 0;
  try {
    build_heat_model(grid, s, ModelOptions{});
    ADD_FAILURE() << "a pure Neumann steady problem must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only up to a constant"), std::string::npos) << e.what();
  }
  Grid nan_grid = grid;
  nan_grid.nodes[5].x = std::nan("");
  EXPECT_THROW(build_heat_model(nan_grid, mixed_system(), ModelOptions{}), InputError);
}

// All or nothing (libcommon/output_set.hpp): after a full run, a second run whose solution.vtu is
// blocked by a directory exits 1 naming it, leaves no temporary, and removes the first run's
// solution.json (a new-looking solution beside no VTK file, or an old one, would mislead).
TEST(Fem2dStage, BlockedOutputLeavesNoMixedSet) {
  const std::string dir = scratch_dir("fem2d_blocked_output");
  write_grid_file(dir + "/grid.json", two_material_grid(8));
  write_system_file(dir + "/system.json", mixed_system());
  const std::string args =
      dir + "/grid.json " + dir + "/system.json -o " + dir + "/solution.json --vtu " + dir + "/solution.vtu";
  ASSERT_EQ(run_fem2d(dir, args).status, 0);
  ASSERT_TRUE(fs::is_regular_file(dir + "/solution.json"));
  fs::remove(dir + "/solution.vtu");
  fs::create_directory(dir + "/solution.vtu");
  const ToolRun r = run_fem2d(dir, args + " --source-scale 2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(dir + "/solution.vtu"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/solution.json")) << "the first run's solution is left beside the failure";
  EXPECT_TRUE(fs::is_directory(dir + "/solution.vtu"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

}  // namespace
}  // namespace offsetmesh::fem2d::test
