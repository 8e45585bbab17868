// Moving the previous density onto the current grid, and the convergence decision built on it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "libcommon/error.hpp"
#include "libcommon/size_field.hpp"
#include "tests/tools/assess/structured_grid.hpp"
#include "tools/assess/convergence.hpp"
#include "tools/assess/density_transfer.hpp"
#include "tools/assess/grid_fields.hpp"

namespace offsetmesh::assess {
namespace {

using test::nodal_values;
using test::structured_grid;

DensityField density_on(const Grid& grid, const std::function<double(double, double)>& f) {
  DensityField density;
  density.nodes = grid.nodes;
  density.triangles = grid.triangles;
  density.h = nodal_values(grid, f);
  return density;
}

double linear(double x, double y) { return 0.5 + 0.2 * x + 0.3 * y; }

TEST(DensityTransfer, ALinearFieldIsReproducedExactlyAtOtherNodes) {
  const DensityField previous = density_on(structured_grid(13, 7, 2.0, 1.0), linear);
  // The current grid: a different, sheared-in-place resolution inside the old one.
  Grid current = structured_grid(29, 17, 2.0, 1.0, 0.0, 0.0, true);
  for (Vec2& p : current.nodes) p = {p.x + 0.01 * std::sin(7 * p.y) * p.x * (2 - p.x), p.y};
  const auto h = transfer_density(previous, current.nodes);
  ASSERT_EQ(h.size(), current.nodes.size());
  for (std::size_t i = 0; i < h.size(); ++i)
    EXPECT_NEAR(h[i], linear(current.nodes[i].x, current.nodes[i].y), 1e-12) << "node " << i;
}

TEST(DensityTransfer, PointsOutsideTakeTheNearestTrianglesClosestPoint) {
  const DensityField previous = density_on(structured_grid(8, 8, 1.0, 1.0), linear);
  const std::vector<Vec2> outside = {{-0.5, 0.3}, {1.25, 0.6}, {0.4, -2.0}, {3.0, 4.0}, {-1e-9, 0.5}};
  const std::vector<Vec2> nearest = {{0.0, 0.3}, {1.0, 0.6}, {0.4, 0.0}, {1.0, 1.0}, {0.0, 0.5}};
  const auto h = transfer_density(previous, outside);
  for (std::size_t i = 0; i < h.size(); ++i)
    EXPECT_NEAR(h[i], linear(nearest[i].x, nearest[i].y), 1e-12) << "point " << i;

  // And for a non-convex mesh (an L), a point in the notch takes the nearest arm.
  Grid l_shape = structured_grid(8, 8, 2.0, 2.0, -1.0, -1.0);
  std::vector<Triangle> kept;
  for (const Triangle& t : l_shape.triangles) {
    Vec2 c = (l_shape.nodes[t[0]] + l_shape.nodes[t[1]] + l_shape.nodes[t[2]]) / 3.0;
    if (!(c.x > 0 && c.y < 0)) kept.push_back(t);
  }
  l_shape.triangles = kept;
  const DensityField l_density = density_on(l_shape, linear);
  const TriangleLocator locator(l_density.nodes, l_density.triangles);
  const FieldLocation at = locator.locate({0.6, -0.1});  // nearer the arm above (y = 0) than the left arm
  EXPECT_NEAR(at.distance, 0.1, 1e-12);
  EXPECT_NEAR(transfer_density(l_density, {{0.6, -0.1}})[0], linear(0.6, 0.0), 1e-12);
}

TEST(Convergence, DecidesBothWaysAndNeedsAPreviousField) {
  const Grid grid = structured_grid(10, 10, 1.0, 1.0);
  const auto areas = lumped_node_areas(grid, triangle_areas(grid));
  const auto h = nodal_values(grid, linear);
  std::vector<double> h_moved = h;
  for (double& v : h_moved) v *= 1.05;
  std::vector<double> h_far = h;
  for (double& v : h_far) v *= 1.5;

  const auto first = decide_convergence(h, std::nullopt, areas, ChangeNorm::l2, 0.1);
  EXPECT_FALSE(first.converged);
  EXPECT_FALSE(first.size_change.has_value());

  const auto close = decide_convergence(h_moved, h, areas, ChangeNorm::l2, 0.1);
  EXPECT_TRUE(close.converged);
  EXPECT_NEAR(*close.size_change, 0.05, 1e-12);

  const auto far = decide_convergence(h_far, h, areas, ChangeNorm::l2, 0.1);
  EXPECT_FALSE(far.converged);
  EXPECT_NEAR(*far.size_change, 0.5, 1e-12);

  // linf sees one node that moved a lot where the area-weighted l2 barely does.
  std::vector<double> one_spike = h;
  one_spike[55] *= 1.4;
  EXPECT_TRUE(decide_convergence(one_spike, h, areas, ChangeNorm::l2, 0.1).converged);
  const auto spike = decide_convergence(one_spike, h, areas, ChangeNorm::linf, 0.1);
  EXPECT_FALSE(spike.converged);
  EXPECT_NEAR(*spike.size_change, 0.4, 1e-12);

  EXPECT_EQ(parse_change_norm("linf"), ChangeNorm::linf);
  EXPECT_EQ(parse_change_norm("nodes"), ChangeNorm::nodes);
  EXPECT_THROW(parse_change_norm("h1"), UsageError);
}

TEST(Convergence, TheNodesNormSeesARefinementDeepeningAtACorner) {
  // Coarse h = 0.2 everywhere except a small corner patch at h = 0.002 that now halves again:
  // few square metres, but most of the nodes.
  const Grid grid = structured_grid(40, 40, 1.0, 1.0);
  const auto areas = lumped_node_areas(grid, triangle_areas(grid));
  std::vector<double> h_old(grid.nodes.size(), 0.2), h_new;
  for (std::size_t i = 0; i < grid.nodes.size(); ++i)
    if (grid.nodes[i].x < 0.1 && grid.nodes[i].y < 0.1) h_old[i] = 0.002;
  h_new = h_old;
  for (double& h : h_new)
    if (h < 0.01) h *= 0.5;
  EXPECT_TRUE(decide_convergence(h_new, h_old, areas, ChangeNorm::l2, 0.1).converged);
  const auto nodes = decide_convergence(h_new, h_old, areas, ChangeNorm::nodes, 0.1);
  EXPECT_FALSE(nodes.converged);
  EXPECT_GT(*nodes.size_change, 0.45);  // nearly all nodes are in the patch, each changed by 50 %
  EXPECT_TRUE(decide_convergence(h_old, h_old, areas, ChangeNorm::nodes, 0.1).converged);
}

}  // namespace
}  // namespace offsetmesh::assess

// An error target holds the loop open until the mesh's estimated error is within 15% of it: the
// size field can settle one iteration before the mesh reaches the error it asks for.
TEST(Convergence, AnErrorTargetIsMetOnlyWithinItsBand) {
  EXPECT_TRUE(offsetmesh::assess::error_target_met(0.05, 0.05));
  EXPECT_TRUE(offsetmesh::assess::error_target_met(0.05 * (1 + 0.9 * offsetmesh::assess::target_error_band), 0.05));
  EXPECT_TRUE(offsetmesh::assess::error_target_met(0.05 * (1 - 0.9 * offsetmesh::assess::target_error_band), 0.05));
  EXPECT_FALSE(offsetmesh::assess::error_target_met(0.076, 0.05));  // the peak with an interface, stopped early before
  EXPECT_FALSE(offsetmesh::assess::error_target_met(0.05 * (1 - 1.1 * offsetmesh::assess::target_error_band), 0.05));
}
