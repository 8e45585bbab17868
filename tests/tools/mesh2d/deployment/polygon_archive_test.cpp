// Robustness on inputs nobody here wrote: the 28 polygons of the interesting polygon archive
// (../shared/cases/polygon-archive), discretised at 1.5% of their extent, uniform size. For each:
// every deployed node inside the region, almost no node pair closer than 0.4 h, and the CDT of the
// nodes covers the region with well-shaped elements.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "deploy_test_support.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/mesh2d/mesh_quality.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {
namespace {

using deploy_test::ConstantSizeFixture;
using deploy_test::make_boundary;


std::vector<Vec2> discretise(const std::vector<Vec2>& corners, double h) {
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
    const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / h - 0.3)));
    for (int k = 0; k < n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return pts;
}

// Deploys on every archive polygon at h = size_fraction * extent. With `check_quality` the element
// quality and spacing are asserted too (at coarse sizes some polygons have features thinner than h
// and only the invariants hold).
void run_archive(double size_fraction_of_extent, Placement placement, bool check_quality) {
  const std::string dir = test::shared_cases_dir() + "/polygon-archive";
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 20u);
  double worst_mean = 1;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    std::ifstream in(file);
    const nlohmann::json j = nlohmann::json::parse(in);
    std::vector<std::vector<Vec2>> contours;
    BoundingBox box;
    for (const auto& c : j) {
      std::vector<Vec2> pts;
      for (const auto& p : c) pts.push_back({p[0].get<double>(), -p[1].get<double>()});  // y up
      // Drop a repeated closing vertex.
      if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
      for (const Vec2& p : pts) box.add(p);
      contours.push_back(std::move(pts));
    }
    const double h = size_fraction_of_extent * box.largest_extent();
    for (std::size_t k = 0; k < contours.size(); ++k) {
      auto& c = contours[k];
      if ((k == 0) == (signed_area(c) > 0)) std::reverse(c.begin(), c.end());  // outer CW, holes CCW
      c = discretise(c, h);
    }
    const BoundaryFile b = make_boundary(contours);
    ConstantSizeFixture size(h);
    DeploymentStats stats;
    DeploymentOptions opt;
    opt.placement = placement;
    const auto nodes = deploy_nodes(b, size.blended, opt, &stats);
    std::size_t boundary_nodes = 0;
    for (const auto& l : b.loops) boundary_nodes += l.points.size();
    std::size_t outside = 0;
    for (std::size_t i = boundary_nodes; i < nodes.size(); ++i) {
      bool in_region = point_in_polygon(nodes[i].position, b.loops[0].points);
      for (std::size_t k = 1; k < b.loops.size() && in_region; ++k)
        in_region = !point_in_polygon(nodes[i].position, b.loops[k].points);
      outside += !in_region;
    }
    EXPECT_EQ(outside, 0u);
    const RegionMesh mesh = triangulate_region(b, nodes);
    const MeshQuality q = compute_mesh_quality(mesh.nodes, mesh.triangles, [h](Vec2) { return h; });
    std::size_t short_edges = 0, edges = 0;
    for (const Triangle& t : mesh.triangles)
      for (int e = 0; e < 3; ++e, ++edges) short_edges += distance(mesh.nodes[t[e]], mesh.nodes[t[(e + 1) % 3]]) < 0.4 * h;
    if (check_quality && placement == Placement::staggered)
      std::cout << "[archive] " << std::filesystem::path(file).filename().string() << ": " << q.summary()
                << ", layers " << stats.layers << ", Booleans " << stats.boolean_operations << ", short edges "
                << short_edges << "\n";
    EXPECT_NEAR(q.area, b.area, 1e-6 * std::fabs(b.area));
    if (check_quality) {
      EXPECT_GE(q.mean_radius_ratio, placement == Placement::staggered ? 0.9 : 0.8);
      EXPECT_LT(short_edges, edges / 100 + 3);
    }
    worst_mean = std::min(worst_mean, q.mean_radius_ratio);
  }
  std::cout << "[archive] h = " << size_fraction_of_extent << " x extent, "
            << (placement == Placement::paper ? "paper" : "staggered") << ": worst mean radius ratio " << worst_mean
            << "\n";
}

// One test per placement and size group, so that `ctest -j` runs them side by side.
TEST(DeploymentPolygonArchive, EveryPolygonIsFilledInsideWithWellSpacedNodesStaggered) {
  run_archive(0.015, Placement::staggered, true);
}

TEST(DeploymentPolygonArchive, EveryPolygonIsFilledInsideWithWellSpacedNodesPaper) {
  run_archive(0.015, Placement::paper, true);
}

TEST(DeploymentPolygonArchive, CoarseSizesKeepTheInvariantsStaggered) {
  for (double fraction : {0.04, 0.1}) run_archive(fraction, Placement::staggered, false);
}

TEST(DeploymentPolygonArchive, CoarseSizesKeepTheInvariantsPaper) {
  for (double fraction : {0.04, 0.1}) run_archive(fraction, Placement::paper, false);
}

}  // namespace
}  // namespace offsetmesh::mesh2d
