// Determinism and failure safety. The same input and options give byte-identical grid.json and
// mesh.msh across two runs of scripts/adapt, across its parallel (-j 2) and serial (-j 1) region
// meshing, and when the stages are run one by one. A failing stage leaves no partial output and the
// driver stops at it with its message.
#include <gtest/gtest.h>

#include <filesystem>

#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/stress/stress_check.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

std::string adapt(const std::string& args) {
  return "OFFSETMESH_BIN='" + test::bin_dir() + "' python3 '" + test::source_dir() + "/scripts/adapt' " + args;
}

// A stress domain with at least two material regions and a hole, so that -j 2 meshes in parallel.
stress::StressDomain multi_region_domain() {
  for (std::uint64_t s = 0;; ++s) {
    auto d = stress::make_domain(s);
    if (d.inclusions.size() >= 2 && !d.holes.empty() && d.boundary_resolution <= 35) return d;
  }
}

}  // namespace

TEST(StressDeterminism, AdaptRunsParallelSerialAndStagesAreByteIdentical) {
  const std::string work = test::scratch_dir("StressDeterminism.Adapt");
  const auto domain = multi_region_domain();
  const std::string problem = work + "/problem.json";
  write_file_atomic(problem, domain.problem_json());
  for (const char* run : {"j2-a", "j2-b", "j1"}) {
    const std::string jobs = std::string(run) == "j1" ? "1" : "2";
    const std::string log = work + "/" + run + ".log";
    ASSERT_EQ(test::run_command(adapt("'" + problem + "' -o '" + work + "/" + run + "' -q --exports all -j " + jobs), log), 0)
        << read_file_text(log);
  }
  for (const char* f : {"grid.json", "mesh.msh", "mesh.vtu", "mesh.mesh"}) {
    const std::string a = read_file_text(work + "/j2-a/" + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == read_file_text(work + "/j2-b/" + f)) << f << " differs between two parallel runs";
    EXPECT_TRUE(a == read_file_text(work + "/j1/" + f)) << f << " differs between -j 2 and -j 1";
  }
  // The stages run one by one (serially, by hand) give the same grid as the driver.
  const std::string by_hand = work + "/stages";
  fs::create_directories(by_hand);
  const auto run = stress::run_stages(problem, by_hand, test::bin_dir());
  ASSERT_TRUE(run.ok) << run.failed_stage << ": " << run.message;
  EXPECT_TRUE(read_file_text(by_hand + "/grid.json") == read_file_text(work + "/j2-a/grid.json"))
      << "grid.json from the stages differs from scripts/adapt's";
  EXPECT_TRUE(read_file_text(by_hand + "/mesh.msh") == read_file_text(work + "/j2-a/mesh.msh"));
  // And the result is valid.
  EXPECT_EQ(stress::check_grid(domain, by_hand + "/geometry.json", by_hand + "/grid.json"), "");
}

