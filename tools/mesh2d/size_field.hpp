// The size field: target edge length h(x) at any point of the region (an absolute length).
//
// Sources: the geometric field (the paper's background mesh: a CDT of the boundary nodes carrying
// the local boundary spacing, P1-interpolated), a density file from assess, an analytic muparser
// expression. With a physics field present, node deployment blends
//   h = Wg * hg + Wp * hp,  Wp = 1 - Wg,  Wg = geometry_weight_first_layer on offset layer 1 and
//   geometry_weight_later after (defaults 0.75 and 0, the paper's values);
// with none, h = hg.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/density_file.hpp"
#include "libcommon/geometry.hpp"
#include "libcommon/size_field.hpp"

namespace offsetmesh::mesh2d {

class SizeField {
 public:
  virtual ~SizeField() = default;
  // Target edge length at p, > 0. Points outside the field's support get the nearest value.
  virtual double size_at(Vec2 p) const = 0;
};

// The paper's geometric field for one region: CDT of its boundary nodes, each carrying its local
// spacing (mean length of its two boundary segments, or the boundary file's spacing), P1 interpolation.
std::unique_ptr<SizeField> make_geometric_size_field(const BoundaryFile& boundary);

// P1 interpolation of a density file's nodal h on its background triangulation.
std::unique_ptr<SizeField> make_density_size_field(const DensityField& density);

// A muparser expression of x and y giving h directly. Throws InputError on a bad expression, and
// from size_at() where the value is not positive and finite. One field must not be queried from
// two threads at once (muparser evaluates in place); make one per thread.
std::unique_ptr<SizeField> make_expression_size_field(const std::string& expression);

// Wraps a field so that h <= max_size and h >= min_size.
std::unique_ptr<SizeField> make_clamped_size_field(std::unique_ptr<SizeField> inner, double min_size, double max_size);

// The blended field the deployment queries: geometric hg, optional physics hp, weight by layer.
struct BlendedSize {
  const SizeField* geometric = nullptr;  // required
  const SizeField* physics = nullptr;    // optional; when null, h = hg
  double geometry_weight_first_layer = 0.75;
  double geometry_weight_later = 0.0;
  std::optional<double> max_size;        // region cap from the boundary file

  // Size for a point of offset layer `layer` (1 = first offset layer).
  double at(Vec2 p, int layer) const;
};


// The P1 field of libcommon/size_field.hpp (locator, interpolation, nearest point outside) as a
// size field. nodes #N, triangles #T (indices into nodes, any orientation), values #N (> 0).
class P1SizeField : public SizeField {
 public:
  P1SizeField(std::vector<Vec2> nodes, std::vector<Triangle> triangles, std::vector<double> values)
      : field_(std::move(nodes), std::move(triangles), std::move(values)) {}
  double size_at(Vec2 p) const override { return field_.value_at(p); }
  const P1Field& field() const { return field_; }
  const std::vector<Vec2>& nodes() const { return field_.nodes(); }
  const std::vector<Triangle>& triangles() const { return field_.triangles(); }
  const std::vector<double>& values() const { return field_.values(); }
  // New nodal values on the same triangulation (the point locator is kept). values #N.
  void replace_values(std::vector<double> values) { field_.replace_values(std::move(values)); }

 private:
  P1Field field_;
};

// The geometric field with its background mesh exposed (nodes = unique boundary nodes, all finite
// triangles of their CDT, in_region per triangle), used for node-count estimates.
class GeometricSizeField : public P1SizeField {
 public:
  GeometricSizeField(std::vector<Vec2> nodes, std::vector<Triangle> triangles, std::vector<double> values,
                     std::vector<char> in_region)
      : P1SizeField(std::move(nodes), std::move(triangles), std::move(values)), in_region_(std::move(in_region)) {}
  const std::vector<char>& in_region() const { return in_region_; }

 private:
  std::vector<char> in_region_;
};
std::unique_ptr<GeometricSizeField> make_geometric_background(const BoundaryFile& boundary);
// The same from the boundary's triangulation already built (triangulate_boundary(boundary)).
struct BoundaryTriangulation;
std::unique_ptr<GeometricSizeField> make_geometric_background(const BoundaryFile& boundary, BoundaryTriangulation bt);

// The physics field of a density file as mesh2d queries it: validated as make_density_size_field;
// the density's h is used as given (assess wrote it graded: libcommon/size_field.hpp). When
// `boundary_spacing` is given (the region's boundary nodes with their spacing as values) and
// slope > 0, every boundary node b lowers the nodal h of the density triangle containing it to at
// most h_b + slope |x_v - x_b|, and only those lowered values are propagated along the density's
// edges at |grad h| <= slope (propagate_gradation). The field so grows from the boundary's own
// spacing instead of jumping to the density after the first offset layer (a fine fixed boundary
// against a coarse physics field). Seeding only lowers values; O(B) point locations, on the same
// locator as the field's.
std::unique_ptr<P1SizeField> make_graded_density_field(const DensityField& density, double slope,
                                                       const P1SizeField* boundary_spacing);

// Estimated number of triangles of the mesh the blended size would give on the region:
// integral of 1 / (sqrt(3)/4 h^2) over the region's background triangles (each split into 16
// sub-triangles, h at their centroids, offset layer 2, i.e. the physics-dominated size).
double estimate_triangle_count(const GeometricSizeField& background, const BlendedSize& size);

// The resource guard on a region's estimate (about one node per two triangles): InputError naming
// `label` when the estimated nodes exceed max_nodes, or when the estimate is not a number (a size
// or metric that is not finite and positive somewhere). `field` names what asks for the nodes ("the
// size field", "the metric").
void check_node_estimate(const std::string& label, const std::string& field, double estimated_triangles, double max_nodes);

}  // namespace offsetmesh::mesh2d
