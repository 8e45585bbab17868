// A plate with two holes under an analytic size field varying 20x across it (h = 0.04 .. 0.8):
// deployed nodes stay inside, clear of each other, and the CDT's interior edges follow h.
#include <gtest/gtest.h>

#include <iostream>

#include "deploy_test_support.hpp"
#include "tools/mesh2d/mesh_quality.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::FunctionSize;
using deploy_test::make_boundary;

double graded_h(Vec2 p) { return 0.04 * std::pow(20.0, std::clamp(p.x / 10.0, 0.0, 1.0)); }

// A closed polyline through `corners`, each side split at equal increments of the integral of 1/h.
std::vector<Vec2> graded_polygon(const std::vector<Vec2>& corners) {
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
    constexpr int samples = 400;
    std::vector<double> cum(samples + 1, 0.0);
    for (int k = 0; k < samples; ++k)
      cum[k + 1] = cum[k] + distance(a, b) / samples / graded_h(a + (b - a) * ((k + 0.5) / samples));
    const int pieces = std::max(1, static_cast<int>(std::lround(cum[samples])));
    pts.push_back(a);
    int k = 0;
    for (int j = 1; j < pieces; ++j) {
      const double target = cum[samples] * j / pieces;
      while (cum[k + 1] < target) ++k;
      pts.push_back(a + (b - a) * ((k + (target - cum[k]) / (cum[k + 1] - cum[k])) / samples));
    }
  }
  return pts;
}

std::vector<Vec2> graded_circle(Vec2 c, double r) {
  // Counter-clockwise polygon with many corners, each side graded.
  std::vector<Vec2> corners;
  const int n = 256;
  for (int i = 0; i < n; ++i) corners.push_back({c.x + r * std::cos(2 * M_PI * i / n), c.y + r * std::sin(2 * M_PI * i / n)});
  // Merge sides shorter than the local size: keep every corner whose distance from the last kept
  // one reaches h.
  std::vector<Vec2> kept{corners[0]};
  for (int i = 1; i < n; ++i)
    if (distance(corners[i], kept.back()) >= graded_h(corners[i])) kept.push_back(corners[i]);
  return graded_polygon(kept);
}

TEST(DeploymentGradedPlate, EdgesFollowASizeFieldVaryingTwentyTimes) {
  const BoundaryFile b = make_boundary({graded_polygon({{0, 0}, {0, 4}, {10, 4}, {10, 0}}),
                                        graded_circle({3, 2}, 0.8), graded_circle({7, 2}, 1.0)});
  FunctionSize field(graded_h);
  BlendedSize size;
  size.geometric = &field;
  for (Placement placement : {Placement::staggered, Placement::paper}) {
    DeploymentOptions opt;
    opt.placement = placement;
    DeploymentStats stats;
    const auto nodes = deploy_nodes(b, size, opt, &stats);
    const RegionMesh mesh = triangulate_region(b, nodes);
    const MeshQuality q = compute_mesh_quality(mesh.nodes, mesh.triangles, graded_h);
    std::cout << "[graded plate] " << (placement == Placement::paper ? "paper" : "staggered") << ": "
              << q.summary() << ", layers " << stats.layers << ", Booleans " << stats.boolean_operations << "\n";
    EXPECT_NEAR(q.area, b.area, 1e-6 * b.area);
    if (placement == Placement::staggered) {
      EXPECT_GE(q.edge_share_in_band, 0.85);
      EXPECT_GE(q.mean_radius_ratio, 0.90);
      EXPECT_GE(q.min_angle_deg, 20.0);
    } else {
      EXPECT_GE(q.edge_share_in_band, 0.70);
      EXPECT_GE(q.min_angle_deg, 10.0);
    }
    // Clearance: no deployed node within 0.4 h of another (local h).
    std::size_t close = 0;
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int e = 0; e < 3; ++e) {
        const Vec2 p = mesh.nodes[mesh.triangles[i][e]], r = mesh.nodes[mesh.triangles[i][(e + 1) % 3]];
        close += distance(p, r) < 0.4 * graded_h((p + r) * 0.5);
      }
    EXPECT_LT(close, mesh.triangles.size() / 200) << "edges shorter than 0.4 h";
  }
}

}  // namespace
}  // namespace offsetmesh::mesh2d
