// The density file (assess -> mesh2d, or written by hand): the target edge length h(x), an absolute
// length, as nodal values on a background triangulation, interpolated linearly (P1); or, in its
// tensor form, a metric M(x) per node (anisotropic sizing). Spec: formats/density.md.
#pragma once

#include <string>
#include <vector>

#include "formats/common_types.hpp"
#include "formats/encoding.hpp"

namespace offsetmesh {

struct DensityField {
  std::vector<Vec2> nodes;
  std::vector<Triangle> triangles;
  std::vector<double> h;  // per node, > 0, same length unit as the geometry
  // The tensor form: empty for a scalar density, else one symmetric positive definite metric per
  // node. The reader then fills h with each metric's shortest spacing (what an isotropic reader of
  // the file meets), and the writer writes the metric alone.
  std::vector<Metric> metric;
  bool anisotropic() const { return !metric.empty(); }
};

DensityField read_density_file(const std::string& path);
// Encoding: text, binary (raw-le blocks) or automatic by size; the default follows
// OFFSETMESH_ENCODING (formats/encoding.hpp). Readers accept either.
void write_density_file(const std::string& path, const DensityField& density, Encoding encoding = Encoding::from_environment);

}  // namespace offsetmesh
