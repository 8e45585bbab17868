// What the CAD and drawing imports (IGES, SVG, Gmsh 1D mesh) share: curves given by a parameter
// (evaluated exactly, re-parametrised by arc length through a table), chaining of loose pieces into
// closed loops by endpoint matching within a tolerance, and the nesting of loops decided by a fill
// rule (which faces are material, which are holes), turned into a BoundaryModel.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formats/system_file.hpp"
#include "tools/data_input/boundary_model.hpp"

namespace offsetmesh::data_input {

// A curve t in [t0, t1] -> point, evaluated exactly; arc length is tabulated at `samples` intervals
// and point_at(s) inverts the table linearly in t, so every point lies on the exact curve.
class ParametricCurve final : public Curve {
 public:
  static constexpr int default_samples = 256;
  ParametricCurve(std::function<Vec2(double)> eval, double t0, double t1, int samples = default_samples);
  double length() const override { return lengths_.back(); }
  Vec2 point_at(double s) const override;
  std::vector<Vec2> extent_points() const override { return samples_; }

 private:
  std::function<Vec2(double)> eval_;
  std::vector<double> params_, lengths_;
  std::vector<Vec2> samples_;
};

// A curve traversed backwards.
class ReversedCurve final : public Curve {
 public:
  explicit ReversedCurve(std::shared_ptr<const Curve> base) : base_(std::move(base)) {}
  double length() const override { return base_->length(); }
  Vec2 point_at(double s) const override { return base_->point_at(base_->length() - s); }
  bool is_straight() const override { return base_->is_straight(); }
  std::vector<Vec2> extent_points() const override { return base_->extent_points(); }

 private:
  std::shared_ptr<const Curve> base_;
};

struct ImportedPiece {
  std::shared_ptr<const Curve> curve;
  std::string entity;  // for messages: "IGES entity 12 (circular arc)"
  std::string group;   // boundary group name; empty: "outer" or "holes" by nesting
};

using ImportedLoop = std::vector<ImportedPiece>;  // consecutive pieces, last end = first start

enum class FillRule { evenodd, nonzero };

// Chains loose pieces (any order, any direction) into closed loops: two ends match when closer than
// `tolerance`. Throws InputError naming the file and the entity at an open end or a branch.
std::vector<ImportedLoop> chain_loops(const std::string& path, std::vector<ImportedPiece> pieces, double tolerance);

// The boundary model of closed loops: a face directly inside a loop is material when its winding
// (nonzero) or nesting depth (evenodd) says filled; loops are oriented material-on-the-left; each
// material face becomes a region "region-K" of material "default", each enclosed empty face a hole.
BoundaryModel build_loop_model(const std::string& path, const std::vector<ImportedLoop>& loops, FillRule rule);

// What each of the IGES, SVG and Gmsh imports produces: the model and a system file naming its
// groups and the one material "default".
struct LoopImport {
  BoundaryModel model;
  SystemFile system;
};
LoopImport loop_import(BoundaryModel model);

}  // namespace offsetmesh::data_input
