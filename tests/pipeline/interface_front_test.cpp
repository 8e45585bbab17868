// Every curve follows the density (--boundary adaptive): a steep front crossing an interface between
// two materials of equal k is resolved up to and across the interface, so at about the same node
// count the energy error is within 10% of the same problem without the interface. Before the
// interfaces were re-discretised from the density, the interface kept its 20 geometry-only
// segments, the fine band stopped short of it on both sides and the error was 2x (0.137 against
// 0.069 at ~3,800 nodes, --target-nodes 3000). Small sizes: ~8 s per run on one core.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;

namespace {

constexpr double max_error_ratio = 1.10;  // the property: within 10% of the problem without the interface
constexpr double max_node_ratio = 1.10;   // "at equal nodes": both runs aim at the same count
constexpr const char* options =
    "--criterion zz --target-nodes 1500 --max-iterations 3 --tolerance 0.001 --boundary adaptive";

Json run_adapt(const std::string& input, const std::string& out, const std::string& adapt_options = options) {
  const std::string log = out + ".log";
  const std::string command = "OFFSETMESH_BIN='" + test::bin_dir() + "' python3 '" + test::source_dir() +
                              "/scripts/adapt' '" + input + "' -o '" + out + "' -q --force " + adapt_options;
  EXPECT_EQ(test::run_command(command, log), 0) << read_file_text(log);
  return read_json_file(out + "/report.json");
}

// Edges of the grid used by one triangle that do not lie on the unit square's sides: a
// non-conforming interface (the two regions' nodes not matching) would leave such edges behind.
std::size_t open_edges_inside(const Json& grid) {
  std::map<std::pair<long, long>, int> uses;
  for (const Json& t : grid.at("triangles"))
    for (int k = 0; k < 3; ++k) {
      const long a = t[k].get<long>(), b = t[(k + 1) % 3].get<long>();
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  const Json& nodes = grid.at("nodes");
  auto on_side = [&](long i) {
    const double x = nodes[i][0].get<double>(), y = nodes[i][1].get<double>();
    constexpr double eps = 1e-12;
    return std::fabs(x) < eps || std::fabs(x - 1) < eps || std::fabs(y) < eps || std::fabs(y - 1) < eps;
  };
  std::size_t inside = 0;
  for (const auto& [edge, count] : uses) {
    if (count != 1) continue;
    const double ax = nodes[edge.first][0].get<double>(), bx = nodes[edge.second][0].get<double>();
    const double ay = nodes[edge.first][1].get<double>(), by = nodes[edge.second][1].get<double>();
    const bool same_side = (std::fabs(ax - bx) < 1e-12 && (std::fabs(ax) < 1e-12 || std::fabs(ax - 1) < 1e-12)) ||
                           (std::fabs(ay - by) < 1e-12 && (std::fabs(ay) < 1e-12 || std::fabs(ay - 1) < 1e-12));
    if (!(on_side(edge.first) && on_side(edge.second) && same_side)) ++inside;
  }
  return inside;
}

}  // namespace

TEST(InterfaceFront, ErrorWithTheInterfaceMatchesTheErrorWithout) {
  const std::string dir = test::source_dir() + "/tests/pipeline/front/";
  const std::string out_one = test::scratch_dir("InterfaceFront.OneMaterial");
  const std::string out_two = test::scratch_dir("InterfaceFront.Interface");
  const Json one = run_adapt(dir + "one-material.json", out_one);
  const Json two = run_adapt(dir + "interface.json", out_two);
  const Json& last_one = one.at("iterations").back();
  const Json& last_two = two.at("iterations").back();
  const double n1 = last_one.at("nodes").get<double>(), n2 = last_two.at("nodes").get<double>();
  EXPECT_LE(std::max(n1, n2) / std::min(n1, n2), max_node_ratio) << "nodes " << n1 << " and " << n2;
  const double e1 = last_one.at("exact_error").get<double>(), e2 = last_two.at("exact_error").get<double>();
  EXPECT_LE(e2, max_error_ratio * e1) << "relative energy error " << e2 << " with the interface, " << e1 << " without";

  // The interface follows the density: more interface edges than the geometry-only 20.
  const Json first_stats = read_json_file(out_two + "/iter-1/mesh-stats.json");
  const Json last_stats = read_json_file(out_two + "/mesh-stats.json");
  EXPECT_GT(last_stats.at("interface_edges").get<int>(), first_stats.at("interface_edges").get<int>());
  // Both regions got the same interface nodes: the merged grid is conforming across it.
  EXPECT_EQ(open_edges_inside(read_json_file(out_two + "/grid.json")), 0u);
  EXPECT_EQ(last_stats.at("dropped_nodes").get<int>(), 0);
}

// The anisotropic mode's error target: the metric's scale comes from an error model calibrated on
// the current mesh with each element's own shape (hessian_size.cpp). Calibrated as if the current,
// anisotropic mesh were isotropic, the loop ended at 1.3-1.6 E on the fronts (bench/target_error.py
// --mode aniso); now the true error ends within the band of --target-error.
TEST(InterfaceFront, AnisotropicErrorTargetEndsWithinItsBand) {
  constexpr double target = 0.1;
  const std::string out = test::scratch_dir("InterfaceFront.AnisotropicTarget");
  const Json report = run_adapt(test::source_dir() + "/tests/pipeline/front/one-material.json", out,
                                "--metric anisotropic --target-error 0.1 --max-iterations 6 --boundary-resolution 20");
  const double error = report.at("iterations").back().at("exact_error").get<double>();
  EXPECT_GE(error, 0.85 * target);
  EXPECT_LE(error, 1.15 * target);
  // A metric density was written and read: the last iteration's density has the tensor form.
  const Json density = read_json_file(out + "/iter-5/density.json");
  EXPECT_TRUE(density.contains("metric"));
}
