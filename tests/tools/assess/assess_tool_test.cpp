// The assess executable end to end on files written by the format writers: the density file, the
// two pictures (real PNGs, not blank), the JSON line, and the exit status of each outcome.
#include <cairo.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "formats/density_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "formats/grid_file.hpp"
#include "formats/solution_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/assess/structured_grid.hpp"
#include "tools/assess/assessment.hpp"
#include "tools/assess/grid_fields.hpp"

namespace offsetmesh::assess {
namespace {

namespace fs = std::filesystem;
using offsetmesh::test::run_command;
using offsetmesh::test::scratch_dir;
using offsetmesh::test::tool;

struct PngSummary {
  int width = 0, height = 0;
  std::size_t colours = 0;
};

PngSummary summarize_png(const std::string& path) {
  PngSummary s;
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    return s;
  }
  cairo_surface_flush(surface);
  s.width = cairo_image_surface_get_width(surface);
  s.height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < s.height; y += 3)
    for (int x = 0; x < s.width; x += 3) colours.insert(*reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x));
  s.colours = colours.size();
  cairo_surface_destroy(surface);
  return s;
}

// A 2 x 1 plate of two materials with T = 100 on the left, 0 on the right, steeper near x = 0
// (T = 100 (1 - sqrt(x / 2))), solved "exactly" at the nodes.
struct Case {
  std::string dir, grid, solution, system;
};

Case write_case(const std::string& name) {
  Case c;
  c.dir = scratch_dir(name);
  Grid grid = test::structured_grid(24, 12, 2.0, 1.0, 0.0, 0.0, true);
  grid.materials = {{1, "left"}, {2, "right"}};
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    double cx = 0;
    for (int v : grid.triangles[k]) cx += grid.nodes[v].x / 3;
    grid.triangle_material[k] = cx < 1.0 ? 1 : 2;
  }
  Solution solution;
  solution.node_count = grid.nodes.size();
  solution.grid = "grid.json";
  solution.solver = "test";
  SolutionStep step;
  step.T = test::nodal_values(grid, [](double x, double) { return 100.0 * (1.0 - std::sqrt(x / 2.0)); });
  step.grad = recovered_gradients(grid, step.T);
  solution.steps.push_back(step);
  SystemFile system;
  system.materials = {MaterialProps{}, MaterialProps{}};
  system.materials[0].id = 1;
  system.materials[0].name = "left";
  system.materials[1].id = 2;
  system.materials[1].name = "right";
  system.groups = {{1, "outer"}};
  system.physics_resolution = 10;
  c.grid = c.dir + "/grid.json";
  c.solution = c.dir + "/solution.json";
  c.system = c.dir + "/system.json";
  write_grid_file(c.grid, grid);
  write_solution_file(c.solution, solution);
  write_system_file(c.system, system);
  return c;
}

std::string inputs(const Case& c) { return tool("assess") + " " + c.grid + " " + c.solution + " " + c.system; }

Json last_json_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line[0] == '{') last = line;
  return Json::parse(last);
}

TEST(AssessTool, FirstIterationWritesDensityAndPicturesAndIsNotConverged) {
  const Case c = write_case("assess_first_iteration");
  const std::string out = c.dir + "/W";
  ASSERT_EQ(run_command(inputs(c) + " -o " + out + " -q > " + c.dir + "/line.json"), 0);  // ran: not converged is a verdict, not a failure
  const Json line = last_json_line(c.dir + "/line.json");
  EXPECT_FALSE(line["converged"].get<bool>());
  EXPECT_TRUE(line["size_change"].is_null());
  EXPECT_EQ(line["criterion"], "gradient");
  EXPECT_EQ(line["nodes"].get<int>(), 25 * 13);
  EXPECT_DOUBLE_EQ(line["dT_target"].get<double>(), 10.0);
  EXPECT_GT(line["dT_p95"].get<double>(), line["dT_mean"].get<double>());  // uneven on a uniform mesh
  const DensityField density = read_density_file(out + "/density.json");
  ASSERT_EQ(density.h.size(), 25u * 13u);
  // Steep near x = 0: smaller sizes on the left than on the right.
  EXPECT_LT(density.h[0], 0.5 * density.h[24]);
  for (const char* picture : {"contours.png", "density.png"}) {
    const PngSummary png = summarize_png(out + "/" + picture);
    EXPECT_EQ(png.width, 1200) << picture;
    EXPECT_GT(png.height, 300) << picture;
    EXPECT_LT(png.height, 1200) << picture;  // keeps the 2:1 aspect, give or take title and margins
    EXPECT_GT(png.colours, 8u) << picture;
  }
}

