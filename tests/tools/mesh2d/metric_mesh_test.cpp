// mesh2d --metric anisotropic on hand-made analytic metrics over the unit square: a band of short
// edges across x = 0.5 (h_x 0.002 on the line, growing to 0.1 at |x - 0.5| = 0.25; h_y 0.05), and
// the same band rotated by 30 degrees. What a user of the anisotropic mode cares about: a
// conforming mesh, unit triangles of the metric (mean radius ratio in the metric >= 0.9), about the
// number of nodes the metric asks for, and far fewer nodes than the isotropic mesh of the shortest
// spacing; the node guard refuses a metric asking for 1e12 nodes. The flips in the metric end by
// themselves (no pass stopped by the flip cap, a few flips per triangle), on the bands and on a
// metric like the steep front's (tests/pipeline/front: u = tanh(50 (0.8 x + 0.6 y - 0.7)), spacing
// across the front from its second derivative).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include "libcommon/error.hpp"
#include "libcommon/metric.hpp"
#include "tests/support/mesh_conformity.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"

namespace offsetmesh::mesh2d {
namespace {

using MetricFunction = std::function<Metric(Vec2)>;

// The band: spacing across it (along `across`) from 0.002 on the centre line to 0.1 at distance
// 0.25, 0.05 along it.
MetricFunction band_metric(double angle_deg) {
  const double t = angle_deg * M_PI / 180.0;
  const Vec2 across{std::cos(t), std::sin(t)};
  return [across](Vec2 p) {
    const double s = std::fabs(dot(p - Vec2{0.5, 0.5}, across));
    const double h_across = 0.002 + (0.1 - 0.002) * std::min(1.0, s / 0.25), h_along = 0.05;
    return metric_from_eigen(1 / (h_across * h_across), 1 / (h_along * h_along), across.x, across.y);
  };
}

// The metric sampled on a structured background grid of the square (nx x ny cells, two triangles
// each), fine enough across the band that its P1 interpolation follows the function.
DensityField sampled_density(const MetricFunction& metric, int nx, int ny) {
  DensityField d;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const Vec2 p{static_cast<double>(i) / nx, static_cast<double>(j) / ny};
      d.nodes.push_back(p);
      d.metric.push_back(metric(p));
      d.h.push_back(shortest_spacing(d.metric.back()));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, e = a + nx + 1;
      d.triangles.push_back({a, b, c});
      d.triangles.push_back({a, c, e});
    }
  return d;
}

// The unit square's boundary (clockwise), each side split at unit metric length along it.
BoundaryFile square_in_metric(const MetricFunction& metric) {
  const std::vector<Vec2> corners{{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  std::vector<Vec2> points;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const Vec2 a = corners[k], b = corners[(k + 1) % corners.size()];
    const int samples = 4000;
    std::vector<double> cumulative(samples + 1, 0.0);
    for (int s = 0; s < samples; ++s)
      cumulative[s + 1] = cumulative[s] + metric_length(metric(a + (b - a) * ((s + 0.5) / samples)), (b - a) / samples);
    const int pieces = std::max(1, static_cast<int>(std::lround(cumulative[samples])));
    points.push_back(a);
    int s = 0;
    for (int j = 1; j < pieces; ++j) {
      const double target = cumulative[samples] * j / pieces;
      while (cumulative[s + 1] < target) ++s;
      const double f = (target - cumulative[s]) / (cumulative[s + 1] - cumulative[s]);
      points.push_back(a + (b - a) * ((s + f) / samples));
    }
  }
  return test::make_boundary({points});
}

// Like the Hessian metric of the steep front u = tanh(50 s), s = 0.8 x + 0.6 y - 0.7: across the
// front h = sqrt(err / |u''(s)|) within [0.003, 0.1], along it 0.1.
MetricFunction front_metric() {
  const Vec2 across{0.8, 0.6};
  return [across](Vec2 p) {
    const double s = dot(p, across) - 0.7, t = std::tanh(50 * s);
    const double second = std::fabs(2 * 2500 * t * (1 - t * t));
    const double h_across = std::clamp(std::sqrt(0.02 / std::max(second, 1e-12)), 0.003, 0.1), h_along = 0.1;
    return metric_from_eigen(1 / (h_across * h_across), 1 / (h_along * h_along), across.x, across.y);
  };
}

// mesh2d on `boundary` in `mode`, sized by `density` (its metric, or in the isotropic mode its
// shortest spacing).
Mesh2dResult mesh_with_density(const BoundaryFile& boundary, const DensityField& density, MetricMode mode) {
  Mesh2dOptions options;
  options.metric = mode;
  return mesh_region(boundary, options, &density);
}

// The mesh conforms to the boundary; returns the check's report.
offsetmesh::test::ConformityReport expect_conforming(const Mesh2dResult& r, const BoundaryFile& boundary) {
  const offsetmesh::test::ConformityReport c =
      offsetmesh::test::check_conformity(r.mesh.nodes, r.mesh.triangles, offsetmesh::test::segments_of(boundary));
  EXPECT_TRUE(c.ok()) << offsetmesh::test::summary(c);
  return c;
}

// The flips in the metric end by themselves: no pass stopped at the cap, and a few flips per
// triangle (each flip raises the sorted list of triangle qualities, so none is undone later).
void expect_flips_settle(const Mesh2dResult& r) {
  const MetricImprovementStats& s = r.metric_improvement;
  EXPECT_EQ(s.flip_cap_hits, 0u) << s.flips << " flips, " << r.mesh.triangles.size() << " triangles";
  EXPECT_LT(static_cast<double>(s.flips), 3.0 * static_cast<double>(r.mesh.triangles.size()))
      << s.flips << " flips, " << r.mesh.triangles.size() << " triangles";
}

struct Outcome {
  Mesh2dResult aniso, iso;
};

Outcome mesh_both(double angle_deg) {
  const MetricFunction metric = band_metric(angle_deg);
  const DensityField density = sampled_density(metric, 400, 40);
  const BoundaryFile boundary = square_in_metric(metric);
  Outcome o;
  o.aniso = mesh_with_density(boundary, density, MetricMode::anisotropic);
  // The isotropic mesh of the same file: its isotropic view, h = the shortest spacing.
  o.iso = mesh_with_density(boundary, density, MetricMode::isotropic);
  EXPECT_NEAR(expect_conforming(o.aniso, boundary).mesh_area, 1.0, 1e-9);
  return o;
}

void expect_unit_mesh_of_the_metric(const Outcome& o) {
  const MetricQuality& q = o.aniso.metric_quality;
  EXPECT_GE(q.mean_radius_ratio, 0.9) << q.summary();
  EXPECT_GE(q.mean_quality, 0.9) << q.summary();
  EXPECT_GT(q.min_quality, 0.2) << q.summary();
  // Node count within 25% of the metric's estimate (half its unit triangles).
  const double nodes = static_cast<double>(o.aniso.mesh.nodes.size()), estimate = 0.5 * o.aniso.estimated_triangles;
  EXPECT_GT(nodes, 0.75 * estimate) << nodes << " nodes, estimate " << estimate;
  EXPECT_LT(nodes, 1.25 * estimate) << nodes << " nodes, estimate " << estimate;
  // Far fewer nodes than the isotropic mesh of the shortest spacing.
  EXPECT_LT(nodes, 0.35 * static_cast<double>(o.iso.mesh.nodes.size()))
      << nodes << " anisotropic, " << o.iso.mesh.nodes.size() << " isotropic";
  expect_flips_settle(o.aniso);
}

TEST(MetricMesh, BandAcrossTheSquareGivesUnitTrianglesOfTheMetric) { expect_unit_mesh_of_the_metric(mesh_both(0.0)); }

TEST(MetricMesh, RotatedBandGivesUnitTrianglesOfTheMetric) { expect_unit_mesh_of_the_metric(mesh_both(30.0)); }

TEST(MetricMesh, FlipsSettleOnASteepFrontMetric) {
  const MetricFunction metric = front_metric();
  const DensityField density = sampled_density(metric, 200, 200);
  const BoundaryFile boundary = square_in_metric(metric);
  const Mesh2dResult r = mesh_with_density(boundary, density, MetricMode::anisotropic);
  expect_conforming(r, boundary);
  expect_flips_settle(r);
  EXPECT_GE(r.metric_quality.mean_radius_ratio, 0.9) << r.metric_quality.summary();
  EXPECT_GT(r.metric_quality.min_quality, 0.2) << r.metric_quality.summary();
}

TEST(MetricMesh, FlipsOfAQuadInAVaryingMetricEnd) {
  // A convex quad u d v c whose diagonals have different midpoints, (0, 0) for u v and (0.6, 0) for
  // c d, in a metric stretching x at x <= 0 and y at x >= 0.6: in M at its own midpoint each
  // diagonal looks worse than the other. The flips judge both diagonals alike and stop.
  DensityField density;
  const double xs[] = {-1.5, 0.0, 0.6, 1.5};
  for (double y : {-1.5, 1.5})
    for (double x : xs) {
      density.nodes.push_back({x, y});
      density.metric.push_back(x <= 0 ? Metric{9, 0, 1} : x >= 0.6 ? Metric{1, 0, 9} : Metric{5, 0, 5});
      density.h.push_back(shortest_spacing(density.metric.back()));
    }
  for (int i = 0; i < 3; ++i) {
    density.triangles.push_back({i, i + 1, i + 5});
    density.triangles.push_back({i, i + 5, i + 4});
  }
  const MetricField metric(density, std::nullopt);
  RegionMesh mesh;
  mesh.nodes = {{-1, 0}, {1, 0}, {0.6, 1}, {0.6, -1}};  // u, v, c, d
  mesh.origin.assign(4, NodeOrigin::boundary);
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}};
  mesh.boundary_edges = {{0, 3, 0}, {3, 1, 0}, {1, 2, 0}, {2, 0, 0}};
  const MetricImprovementStats s = improve_in_metric(mesh, metric);
  EXPECT_EQ(s.flip_cap_hits, 0u) << s.flips << " flips";
  EXPECT_LE(s.flips, 1u) << "a flip was undone";
  std::vector<offsetmesh::test::InputSegment> sides;
  for (const GroupedEdge& e : mesh.boundary_edges) sides.push_back({mesh.nodes[e.a], mesh.nodes[e.b]});
  const offsetmesh::test::ConformityReport c = offsetmesh::test::check_conformity(mesh.nodes, mesh.triangles, sides);
  EXPECT_TRUE(c.ok()) << offsetmesh::test::summary(c);
}

