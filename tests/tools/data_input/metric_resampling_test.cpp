// data_input --density with a tensor density: under --metric anisotropic each curve is spaced at
// the metric's spacing along it (the top and bottom sides of a square coarse where the metric asks
// for long edges along x, the left and right sides fine where it asks for short edges along y);
// under the isotropic default at the metric's shortest spacing on every side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "formats/density_file.hpp"
#include "formats/geometry_file.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;

namespace {

// The metric h_x = 0.1, h_y = 0.01 everywhere, on a 100 x 100 grid of the unit square (the
// spacing function grades away from its samples: they must lie about a spacing apart).
DensityField stretched_density() {
  DensityField d;
  const int n = 100;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      d.nodes.push_back({static_cast<double>(i) / n, static_cast<double>(j) / n});
      d.metric.push_back({1 / (0.1 * 0.1), 0, 1 / (0.01 * 0.01)});
      d.h.push_back(0.01);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      d.triangles.push_back({a, a + 1, a + n + 2});
      d.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  return d;
}

struct SideCounts {
  int top = 0, left = 0;  // points strictly inside the side
  double left_max_gap = 0;
};

SideCounts side_counts(const GeometryFile& g) {
  SideCounts c;
  std::vector<double> left{0.0, 1.0};
  for (const Vec2& p : g.points) {
    const bool corner = (p.x == 0 || p.x == 1) && (p.y == 0 || p.y == 1);
    if (corner) continue;
    if (p.y == 1) ++c.top;
    if (p.x == 0) {
      ++c.left;
      left.push_back(p.y);
    }
  }
  std::sort(left.begin(), left.end());
  for (std::size_t i = 0; i + 1 < left.size(); ++i) c.left_max_gap = std::max(c.left_max_gap, left[i + 1] - left[i]);
  return c;
}

SideCounts run_data_input(const std::string& dir, const std::string& metric_mode) {
  const std::string out = dir + "/" + metric_mode;
  const int rc = test::run_command(test::tool("data_input") + " " + dir + "/problem.json -o " + out + " --density " + dir +
                                       "/metric.json --metric " + metric_mode,
                                   dir + "/log-" + metric_mode + ".txt");
  EXPECT_EQ(rc, 0);
  return side_counts(read_geometry_file(out + "/geometry.json"));
}

}  // namespace

TEST(MetricResampling, CurvesAreSpacedByTheMetricAlongThem) {
  const std::string dir = test::scratch_dir("data_input_metric_resampling");
  write_density_file(dir + "/metric.json", stretched_density());
  std::ofstream(dir + "/problem.json")
      << R"({"format": "offsetmesh-problem", "version": 1, "units": "1", "boundary_resolution": 10,
            "physics_resolution": 0, "materials": {"unit": {"k": 1.0}}, "time": {"mode": "steady"},
            "entities": [{"name": "outline", "type": "polyline", "closed": true, "group": "boundary",
                          "points": [[0, 0], [1, 0], [1, 1], [0, 1]]}]})";
  const SideCounts aniso = run_data_input(dir, "anisotropic"), iso = run_data_input(dir, "isotropic");
  // Along y the metric asks for 0.01 in both modes (the samples' grading adds up to 25%).
  EXPECT_LE(aniso.left_max_gap, 0.0125);
  EXPECT_LE(iso.left_max_gap, 0.0125);
  // Along x it asks for 0.1: the anisotropic top side is far coarser than the isotropic one (0.01).
  EXPECT_GE(iso.top, 80);
  EXPECT_LT(aniso.top, iso.top / 2) << aniso.top << " anisotropic, " << iso.top << " isotropic";
}
