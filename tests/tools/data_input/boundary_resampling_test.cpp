// --boundary adaptive finds the density nodes that lie on the geometry's curves (interfaces
// included): a node on the exact curve is found, a node half a spacing inside is not, whatever the
// curve (straight pieces, and a circle one h0 across, whose coarse chords are far from it).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "tools/data_input/boundary_model.hpp"
#include "tools/data_input/boundary_resampling.hpp"

using namespace offsetmesh;
using namespace offsetmesh::data_input;

namespace {

// The unit square's bottom side and a circle of radius 0.01 (one h0 at resolution 100) inside it.
BoundaryModel square_side_and_small_circle() {
  BoundaryModel model;
  model.boundary_resolution = 100;  // h0 = 0.01
  model.vertices = {{0, 0}, {1, 0}, {0.51, 0.5}};
  model.pieces.push_back({std::make_shared<LineCurve>(Vec2{0, 0}, Vec2{1, 0}), 0, 1, 0, 1});
  model.pieces.push_back({std::make_shared<ArcCurve>(Vec2{0.5, 0.5}, 0.01, 0.0, 2 * M_PI), 2, 2, 1, 2});
  model.pieces.push_back({std::make_shared<LineCurve>(Vec2{0, 1}, Vec2{1, 1}), 0, 1, 0, 1});
  model.vertices.push_back({0, 1});
  model.vertices.push_back({1, 1});
  model.pieces.back().start = 3;
  model.pieces.back().end = 4;
  return model;
}

}  // namespace

TEST(BoundaryResampling, FindsTheDensityNodesOnEveryCurveAndNoOther) {
  const BoundaryModel model = square_side_and_small_circle();
  const double h = 0.002;
  std::vector<SpacingSample> candidates;
  // On the curves: the line at y = 0 and the circle (between the polyline's vertices).
  candidates.push_back({{0.3337, 0.0}, h});
  for (int k = 0; k < 7; ++k) {
    const double a = 0.37 + k * 0.9;
    candidates.push_back({{0.5 + 0.01 * std::cos(a), 0.5 + 0.01 * std::sin(a)}, h});
  }
  const std::size_t on_curves = candidates.size();
  // Half a spacing off them: interior nodes of a sound mesh.
  candidates.push_back({{0.3337, 0.5 * h}, h});
  candidates.push_back({{0.5 + (0.01 - 0.5 * h) * std::cos(1.0), 0.5 + (0.01 - 0.5 * h) * std::sin(1.0)}, h});
  candidates.push_back({{0.5 + (0.01 + 0.5 * h) * std::cos(2.0), 0.5 + (0.01 + 0.5 * h) * std::sin(2.0)}, h});
  candidates.push_back({{0.5, 0.3}, h});
  // On a curve but with h >= h0: the spacing function ignores it, so it is not reported.
  candidates.push_back({{0.7, 1.0}, 0.02});

  const std::vector<SpacingSample> found = samples_on_pieces(model, candidates);
  ASSERT_EQ(found.size(), on_curves);
  for (std::size_t i = 0; i < on_curves; ++i) {
    EXPECT_EQ(found[i].first.x, candidates[i].first.x);
    EXPECT_EQ(found[i].first.y, candidates[i].first.y);
    EXPECT_EQ(found[i].second, h);
  }
}

TEST(BoundaryResampling, NoCandidatesOrNoPiecesFindNothing) {
  const BoundaryModel model = square_side_and_small_circle();
  EXPECT_TRUE(samples_on_pieces(model, {}).empty());
  EXPECT_TRUE(samples_on_pieces(BoundaryModel{}, {{{0, 0}, 0.001}}).empty());
}
