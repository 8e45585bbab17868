// The adaptive loop through scripts/adapt, as a user runs it: the blade converges in at
// most 4 iterations and its final mesh spreads the temperature change evenly over the elements
// (95th percentile of the per-element dT over its mean), with the paper's fixed boundary
// (--boundary fixed) and with --boundary adaptive (scripts/adapt's default: data_input --density
// re-discretises the original geometry each iteration);
// on the L-shape, --boundary adaptive re-places the boundary nodes and the
// energy-norm error against the exact solution falls well below the first (uniform) iteration's.
#include <gtest/gtest.h>

#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;

namespace {

constexpr int blade_boundary_resolution = 30;  // low resolution: the whole loop runs in a few seconds
constexpr std::size_t max_blade_iterations = 4;  // the blade converges in <= 4 iterations
// dT p95 / mean at boundary resolution 30: the bounds leave room over the measured figures for
// small changes in the meshers (docs/decisions.md#adaptive-loop-bounds).
constexpr double fixed_boundary_p95_over_mean_max = 3.0;
constexpr double adaptive_boundary_p95_over_mean_max = 1.6;

// Runs scripts/adapt into OUT (a scratch folder, emptied first) and returns its report.json.
Json run_adapt(const std::string& input, const std::string& out, const std::string& options) {
  const std::string log = out + ".log";
  const std::string command = "OFFSETMESH_BIN='" + test::bin_dir() + "' python3 '" + test::source_dir() +
                              "/scripts/adapt' '" + input + "' -o '" + out + "' -q " + options;
  EXPECT_EQ(test::run_command(command, log), 0) << read_file_text(log);
  return read_json_file(out + "/report.json");
}

double p95_over_mean(const Json& entry) {
  return entry.at("dT_p95").get<double>() / entry.at("dT_mean").get<double>();
}

std::size_t boundary_points(const std::string& regions_dir) {
  const Json b = read_json_file(regions_dir + "/region-1.boundary.json");
  std::size_t n = 0;
  for (const Json& loop : b.at("loops")) n += loop.at("points").size();
  return n;
}

}  // namespace

TEST(AdaptiveLoop, BladeConvergesWithFixedBoundary) {
  const Json report = run_adapt(test::source_dir() + "/data/blade/problem.json", test::scratch_dir("AdaptiveLoop.BladeFixed"),
                                "--boundary fixed --boundary-resolution " + std::to_string(blade_boundary_resolution));
  EXPECT_EQ(report.at("boundary"), "fixed");
  EXPECT_EQ(report.at("converged"), true);
  const Json& its = report.at("iterations");
  ASSERT_GE(its.size(), 2u);
  EXPECT_LE(its.size(), max_blade_iterations);
  EXPECT_LE(p95_over_mean(its.back()), fixed_boundary_p95_over_mean_max);
  EXPECT_LT(its.back().at("dT_cv").get<double>(), its.front().at("dT_cv").get<double>())
      << "the adapted mesh must spread dT more evenly than the geometry-only one";
}

TEST(AdaptiveLoop, BladeConvergesWithAdaptiveBoundaryAndEvenDt) {
  const Json report = run_adapt(test::source_dir() + "/data/blade/problem.json", test::scratch_dir("AdaptiveLoop.BladeAdaptive"),
                                "--boundary adaptive --boundary-resolution " + std::to_string(blade_boundary_resolution));
  EXPECT_EQ(report.at("converged"), true);
  const Json& its = report.at("iterations");
  ASSERT_GE(its.size(), 2u);
  EXPECT_LE(its.size(), max_blade_iterations);
  EXPECT_LE(p95_over_mean(its.back()), adaptive_boundary_p95_over_mean_max);
  // Near dT* on average: the paper's criterion aims every element at dT* = range / R.
  const double mean = its.back().at("dT_mean").get<double>(), target = its.back().at("dT_target").get<double>();
  EXPECT_GT(mean, 0.5 * target);
  EXPECT_LT(mean, 1.5 * target);
}

TEST(AdaptiveLoop, LShapeAdaptiveBoundaryReducesTheError) {
  const std::string out = test::scratch_dir("AdaptiveLoop.LShape");
  const Json report = run_adapt(test::source_dir() + "/data/lshape/problem.json", out,
                                "--boundary adaptive --boundary-resolution 16 --criterion zz --target-nodes 1000 "
                                "--min-size 1e-6 --norm nodes --max-iterations 3");
  const Json& its = report.at("iterations");
  ASSERT_GE(its.size(), 2u);
  const double first = its.front().at("exact_error").get<double>();
  const double last = its.back().at("exact_error").get<double>();
  EXPECT_LT(last, 0.4 * first) << "zz at ~1000 nodes must beat the 16-segment uniform start by far";
  EXPECT_NE(boundary_points(out + "/iter-2/regions"), boundary_points(out + "/iter-1/regions"))
      << "--boundary adaptive must re-place the boundary nodes";
}
