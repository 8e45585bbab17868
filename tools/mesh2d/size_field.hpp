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

// A muparser expression of x and y giving h directly. Throws InputError on a bad expression.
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

}  // namespace offsetmesh::mesh2d
