// scripts/adapt and Makefile.pipeline as a user meets them: a geometry-only run publishes the
// results (the default exports, linked into OUTDIR; --exports all: every file of the earlier
// default) and a report.json as formats/report.md says; a failing stage exits 1 with the stage's
// message and leaves the earlier results as they were; usage errors exit 2; make rebuilds only what changed; a rerun
// resumes from the last good stage (stage stamps by content) and gives the clean run's bytes; the
// resource guards' options are forwarded.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "formats/boundary_file.hpp"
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

bool contains(const std::string& text, const std::string& word) { return text.find(word) != std::string::npos; }

}  // namespace

TEST(AdaptDriver, GeometryOnlyRunPublishesResultsAndReport) {
  const std::string out = test::scratch_dir("AdaptDriver.GeometryOnly");
  const std::string log = out + ".log";
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --boundary-resolution 30"), log), 0)
      << read_file_text(log);
  // The default exports (msh, vtu) and what is always published; the rest only when asked.
  for (const char* f : {"mesh.msh", "mesh.vtu", "grid.json", "mesh-stats.json", "report.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  for (const char* f : {"mesh.png", "mesh.mesh", "mesh.node", "mesh.ele", "mesh.poly"}) {
    EXPECT_FALSE(fs::exists(out + "/" + f)) << f << ": not a default export";
    EXPECT_FALSE(fs::exists(out + "/iter-1/" + f)) << f << ": not a default export";
  }
  EXPECT_TRUE(fs::exists(out + "/iter-1/regions/index.json"));
  // Published by a link, not a copy: the iteration's file and OUTDIR's are one.
  EXPECT_TRUE(fs::equivalent(out + "/mesh.msh", out + "/iter-1/mesh.msh"));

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
  EXPECT_EQ(report.at("outputs"), Json::array({"mesh.msh", "mesh.vtu", "grid.json", "mesh-stats.json", "report.json"}));

  // --exports all: every file of the earlier default, the mesh exports the same bytes.
  const std::string all = test::scratch_dir("AdaptDriver.GeometryOnlyAll");
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + all + "' --boundary-resolution 30 --exports all"), log), 0)
      << read_file_text(log);
  for (const char* f : {"mesh.msh", "mesh.vtu", "mesh.png", "mesh.mesh", "mesh.node", "mesh.ele", "mesh.poly", "grid.json"})
    EXPECT_TRUE(fs::exists(all + "/" + f)) << f << " with --exports all";
  for (const char* f : {"mesh.msh", "mesh.vtu", "grid.json"})
    EXPECT_TRUE(read_file_text(all + "/" + f) == read_file_text(out + "/" + f)) << f << " differs with --exports all";
  // Back to one export in that folder: what is no longer asked for goes, from OUTDIR and the iteration.
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + all + "' --boundary-resolution 30 --exports vtu"), log), 0)
      << read_file_text(log);
  EXPECT_TRUE(fs::exists(all + "/mesh.vtu"));
  for (const char* f : {"mesh.msh", "mesh.png", "mesh.mesh", "mesh.node"}) {
    EXPECT_FALSE(fs::exists(all + "/" + f)) << f << " left from --exports all";
    EXPECT_FALSE(fs::exists(all + "/iter-1/" + f)) << f << " left from --exports all";
  }
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + all + "' --exports msh,stl"), log), 2);
  EXPECT_TRUE(contains(read_file_text(log), "'stl'")) << read_file_text(log);
}

