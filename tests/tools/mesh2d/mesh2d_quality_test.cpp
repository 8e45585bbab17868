// The quality targets for mesh2d as a whole (deploy_nodes + triangulate_region):
// on a square, a disk, an annulus and the plate with holes at uniform size, both placements are
// measured and printed; the default placement reaches mean radius ratio >= 0.95 and minimum angle
// >= 25 degrees; with an analytic size field varying 20x across the plate, >= 85% of interior
// edges are within [0.71, 1.41] x h at their midpoint. Every mesh is also checked for validity.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "libcommon/error.hpp"
#include "tests/support/mesh_conformity.hpp"
#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"

namespace offsetmesh::mesh2d {
namespace {

// The quality targets (docs/decisions.md#quality-targets).
constexpr double target_mean_radius_ratio = 0.95;
constexpr double target_min_angle_deg = 25.0;
constexpr double target_edge_share = 0.85;

struct NamedRegion {
  const char* name;
  BoundaryFile boundary;
};

std::vector<NamedRegion> uniform_regions(double h) {
  return {{"square", test::square_region(h)},
          {"disk", test::disk_region(h)},
          {"annulus", test::annulus_region(h)},
          {"plate", test::plate_region(h)}};
}

void expect_valid(const BoundaryFile& b, const Mesh2dResult& r, const char* what) {
  const RegionMesh& m = r.mesh;
  double area = 0;
  for (const Triangle& t : m.triangles) {
    const double a2 = orient2d(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]);
    ASSERT_GT(a2, 0) << what;
    area += 0.5 * a2;
  }
  EXPECT_NEAR(area, b.area, 1e-9 * b.area) << what;
  ASSERT_EQ(m.origin.size(), m.nodes.size());
  std::size_t boundary_nodes = 0;
  for (const BoundaryLoop& l : b.loops) boundary_nodes += l.points.size();
  std::size_t recorded_boundary = 0;
  for (NodeOrigin o : m.origin) recorded_boundary += o == NodeOrigin::boundary;
  EXPECT_EQ(recorded_boundary, boundary_nodes) << what;
  std::vector<offsetmesh::test::InputSegment> segs;
  for (const BoundaryLoop& l : b.loops)
    for (std::size_t i = 0; i < l.points.size(); ++i) segs.push_back({l.points[i], l.points[(i + 1) % l.points.size()]});
  const auto report = offsetmesh::test::check_conformity(m.nodes, m.triangles, segs);
  EXPECT_TRUE(report.ok()) << what << ": " << (report.problems.empty() ? "" : report.problems.front());
}

TEST(Mesh2dQuality, UniformSizeBothPlacements) {
  const double h = 0.04;
  for (Placement placement : {Placement::staggered, Placement::paper}) {
    const bool is_default = placement == DeploymentOptions{}.placement;
    for (const NamedRegion& region : uniform_regions(h)) {
      Mesh2dOptions options;
      options.deployment.placement = placement;
      const Mesh2dResult r = mesh_region(region.boundary, options);
      const char* pname = placement == Placement::staggered ? "staggered" : "paper";
      std::printf("[quality] %-8s %-9s h=%.3f: %6zu triangles, min angle %5.1f deg, mean radius ratio %.4f, "
                  "%.1f%% edges in band, %zu dropped\n",
                  region.name, pname, h, r.quality.triangles, r.quality.min_angle_deg, r.quality.mean_radius_ratio,
                  100 * r.quality.edge_share_in_band,
                  r.triangulation.dropped_outside + r.triangulation.dropped_on_constraint + r.triangulation.dropped_duplicate);
      const std::string what = std::string(region.name) + " / " + pname;
      expect_valid(region.boundary, r, what.c_str());
      if (is_default) {
        EXPECT_GE(r.quality.mean_radius_ratio, target_mean_radius_ratio) << what;
        EXPECT_GE(r.quality.min_angle_deg, target_min_angle_deg) << what;
      }
    }
  }
}

TEST(Mesh2dQuality, GradedPlateEdgesFollowTheSizeField) {
  // h varies 20x across the plate: 0.004 at x = 0 to 0.08 at x = 2, linearly.
  const std::string expression = "0.004 * (1 + 9.5 * x)";
  auto h = [](Vec2 p) { return 0.004 * (1 + 9.5 * p.x); };
  const BoundaryFile plate = test::plate_region(h);
  for (Placement placement : {Placement::staggered, Placement::paper}) {
    Mesh2dOptions options;
    options.size_expression = expression;
    options.deployment.placement = placement;
    const Mesh2dResult r = mesh_region(plate, options);
    const char* pname = placement == Placement::staggered ? "staggered" : "paper";
    std::printf("[quality] plate-20x %-9s: %6zu triangles (estimated %.0f), min angle %5.1f deg, mean radius ratio %.4f, "
                "%.1f%% interior edges within [0.71, 1.41] h, mean length/h %.3f\n",
                pname, r.quality.triangles, r.estimated_triangles, r.quality.min_angle_deg, r.quality.mean_radius_ratio,
                100 * r.quality.edge_share_in_band, r.quality.mean_edge_ratio);
    expect_valid(plate, r, pname);
    if (placement == DeploymentOptions{}.placement) {
      EXPECT_GE(r.quality.edge_share_in_band, target_edge_share);
    }
    // The estimate used by --max-nodes is within a factor 1.5 of the real count.
    EXPECT_GT(r.estimated_triangles, r.quality.triangles / 1.5);
    EXPECT_LT(r.estimated_triangles, r.quality.triangles * 1.5);
  }
}

// The staggered height follows the edge's own length (--staggered-edge-weight): on the plate with
// two circular holes, where rows around the holes widen towards the insert fraction, the mean
// radius ratio rises above what the plain height sqrt(3)/2 h gives, uniform and graded, and the
// minimum angle stays above 33 degrees (Gmsh Frontal's on these plates: 25-31).
TEST(Mesh2dQuality, StaggeredEdgeWeightRaisesTheMeanRadiusRatio) {
  const double min_angle_floor = 33.0;
  const double proposed_edge_weight = 0.25;  // docs/decisions.md#staggered-edge-weight
  struct Case {
    const char* name;
    BoundaryFile boundary;
    std::string expression;
    double bound;  // mean 2r/R that weight 0.25 meets and the plain height (weight 0) does not
  };
  auto graded = [](Vec2 p) { return 0.01 * (1 + 4 * p.x); };
  const Case cases[] = {{"plate uniform", test::plate_region(0.015), "0.015", 0.990},
                        {"plate 5x graded", test::plate_region(graded), "0.01 * (1 + 4 * x)", 0.980}};
  for (const Case& c : cases) {
    double mean[2], min_angle[2];
    for (int k = 0; k < 2; ++k) {
      Mesh2dOptions options;
      options.size_expression = c.expression;
      options.deployment.staggered_edge_weight = k == 0 ? 0.0 : proposed_edge_weight;
      const Mesh2dResult r = mesh_region(c.boundary, options);
      expect_valid(c.boundary, r, c.name);
      mean[k] = r.quality.mean_radius_ratio;
      min_angle[k] = r.quality.min_angle_deg;
      std::printf("[quality] %s, edge weight %.2f: %zu triangles, mean radius ratio %.4f, min angle %.1f deg\n", c.name,
                  k == 0 ? 0.0 : proposed_edge_weight, r.quality.triangles, mean[k], min_angle[k]);
    }
    EXPECT_LT(mean[0], c.bound) << c.name;
    EXPECT_GE(mean[1], c.bound) << c.name;
    EXPECT_GE(min_angle[1], min_angle_floor) << c.name;
  }
}

TEST(Mesh2dQuality, SmoothingKeepsTheMeshValidAndTheBoundaryFixed) {
  const BoundaryFile plate = test::plate_region(0.05);
  Mesh2dOptions options;
  options.deployment.placement = Placement::paper;
  const Mesh2dResult raw = mesh_region(plate, options);
  options.smooth_iterations = 3;
  const Mesh2dResult smooth = mesh_region(plate, options);
  expect_valid(plate, smooth, "smoothed plate");
  ASSERT_EQ(smooth.mesh.nodes.size(), raw.mesh.nodes.size());
  for (std::size_t i = 0; i < raw.mesh.nodes.size(); ++i)
    if (raw.mesh.origin[i] == NodeOrigin::boundary) ASSERT_EQ(smooth.mesh.nodes[i], raw.mesh.nodes[i]);
  std::printf("[quality] plate paper h=0.05: mean radius ratio %.4f raw, %.4f after 3 smoothing sweeps\n",
              raw.quality.mean_radius_ratio, smooth.quality.mean_radius_ratio);
  EXPECT_GE(smooth.quality.mean_radius_ratio, raw.quality.mean_radius_ratio - 0.01);
}

TEST(Mesh2dQuality, MaxNodesGuardRefusesWithTheEstimate) {
  Mesh2dOptions options;
  options.max_nodes = 1000;
  options.size_expression = "0.001";
  try {
    mesh_region(test::square_region(0.05), options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--max-nodes"), std::string::npos) << e.what();
  }
}

// The guard answers a node estimate that is not a number as it answers one above the budget: an
// error naming the region (the isotropic guard once let a NaN estimate through, the metric's did
// not), and an estimate above the budget names it, the same words for both modes.
TEST(Mesh2dQuality, NodeEstimateNotANumberOrAboveTheBudgetIsRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const char* field : {"the size field", "the metric"}) {
    try {
      check_node_estimate("region 1 (a)", field, nan, 1e6);
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("region 1 (a): ") + field +
                                           " gives no node estimate (not a number): a size that is not a finite positive "
                                           "number somewhere in the region");
    }
    try {
      check_node_estimate("region 1 (a)", field, 4e6, 1e6);
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("region 1 (a): ") + field +
                                           " asks for about 2e+06 nodes (4e+06 triangles), above --max-nodes 1e+06; coarsen " +
                                           field + " or raise --max-nodes");
    }
    EXPECT_NO_THROW(check_node_estimate("region 1 (a)", field, 2e6, 1e6));
  }
}

}  // namespace
}  // namespace offsetmesh::mesh2d
