// The size field: target edge length h(x) at any point of the region (an absolute length).
//
// Sources: the geometric field (the paper's background mesh: a CDT of the boundary nodes carrying
// the local boundary spacing, P1-interpolated), a density file from assess, an analytic muparser
// expression. With a physics field present, node deployment blends
//   h = Wg * hg + Wp * hp,  Wp = 1 - Wg,  Wg = geometry_weight_first_layer on offset layer 1 and
//   geometry_weight_later after (defaults 0.75 and 0, the paper's values);
// with none, h = hg.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/density_file.hpp"
#include "libcommon/geometry.hpp"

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


// ---- Additions (mesh2d work): the P1 field with its point locator, gradation, size estimates ----

// Default gradation limit g (--gradation): along every edge of a density mesh,
// h_j <= h_i + (g - 1) * |x_i - x_j|, i.e. |grad h| <= g - 1, so an element of size h has
// neighbours of size at most about g * h. 1.2: offset rows then widen by about 1.17 per row, few
// enough insert/snap seams between them for the quality targets (docs/decisions.md#gradation).
inline constexpr double default_gradation = 1.2;

// A P1 (piecewise linear) field on a triangulation, with a uniform bucket grid of triangles for
// point location: O(1) expected per query. Points outside every triangle take the value at the
// nearest point of the nearest triangle (clamp). nodes #N, triangles #T (indices into nodes, any
// orientation), values #N (> 0 for a size field).
class P1SizeField : public SizeField {
 public:
  P1SizeField(std::vector<Vec2> nodes, std::vector<Triangle> triangles, std::vector<double> values);
  double size_at(Vec2 p) const override;
  // The triangle containing p (or nearest to it) and p's barycentric coordinates in it (clamped
  // to the triangle for outside points).
  int locate(Vec2 p, double barycentric[3]) const;
  const std::vector<Vec2>& nodes() const { return nodes_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  const std::vector<double>& values() const { return values_; }
  // New nodal values on the same triangulation (the point locator is kept). values #N.
  void replace_values(std::vector<double> values);

 private:
  void note_if_constant();  // constant_ = the common value when all values are equal
  // The steps of the constructor.
  void check_triangulation();   // indices in range, one value per node; box_
  void size_bucket_grid();      // nx_, ny_, cell_w_, cell_h_
  void find_neighbours();       // neighbours_
  void fill_bucket_grid();      // cell_start_, cell_triangles_
  template <class Visit>
  void for_each_cell_met(int t, Visit&& visit) const;  // the grid cells triangle t meets
  bool barycentric_in(int t, Vec2 p, double l[3]) const;
  int nearest_triangle(Vec2 p, int cx, int cy) const;
  int walk_from_hint(Vec2 p, double l[3]) const;
  std::vector<Vec2> nodes_;
  std::vector<Triangle> triangles_;
  std::vector<double> values_;
  BoundingBox box_;
  int nx_ = 1, ny_ = 1;
  double cell_w_ = 1, cell_h_ = 1;
  std::vector<int> cell_start_;   // CSR: triangles of cell c are cell_triangles_[cell_start_[c] .. cell_start_[c+1])
  std::vector<int> cell_triangles_;
  // Neighbour of triangle t across the edge opposite its vertex k: neighbours_[3 t + k], -1 on the
  // hull. Queries come in spatially coherent order (a front, a mesh), so each starts with a short
  // walk from the previous answer before the bucket grid; long thin background triangles (a CDT
  // of boundary nodes only) make grid cells crowded, the walk avoids scanning them.
  std::vector<int> neighbours_;
  std::optional<double> constant_;    // all nodal values equal: P1 is that constant everywhere
  mutable std::atomic<int> hint_{0};  // only a hint: relaxed, any value is valid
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

// Limits the gradation of a density field's nodal h (see default_gradation): every h_j becomes
// min over nodes i of h_i + (g - 1) * (graph distance from i to j along mesh edges). Values only
// decrease; g >= 1 (1 makes the field the minimum everywhere on each connected piece). O(E log N).
DensityField limit_gradation(DensityField density, double gradation);

// The physics field of a density file as mesh2d queries it: validated as make_density_size_field,
// then, when `boundary_spacing` is given (the region's boundary nodes with their spacing as
// values), every boundary node b lowers the nodal h of the density triangle containing it to at
// most h_b + (g - 1) |x_v - x_b|; then gradation-limited (limit_gradation, g); P1. The field so
// grows from the boundary's own spacing at |grad h| <= g - 1 instead of jumping to the density
// after the first offset layer (a fine fixed boundary against a coarse physics field). Seeding
// only lowers values; O(B) point locations, on the same locator as the field's.
std::unique_ptr<P1SizeField> make_graded_density_field(const DensityField& density, double gradation,
                                                       const P1SizeField* boundary_spacing);

// Estimated number of triangles of the mesh the blended size would give on the region:
// integral of 1 / (sqrt(3)/4 h^2) over the region's background triangles (each split into 16
// sub-triangles, h at their centroids, offset layer 2, i.e. the physics-dominated size).
double estimate_triangle_count(const GeometricSizeField& background, const BlendedSize& size);

}  // namespace offsetmesh::mesh2d