// A failing stage exits 1 with its message; the earlier run's published results are left as
// they were (the report beside them still describes them), and nothing of the failed run is published.
TEST(AdaptDriver, FailingStageExitsOneAndKeepsTheEarlierResults) {
  const std::string out = test::scratch_dir("AdaptDriver.Failing");
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --boundary-resolution 30"), out + ".ok.log"), 0);
  ASSERT_TRUE(fs::exists(out + "/mesh.msh"));
  const std::string mesh = read_file_text(out + "/mesh.msh"), report = read_file_text(out + "/report.json");
  // A bow tie: its outer contour encloses no area; data_input rejects it.
  const std::string bad = out + ".bowtie.json";
  write_file_atomic(bad, "[[[0,0],[10,10],[10,0],[0,10]]]\n");
  const std::string log = out + ".log";
  EXPECT_EQ(test::run_command(adapt("'" + bad + "' -o '" + out + "'"), log), 1);
  const std::string text = read_file_text(log);
  EXPECT_NE(text.find("data_input"), std::string::npos) << text;
  EXPECT_NE(text.find("bowtie.json"), std::string::npos) << text;
  EXPECT_TRUE(read_file_text(out + "/mesh.msh") == mesh) << "a failed run changed the earlier mesh";
  EXPECT_TRUE(read_file_text(out + "/report.json") == report);
  // A fresh folder: a failed run publishes nothing.
  const std::string fresh = test::scratch_dir("AdaptDriver.FailingFresh");
  EXPECT_EQ(test::run_command(adapt("'" + bad + "' -o '" + fresh + "'"), fresh + ".log"), 1);
  EXPECT_FALSE(fs::exists(fresh + "/mesh.msh"));
  EXPECT_FALSE(fs::exists(fresh + "/report.json"));
}

TEST(AdaptDriver, UsageErrorsExitTwo) {
  const std::string out = test::scratch_dir("AdaptDriver.Usage");
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "'"), out + "/1.log"), 2);  // no -o
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --max-iterations 0"), out + "/2.log"), 2);
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "' --no-such-option"), out + "/3.log"), 2);
  EXPECT_EQ(test::run_command(adapt("--help"), out + "/4.log"), 0);
  EXPECT_EQ(test::run_command(adapt("'" + out + "/missing.poly' -o '" + out + "/x'"), out + "/5.log"), 1);
}