TEST(MetricMesh, ScalarDensityIsTheIsotropicMetric) {
  // A scalar density in the anisotropic mode is M = I / h^2: unit triangles of size h.
  const MetricFunction metric = [](Vec2) { return isotropic_metric(0.05); };
  DensityField density = sampled_density(metric, 4, 4);
  density.metric.clear();
  const BoundaryFile boundary = square_in_metric(metric);
  const Mesh2dResult r = mesh_with_density(boundary, density, MetricMode::anisotropic);
  expect_conforming(r, boundary);
  EXPECT_GE(r.metric_quality.mean_radius_ratio, 0.9) << r.metric_quality.summary();
  EXPECT_NEAR(r.metric_quality.mean_edge_length, 1.0, 0.15) << r.metric_quality.summary();
}

TEST(MetricMesh, MetricAskingForATrillionNodesIsRefusedByTheGuard) {
  const MetricFunction metric = [](Vec2) { return Metric{1e12, 0, 1e12}; };  // h = 1e-6
  const DensityField density = sampled_density(metric, 2, 2);
  const BoundaryFile boundary = test::square_region(0.1);
  try {
    mesh_with_density(boundary, density, MetricMode::anisotropic);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--max-nodes"), std::string::npos) << e.what();
  }
}

TEST(MetricMesh, ToolRefusesATrillionNodeMetricWithExit1AndWritesNothing) {
  using offsetmesh::test::run_command;
  using offsetmesh::test::tool;
  const std::string dir = offsetmesh::test::scratch_dir("mesh2d_metric_guard");
  write_boundary_file(dir + "/b.json", test::square_region(0.1));
  write_density_file(dir + "/metric.json", sampled_density([](Vec2) { return Metric{1e12, 0, 1e12}; }, 2, 2));
  const std::string base = tool("mesh2d") + " " + dir + "/b.json -o " + dir + "/m.json --density " + dir + "/metric.json";
  EXPECT_EQ(run_command(base + " --metric anisotropic", dir + "/log.txt"), 1);
  std::ifstream in(dir + "/log.txt");
  std::stringstream log;
  log << in.rdbuf();
  EXPECT_NE(log.str().find("--max-nodes"), std::string::npos) << log.str();
  EXPECT_FALSE(std::filesystem::exists(dir + "/m.json"));
  EXPECT_EQ(run_command(base + " --metric sideways", dir + "/log.txt"), 2);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