TEST(StressFailureSafety, EachStageLeavesNoPartialOutput) {
  const std::string w = test::scratch_dir("StressFailureSafety.Stages");
  const auto domain = multi_region_domain();
  write_file_atomic(w + "/problem.json", domain.problem_json());
  ASSERT_TRUE(stress::run_stages(w + "/problem.json", w, test::bin_dir()).ok);
  auto tool = [&](const std::string& name, const std::string& args, const std::string& log) {
    return test::run_command("'" + test::tool(name) + "' " + args, w + "/" + log);
  };
  // pre_process on a truncated geometry file: exit 1 naming the file, no index.
  const std::string geometry = read_file_text(w + "/geometry.json");
  write_file_atomic(w + "/bad/geometry.json", geometry.substr(0, geometry.size() / 2));
  EXPECT_EQ(tool("pre_process", "'" + w + "/bad/geometry.json' -o '" + w + "/bad/regions'", "pre.log"), 1);
  EXPECT_NE(read_file_text(w + "/pre.log").find("geometry.json"), std::string::npos) << read_file_text(w + "/pre.log");
  EXPECT_FALSE(fs::exists(w + "/bad/regions/index.json"));
  // mesh2d on a corrupted boundary: exit 1, the old mesh is not replaced by a partial one.
  const std::string boundary = w + "/regions/region-1.boundary.json";
  const std::string mesh_path = w + "/regions/region-1.mesh.json";
  const std::string good_mesh = read_file_text(mesh_path);
  std::string text = read_file_text(boundary);
  write_file_atomic(w + "/bad/region-1.boundary.json", text.substr(0, text.size() * 2 / 3));
  EXPECT_EQ(tool("mesh2d", "'" + w + "/bad/region-1.boundary.json' -o '" + w + "/bad/region-1.mesh.json'", "mesh2d.log"), 1);
  EXPECT_FALSE(fs::exists(w + "/bad/region-1.mesh.json"));
  EXPECT_EQ(tool("mesh2d", "'" + w + "/bad/region-1.boundary.json' -o '" + mesh_path + "'", "mesh2d-2.log"), 1);
  EXPECT_TRUE(read_file_text(mesh_path) == good_mesh) << "a failed mesh2d touched the existing mesh";
  // post_process with a region mesh missing: exit 1, no grid.json and no mesh.msh in a fresh folder.
  fs::copy(w + "/regions", w + "/bad/regions2", fs::copy_options::recursive);
  fs::remove(w + "/bad/regions2/region-2.mesh.json");
  EXPECT_EQ(tool("post_process", "'" + w + "/bad/regions2/index.json' -o '" + w + "/bad/out' --no-picture", "post.log"), 1);
  EXPECT_NE(read_file_text(w + "/post.log").find("region-2.mesh.json"), std::string::npos) << read_file_text(w + "/post.log");
  EXPECT_FALSE(fs::exists(w + "/bad/out/grid.json"));
  EXPECT_FALSE(fs::exists(w + "/bad/out/mesh.msh"));
  // No temporary files left behind anywhere.
  for (const auto& e : fs::recursive_directory_iterator(w)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(StressFailureSafety, DriverStopsAtTheFirstFailingStageWithItsMessage) {
  const std::string w = test::scratch_dir("StressFailureSafety.Driver");
  // A corrupt geometry: a hole loop that crosses the outer boundary. data_input accepts the
  // entities; pre_process refuses the crossing. The driver must stop there: exit 1, the message,
  // no mesh.msh, no region meshes.
  const Json doc = {{"format", "offsetmesh-problem"},
                    {"version", 1},
                    {"boundary_resolution", 20},
                    {"entities",
                     {{{"name", "outer"}, {"type", "rectangle"}, {"min", {0, 0}}, {"max", {10, 10}}},
                      {{"name", "crossing"}, {"type", "rectangle"}, {"min", {8, 4}}, {"max", {12, 6}}}}},
                    {"holes", {"crossing"}}};
  write_file_atomic(w + "/problem.json", doc.dump());
  const int rc = test::run_command(adapt("'" + w + "/problem.json' -o '" + w + "/out'"), w + "/adapt.log");
  const std::string log = read_file_text(w + "/adapt.log");
  EXPECT_EQ(rc, 1) << log;
  EXPECT_FALSE(fs::exists(w + "/out/mesh.msh")) << log;
  EXPECT_FALSE(fs::exists(w + "/out/report.json"));
  EXPECT_FALSE(fs::exists(w + "/out/iter-1/grid.json"));
  EXPECT_FALSE(fs::exists(w + "/out/iter-1/regions/region-1.mesh.json")) << "the driver went on after the failing stage";
  const bool names_stage = log.find("pre_process") != std::string::npos || log.find("data_input") != std::string::npos;
  EXPECT_TRUE(names_stage) << log;
  EXPECT_TRUE(log.find("cross") != std::string::npos || log.find("intersect") != std::string::npos) << log;
}