// Make semantics by content: run; a broken option of a later stage (mesh2d's size expression)
// fails at mesh2d with its message after skipping the good geometry stages, and leaves nothing of
// mesh2d or after it in the iteration (the published results stay the first run's); fixed, the rerun skips data_input and pre_process and gives the bytes of a
// clean run; a third run skips everything; a tampered intermediate file is rebuilt by its stage
// only (what follows sees the same content and stays skipped); --force redoes everything.
TEST(AdaptDriver, RerunAfterAFixResumesFromTheLastGoodStage) {
  const std::string out = test::scratch_dir("AdaptDriver.Resume");
  const std::string clean = test::scratch_dir("AdaptDriver.ResumeClean");
  const std::string base = "'" + small_case() + "' --boundary-resolution 30 -o ";
  ASSERT_EQ(test::run_command(adapt(base + "'" + out + "'"), out + ".1.log"), 0) << read_file_text(out + ".1.log");
  const auto geometry_time = fs::last_write_time(out + "/iter-1/geometry.json");
  const auto boundary_time = fs::last_write_time(out + "/iter-1/regions/region-1.boundary.json");
  const std::string first_report = read_file_text(out + "/report.json");

  EXPECT_EQ(test::run_command(adapt(base + "'" + out + "' --size-expr '1*'"), out + ".2.log"), 1);
  std::string log = read_file_text(out + ".2.log");
  EXPECT_TRUE(contains(log, "data_input: up to date, skipped")) << log;
  EXPECT_TRUE(contains(log, "pre_process: up to date, skipped")) << log;
  EXPECT_TRUE(contains(log, "mesh2d (region 1")) << log;
  EXPECT_TRUE(contains(log, "size expression")) << log;
  EXPECT_FALSE(contains(log, "post_process")) << "the driver went past the failing stage: " << log;
  for (const char* f : {"iter-1/regions/region-1.mesh.json", "iter-1/grid.json", "iter-1/mesh.msh"})
    EXPECT_FALSE(fs::exists(out + "/" + f)) << f << " left behind by the failed run";
  EXPECT_TRUE(read_file_text(out + "/report.json") == first_report) << "the failed run changed the published report";

  ASSERT_EQ(test::run_command(adapt(base + "'" + out + "' --size-expr 1"), out + ".3.log"), 0) << read_file_text(out + ".3.log");
  log = read_file_text(out + ".3.log");
  EXPECT_TRUE(contains(log, "data_input: up to date, skipped")) << log;
  EXPECT_TRUE(contains(log, "pre_process: up to date, skipped")) << log;
  EXPECT_FALSE(contains(log, "mesh2d (region 1, domain): up to date")) << log;
  EXPECT_EQ(fs::last_write_time(out + "/iter-1/geometry.json"), geometry_time) << "data_input was rerun";
  EXPECT_EQ(fs::last_write_time(out + "/iter-1/regions/region-1.boundary.json"), boundary_time) << "pre_process was rerun";
  const Json report = read_json_file(out + "/report.json");
  EXPECT_EQ(report.at("iterations").at(0).at("skipped"), Json::array({"data_input", "pre_process"}));

  ASSERT_EQ(test::run_command(adapt(base + "'" + clean + "' --size-expr 1"), clean + ".log"), 0);
  for (const char* f : {"grid.json", "mesh.msh", "mesh.vtu", "mesh-stats.json"})
    EXPECT_TRUE(read_file_text(out + "/" + f) == read_file_text(clean + "/" + f)) << f << " differs from a clean run's";

  const auto grid_time = fs::last_write_time(out + "/iter-1/grid.json");
  ASSERT_EQ(test::run_command(adapt(base + "'" + out + "' --size-expr 1 -v"), out + ".4.log"), 0);
  log = read_file_text(out + ".4.log");
  for (const char* stage : {"data_input: up to date", "pre_process: up to date", "mesh2d (region 1, domain): up to date",
                            "post_process: up to date"})
    EXPECT_TRUE(contains(log, stage)) << stage << " in: " << log;
  EXPECT_EQ(fs::last_write_time(out + "/iter-1/grid.json"), grid_time);
  EXPECT_TRUE(read_file_text(out + "/mesh.msh") == read_file_text(clean + "/mesh.msh"));

  write_file_atomic(out + "/iter-1/regions/region-1.boundary.json", "tampered\n");
  ASSERT_EQ(test::run_command(adapt(base + "'" + out + "' --size-expr 1"), out + ".5.log"), 0) << read_file_text(out + ".5.log");
  log = read_file_text(out + ".5.log");
  EXPECT_TRUE(contains(log, "data_input: up to date")) << log;
  EXPECT_FALSE(contains(log, "pre_process: up to date")) << "a changed output must be rebuilt: " << log;
  EXPECT_TRUE(contains(log, "mesh2d (region 1, domain): up to date")) << log;
  EXPECT_TRUE(read_file_text(out + "/mesh.msh") == read_file_text(clean + "/mesh.msh"));

  ASSERT_EQ(test::run_command(adapt(base + "'" + out + "' --size-expr 1 --force"), out + ".6.log"), 0);
  EXPECT_FALSE(contains(read_file_text(out + ".6.log"), "up to date")) << read_file_text(out + ".6.log");
  EXPECT_TRUE(read_file_text(out + "/mesh.msh") == read_file_text(clean + "/mesh.msh"));
}

// Resource guards through the driver: --max-boundary-nodes reaches data_input, --max-nodes
// mesh2d; each refusal names the estimate and the option, and leaves no mesh.
TEST(AdaptDriver, ResourceGuardsAreForwarded) {
  const std::string out = test::scratch_dir("AdaptDriver.Guards");
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "/a' --max-boundary-nodes 20"), out + "/a.log"), 1);
  std::string log = read_file_text(out + "/a.log");
  EXPECT_TRUE(contains(log, "data_input failed")) << log;
  EXPECT_TRUE(contains(log, "boundary points, more than the limit of 20")) << log;
  EXPECT_TRUE(contains(log, "--max-boundary-nodes")) << log;
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "/b' --max-nodes 50"), out + "/b.log"), 1);
  log = read_file_text(out + "/b.log");
  EXPECT_TRUE(contains(log, "mesh2d (region 1")) << log;
  EXPECT_TRUE(contains(log, "above --max-nodes 50")) << log;
  EXPECT_FALSE(fs::exists(out + "/b/mesh.msh"));
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "/c' --max-nodes 0"), out + "/c.log"), 2);
}

