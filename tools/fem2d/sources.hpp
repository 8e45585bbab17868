// Heat sources as load vectors, all multiplied by the model's source scale (--source-scale):
//   area  int_material S phi_i       (exact for constant S, degree-5 quadrature for expressions)
//   disc  int_(triangle ∩ disc) S phi_i  by recursive sub-triangle quadrature near the circle
//   point P phi_i(x0)                (shape functions of the triangle containing x0)
#pragma once

#include "tools/fem2d/assembly.hpp"

namespace offsetmesh::fem2d {

// Sub-triangle refinement depth for triangles cut by a disc's circle: the area error of the
// disc intersection is about (perimeter * h / 2^depth) * h, small next to the discretisation error.
constexpr int disc_refinement_depth = 7;

Vector assemble_source_load(const HeatModel& model, double t);

// Total heat input of each source (after scaling), as assembled: sum of its load vector.
std::vector<double> source_powers(const HeatModel& model, double t);

}  // namespace offsetmesh::fem2d
