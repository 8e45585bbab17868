// scripts/adapt and Makefile.pipeline as a user meets them: a geometry-only run publishes the
// results and a report.json as formats/report.md says; a failing stage exits 1 with the stage's
// message and leaves no mesh.msh; usage errors exit 2; make rebuilds only what changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "formats/grid_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

std::string small_case() { return test::shared_cases_dir() + "/polygon-archive/mapbox-building.json"; }

std::string adapt(const std::string& args) {
  return "OFFSETMESH_BIN='" + test::bin_dir() + "' python3 '" + test::source_dir() + "/scripts/adapt' " + args;
}

}  // namespace

TEST(AdaptDriver, GeometryOnlyRunPublishesResultsAndReport) {
  const std::string out = test::scratch_dir("AdaptDriver.GeometryOnly");
  const std::string log = out + ".log";
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --boundary-resolution 30"), log), 0)
      << read_file_text(log);
  for (const char* f : {"mesh.msh", "mesh.vtu", "mesh.png", "mesh.mesh", "grid.json", "report.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_TRUE(fs::exists(out + "/iter-1/regions/index.json"));

  const Json report = read_json_file(out + "/report.json");
  EXPECT_EQ(report.at("format"), "offsetmesh-report");
  EXPECT_EQ(report.at("version"), 1);
  EXPECT_EQ(report.at("converged"), true);
  EXPECT_EQ(report.at("physics"), false);
  ASSERT_EQ(report.at("iterations").size(), 1u);
  EXPECT_EQ(report.at("final_iteration"), 1);
  const Json& it = report.at("iterations").at(0);
  const Grid g = read_grid_file(out + "/grid.json");
  EXPECT_EQ(it.at("iteration"), 1);
  EXPECT_EQ(it.at("folder"), "iter-1");
  EXPECT_EQ(it.at("nodes").get<std::size_t>(), g.nodes.size());
  EXPECT_EQ(it.at("triangles").get<std::size_t>(), g.triangles.size());
  EXPECT_GT(it.at("min_angle_deg").get<double>(), 0);
  EXPECT_LE(it.at("min_angle_deg").get<double>(), 60);
  EXPECT_GT(it.at("mean_radius_ratio").get<double>(), 0.5);
  EXPECT_LE(it.at("mean_radius_ratio").get<double>(), 1);
  for (const char* stage : {"data_input", "pre_process", "mesh2d", "post_process"})
    EXPECT_GE(it.at("seconds").at(stage).get<double>(), 0) << stage;
  EXPECT_LE(it.at("bandwidth_after").get<long>(), it.at("bandwidth_before").get<long>());
}

TEST(AdaptDriver, FailingStageExitsOneAndLeavesNoMesh) {
  const std::string out = test::scratch_dir("AdaptDriver.Failing");
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --boundary-resolution 30"), out + ".ok.log"), 0);
  ASSERT_TRUE(fs::exists(out + "/mesh.msh"));
  // A bow tie: its outer contour encloses no area; data_input rejects it.
  const std::string bad = out + ".bowtie.json";
  write_file_atomic(bad, "[[[0,0],[10,10],[10,0],[0,10]]]\n");
  const std::string log = out + ".log";
  EXPECT_EQ(test::run_command(adapt("'" + bad + "' -o '" + out + "'"), log), 1);
  const std::string text = read_file_text(log);
  EXPECT_NE(text.find("data_input"), std::string::npos) << text;
  EXPECT_NE(text.find("bowtie.json"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out + "/mesh.msh")) << "a failed run must not leave a mesh behind";
  EXPECT_FALSE(fs::exists(out + "/report.json"));
}

TEST(AdaptDriver, UsageErrorsExitTwo) {
  const std::string out = test::scratch_dir("AdaptDriver.Usage");
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "'"), out + "/1.log"), 2);  // no -o
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --max-iterations 0"), out + "/2.log"), 2);
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --no-such-option"), out + "/3.log"), 2);
  EXPECT_EQ(test::run_command(adapt("--help"), out + "/4.log"), 0);
  EXPECT_EQ(test::run_command(adapt("'" + out + "/missing.poly' -o '" + out + "/x'"), out + "/5.log"), 1);
}

TEST(MakefilePipeline, BuildsTheGridAndRebuildsOnlyWhatChanged) {
  const std::string w = test::scratch_dir("MakefilePipeline.Rebuild");
  const std::string make = "make --no-print-directory -f '" + test::source_dir() + "/Makefile.pipeline' BIN='" + test::bin_dir() +
                           "' PROBLEM='" + test::shared_cases_dir() + "/triangle-poly/double_hex3.poly' W='" + w + "' BOUNDARY_RESOLUTION=30";
  ASSERT_EQ(test::run_command(make, w + ".1.log"), 0) << read_file_text(w + ".1.log");
  for (const char* f : {"geometry.json", "regions/index.json", "regions/region-1.mesh.json", "grid.json", "mesh.msh", "mesh.png"})
    EXPECT_TRUE(fs::exists(w + "/" + f)) << f;
  // Up to date: make -q (question mode) on the second stage says nothing needs doing.
  EXPECT_EQ(test::run_command(make + " STAGE=2 -q grid", w + ".2.log"), 0) << read_file_text(w + ".2.log");
  const auto grid_time = fs::last_write_time(w + "/grid.json");
  ASSERT_EQ(test::run_command(make, w + ".3.log"), 0);
  EXPECT_EQ(fs::last_write_time(w + "/grid.json"), grid_time) << "an up-to-date grid was rebuilt";
  // A region's boundary changed: its mesh and the grid are out of date, and get rebuilt.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  fs::last_write_time(w + "/regions/region-1.boundary.json", fs::file_time_type::clock::now());
  EXPECT_EQ(test::run_command(make + " STAGE=2 -q grid", w + ".4.log"), 1);
  ASSERT_EQ(test::run_command(make, w + ".5.log"), 0);
  EXPECT_GT(fs::last_write_time(w + "/grid.json"), grid_time);
  EXPECT_EQ(read_file_text(w + ".5.log").find("data_input"), std::string::npos) << "the geometry was rebuilt needlessly";
}