TEST(AssessTool, SameSolutionAgainstItsOwnDensityHasConverged) {
  const Case c = write_case("assess_converged");
  ASSERT_EQ(run_command(inputs(c) + " -o " + c.dir + "/A -q > /dev/null"), 0);
  ASSERT_EQ(run_command(inputs(c) + " -o " + c.dir + "/B -q --previous " + c.dir + "/A/density.json > " + c.dir +
                        "/line.json"),
            0);
  const Json line = last_json_line(c.dir + "/line.json");
  EXPECT_TRUE(line["converged"].get<bool>());
  EXPECT_NEAR(line["size_change"].get<double>(), 0.0, 1e-12);
  // A much finer resolution moves the size by far more than the tolerance: not converged.
  ASSERT_EQ(run_command(inputs(c) + " -o " + c.dir + "/C -q --physics-resolution 40 --previous " + c.dir +
                        "/A/density.json > " + c.dir + "/line2.json"),
            0);
  EXPECT_FALSE(last_json_line(c.dir + "/line2.json")["converged"].get<bool>());
  EXPECT_GT(last_json_line(c.dir + "/line2.json")["size_change"].get<double>(), 0.5);
}

TEST(AssessTool, ZzCriterionAndExitStatusForUsageAndBadInput) {
  const Case c = write_case("assess_zz_and_errors");
  ASSERT_EQ(run_command(inputs(c) + " -o " + c.dir + "/Z -q --criterion zz --target-nodes 2000 > " + c.dir +
                        "/line.json"),
            0);
  const Json line = last_json_line(c.dir + "/line.json");
  EXPECT_EQ(line["criterion"], "zz");
  EXPECT_GT(line["error_estimate"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(c.dir + "/Z/density.json"));

  // Usage: unknown criterion, both targets, missing -o.
  EXPECT_EQ(run_command(inputs(c) + " -o " + c.dir + "/U --criterion magic", c.dir + "/u1.log"), 2);
  EXPECT_EQ(run_command(inputs(c) + " -o " + c.dir + "/U --target-nodes 5 --target-error 0.1", c.dir + "/u2.log"), 2);
  EXPECT_EQ(run_command(inputs(c), c.dir + "/u3.log"), 2);
  // Bad input: a solution of another grid. The message names the file and the mismatch; no output.
  Solution wrong;
  wrong.node_count = 4;
  wrong.steps.push_back({0.0, {0, 1, 2, 3}, {{0, 0}, {0, 0}, {0, 0}, {0, 0}}});
  write_solution_file(c.dir + "/wrong.json", wrong);
  EXPECT_EQ(run_command(tool("assess") + " " + c.grid + " " + c.dir + "/wrong.json " + c.system + " -o " + c.dir + "/E",
                        c.dir + "/e.log"),
            1);
  std::stringstream log;
  log << std::ifstream(c.dir + "/e.log").rdbuf();
  EXPECT_NE(log.str().find("wrong.json"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("nodes"), std::string::npos) << log.str();
  EXPECT_FALSE(fs::exists(c.dir + "/E/density.json"));
}

// All or nothing (libcommon/output_set.hpp): after a full run, a second run whose density.png is
// blocked by a directory exits 1 naming it, leaves no temporary and none of the first run's
// density.json and contours.png (scripts/adapt's next mesh would follow a stale density).
TEST(AssessTool, BlockedOutputLeavesNoMixedSet) {
  const Case c = write_case("assess_blocked_output");
  const std::string out = c.dir + "/W";
  ASSERT_EQ(run_command(inputs(c) + " -o " + out + " -q > /dev/null"), 0);
  for (const char* f : {"density.json", "contours.png", "density.png"}) ASSERT_TRUE(fs::is_regular_file(out + "/" + f)) << f;
  fs::remove(out + "/density.png");
  fs::create_directory(out + "/density.png");
  EXPECT_EQ(run_command(inputs(c) + " -o " + out + " -q --physics-resolution 20", c.dir + "/blocked.log"), 1);
  const std::string log = read_file_text(c.dir + "/blocked.log");
  EXPECT_NE(log.find(out + "/density.png"), std::string::npos) << log;
  EXPECT_EQ(log.find("\"converged\""), std::string::npos) << "no result line after a failure: " << log;
  for (const char* f : {"density.json", "contours.png"}) EXPECT_FALSE(fs::exists(out + "/" + f)) << f;
  EXPECT_TRUE(fs::is_directory(out + "/density.png"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// --metric anisotropic writes the tensor form, which the formats reader takes back with the same
// metric as the computation and its isotropic view h = the shortest spacing; a second iteration
// compares both spacings. Bad targets: an unreachable node count (1e12 at the default minimum size)
// and an error target <= 0 name the option and write nothing.
TEST(AssessTool, AnisotropicMetricRoundTripAndBadTargets) {
  const Case c = write_case("assess_anisotropic");
  const std::string out = c.dir + "/A";
  ASSERT_EQ(run_command(inputs(c) + " -o " + out + " -q --no-pictures --metric anisotropic --target-nodes 800 > " +
                        c.dir + "/line.json"),
            0);
  const Json line = last_json_line(c.dir + "/line.json");
  EXPECT_EQ(line["criterion"], "hessian");
  EXPECT_EQ(line["metric"], "anisotropic");
  EXPECT_GT(line["anisotropy_max"].get<double>(), 2.0);  // T varies along x only
  EXPECT_LE(line["anisotropy_max"].get<double>(), 100.0 * (1 + 1e-9));
  const DensityField density = read_density_file(out + "/density.json");
  ASSERT_TRUE(density.anisotropic());
  ASSERT_EQ(density.metric.size(), 25u * 13u);

  const AssessResult computed = assess_solution(read_grid_file(c.grid), read_solution_file(c.solution),
                                                read_system_file(c.system), std::nullopt, [] {
                                                  AssessOptions o;
                                                  o.criterion = Criterion::hessian;
                                                  o.metric = MetricForm::anisotropic;
                                                  o.target_nodes = 800;
                                                  return o;
                                                }());
  ASSERT_EQ(computed.density.metric.size(), density.metric.size());
  for (std::size_t i = 0; i < density.metric.size(); ++i) {
    const Metric &a = density.metric[i], &b = computed.density.metric[i];
    const double scale = std::fabs(b.m11) + std::fabs(b.m22);
    EXPECT_NEAR(a.m11, b.m11, 1e-12 * scale) << "node " << i;
    EXPECT_NEAR(a.m12, b.m12, 1e-12 * scale) << "node " << i;
    EXPECT_NEAR(a.m22, b.m22, 1e-12 * scale) << "node " << i;
    EXPECT_NEAR(density.h[i], shortest_spacing(b), 1e-12 * density.h[i]) << "node " << i;
  }

  ASSERT_EQ(run_command(inputs(c) + " -o " + c.dir + "/B -q --no-pictures --metric anisotropic --target-nodes 800 --previous " +
                        out + "/density.json > " + c.dir + "/line2.json"),
            0);
  const Json second = last_json_line(c.dir + "/line2.json");
  EXPECT_NEAR(second["size_change"].get<double>(), 0.0, 1e-9);  // the same solution: the same metric
  EXPECT_TRUE(second["converged"].get<bool>());

  // The default stays the scalar form.
  ASSERT_EQ(run_command(inputs(c) + " -o " + c.dir + "/S -q --no-pictures --criterion hessian > " + c.dir + "/line3.json"), 0);
  EXPECT_FALSE(read_density_file(c.dir + "/S/density.json").anisotropic());
  EXPECT_FALSE(last_json_line(c.dir + "/line3.json").contains("metric"));

  EXPECT_EQ(run_command(inputs(c) + " -o " + c.dir + "/N --metric anisotropic --target-nodes 1000000000000", c.dir + "/n.log"), 1);
  const std::string nodes_log = read_file_text(c.dir + "/n.log");
  EXPECT_NE(nodes_log.find("--target-nodes"), std::string::npos) << nodes_log;
  EXPECT_NE(nodes_log.find("solution.json"), std::string::npos) << nodes_log;
  EXPECT_FALSE(fs::exists(c.dir + "/N/density.json"));
  for (const char* bad : {"0", "-0.1"}) {
    EXPECT_EQ(run_command(inputs(c) + " -o " + c.dir + "/E --metric anisotropic --target-error " + bad, c.dir + "/e.log"), 2);
    const std::string error_log = read_file_text(c.dir + "/e.log");
    EXPECT_NE(error_log.find("--target-error"), std::string::npos) << error_log;
    EXPECT_FALSE(fs::exists(c.dir + "/E/density.json"));
  }
  EXPECT_EQ(run_command(inputs(c) + " -o " + c.dir + "/U --max-anisotropy 5", c.dir + "/u1.log"), 2);
  EXPECT_EQ(run_command(inputs(c) + " -o " + c.dir + "/U --metric anisotropic --criterion zz", c.dir + "/u2.log"), 2);
}

}  // namespace
}  // namespace offsetmesh::assess