// A physics resolution that asks for a huge density: assess clamps h to --min-size (default
// extent/1000); with the floor lowered to 1e-7 the next iteration's mesh2d refuses the density
// with its estimate (about 1.3e12 nodes on the L-shape). The good first iteration stays, nothing is
// published.
TEST(AdaptDriver, HugePhysicsDensityIsRefusedWithTheEstimate) {
  const std::string out = test::scratch_dir("AdaptDriver.HugeDensity");
  const std::string problem = test::source_dir() + "/data/lshape/problem.json";
  EXPECT_EQ(test::run_command(adapt("'" + problem + "' -o '" + out + "' --physics-resolution 1000000 --min-size 1e-7 --max-iterations 3"),
                              out + ".log"),
            1);
  const std::string log = read_file_text(out + ".log");
  EXPECT_TRUE(contains(log, "iteration 1: assess says not converged")) << log;
  EXPECT_TRUE(contains(log, "mesh2d (region 1")) << log;
  EXPECT_TRUE(contains(log, "the size field asks for about")) << log;
  EXPECT_TRUE(contains(log, "above --max-nodes 2e+07")) << log;
  EXPECT_TRUE(fs::exists(out + "/iter-1/grid.json"));
  EXPECT_FALSE(fs::exists(out + "/iter-2/regions/region-1.mesh.json"));
  EXPECT_FALSE(fs::exists(out + "/mesh.msh"));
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

TEST(MakefilePipeline, NextIterationWithTheBoundaryAdaptive) {
  // One iteration with physics (make solve), then the next by hand as scripts/adapt's default
  // --boundary adaptive runs it: data_input re-discretises the geometry to the density
  // (BOUNDARY_DENSITY) and mesh2d meshes to it (DENSITY). The new boundary is finer where the
  // density asks (the blade's coolant holes), and the grid is built on it.
  const std::string base = test::scratch_dir("MakefilePipeline.BoundaryAdaptive");
  const std::string w1 = base + "/iter-1", w2 = base + "/iter-2";
  const std::string make = "make --no-print-directory -f '" + test::source_dir() + "/Makefile.pipeline' BIN='" + test::bin_dir() +
                           "' PROBLEM='" + test::source_dir() + "/data/blade/problem.json' BOUNDARY_RESOLUTION=30";
  ASSERT_EQ(test::run_command(make + " W='" + w1 + "' solve", base + ".1.log"), 0) << read_file_text(base + ".1.log");
  ASSERT_TRUE(fs::exists(w1 + "/density.json"));
  const std::string density = w1 + "/density.json";
  ASSERT_EQ(test::run_command(make + " W='" + w2 + "' DENSITY='" + density + "' BOUNDARY_DENSITY='" + density + "'", base + ".2.log"), 0)
      << read_file_text(base + ".2.log");
  ASSERT_TRUE(fs::exists(w2 + "/grid.json"));
  const auto boundary_points = [](const std::string& w) {
    const BoundaryFile b = read_boundary_file(w + "/regions/region-1.boundary.json");
    std::size_t n = 0;
    for (const BoundaryLoop& l : b.loops) n += l.points.size();
    return n;
  };
  EXPECT_GT(boundary_points(w2), boundary_points(w1) + 10) << "BOUNDARY_DENSITY did not refine the boundary";
  EXPECT_NE(read_file_text(base + ".2.log").find("--density"), std::string::npos);
}

TEST(AdaptDriver, MetricAnisotropicReachesMeshTwoDAndTheDefaultPassesNothing) {
  // --metric anisotropic is forwarded to mesh2d (and, with a density, to data_input and assess);
  // the isotropic default adds nothing to any stage's command line.
  const std::string out = test::scratch_dir("AdaptDriver.Metric");
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "/aniso' --boundary-resolution 30 --metric anisotropic -v"),
                              out + "/aniso.log"),
            0)
      << read_file_text(out + "/aniso.log");
  const std::string aniso = read_file_text(out + "/aniso.log");
  EXPECT_TRUE(contains(aniso, "--metric anisotropic")) << aniso;
  EXPECT_TRUE(contains(aniso, "in the metric:")) << aniso;
  EXPECT_TRUE(fs::exists(out + "/aniso/grid.json"));
  ASSERT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "/iso' --boundary-resolution 30 -v"), out + "/iso.log"), 0);
  EXPECT_FALSE(contains(read_file_text(out + "/iso.log"), "--metric")) << read_file_text(out + "/iso.log");
  EXPECT_EQ(test::run_command(adapt("'" + small_case() + "' -o '" + out + "/x' --metric sideways"), out + "/x.log"), 2);
}
