// The paper's second example end to end at low boundary resolution: scripts/adapt runs
// mesh2d -> post_process -> fem2d -> assess on data/blade until assess says converged. The loop
// must converge within 4 iterations and leave a mesh on which the temperature change per element
// is near the target dT* = (1.0 - 0.2) / 8 = 0.1 and more even than on the geometry-only mesh.
#include <gtest/gtest.h>

#include <fstream>

#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::assess {
namespace {

using offsetmesh::test::bin_dir;
using offsetmesh::test::run_command;
using offsetmesh::test::scratch_dir;
using offsetmesh::test::source_dir;

TEST(BladeLoop, ConvergesWithinFourIterationsAndEvensOutTheTemperatureChangePerElement) {
  const std::string out = scratch_dir("assess_blade_loop");
  const std::string command = "OFFSETMESH_BIN='" + bin_dir() + "' '" + source_dir() + "/scripts/adapt' '" +
                              source_dir() + "/data/blade/problem.json' -o '" + out +
                              "/run' --boundary-resolution 30 --max-iterations 4 -q";
  ASSERT_EQ(run_command(command, out + "/adapt.log"), 0) << "see " << out << "/adapt.log";
  const Json report = read_json_file(out + "/run/report.json");
  ASSERT_TRUE(report.at("converged").get<bool>());
  const Json& iterations = report.at("iterations");
  ASSERT_GE(iterations.size(), 2u);  // the geometry-only mesh is never the answer for physics
  ASSERT_LE(iterations.size(), 4u);
  const Json& first = iterations.front();
  const Json& last = iterations.back();
  const double target = 0.8 / 8;
  EXPECT_NEAR(last.at("dT_target").get<double>(), target, 1e-9);
  // The adapted mesh: mean change per element near dT*, a tighter spread than geometry-only.
  EXPECT_GT(last.at("dT_mean").get<double>(), 0.7 * target);
  EXPECT_LT(last.at("dT_mean").get<double>(), 1.4 * target);
  const double first_ratio = first.at("dT_p95").get<double>() / first.at("dT_mean").get<double>();
  const double last_ratio = last.at("dT_p95").get<double>() / last.at("dT_mean").get<double>();
  EXPECT_LT(last_ratio, first_ratio);
  // At this boundary resolution the elements on the fixed, coarse hole boundaries keep the 95th
  // percentile near 3 x the mean (about 2.4 at the example's resolution 45); see the README.
  EXPECT_LT(last_ratio, 3.2);
  EXPECT_LT(last.at("dT_cv").get<double>(), 0.85 * first.at("dT_cv").get<double>());
  EXPECT_GT(last.at("nodes").get<int>(), first.at("nodes").get<int>());  // refined: "insufficient virtually everywhere"
}

}  // namespace
}  // namespace offsetmesh::assess
