// Test grids built in code, and finite-element error norms against exact functions.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "formats/grid_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/expression.hpp"

namespace offsetmesh::fem2d::test {

// Boundary groups of the test grids.
constexpr int bottom = 1, right = 2, top = 3, left = 4, hole = 5;

struct SquareGridSpec {
  int n = 8;                                   // cells per side
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  // Material id of a cell from its centre; default: all material 1.
  std::function<int(Vec2)> material;
  // Cells whose centre lies in [hole_lo, hole_hi]^2 are removed (no hole when hole_lo >= hole_hi).
  double hole_lo = 0, hole_hi = 0;
  bool alternate_diagonals = true;             // union-jack-like pattern instead of all one way
};

// Structured triangulation of a rectangle; groups bottom, right, top, left (and hole); interfaces
// between materials as group 0 edges. Materials 1 "a" and 2 "b" are always listed.
Grid square_grid(const SquareGridSpec& spec);

ScalarExpr expr(const std::string& text);
ScalarExpr constant(double v);

MaterialProps material(int id, const std::string& name, double k, double c = 1, double omega = 0, double Ta = 0);
BoundaryCondition dirichlet(int group, const ScalarExpr& T0);
BoundaryCondition neumann(int group, const ScalarExpr& q0);
BoundaryCondition robin(int group, const ScalarExpr& h, const ScalarExpr& Tamb);
Source area_source(const std::string& material, const ScalarExpr& s);

// A system with the grid's groups listed and the given parts.
SystemFile system_with(std::vector<MaterialProps> materials, std::vector<BoundaryCondition> bcs,
                       std::vector<Source> sources);

struct ErrorNorms {
  double l2 = 0;  // || u - u_h ||_L2
  double h1 = 0;  // | u - u_h |_H1 (seminorm)
};

// Errors of the P1 field T (#nodes) against u with gradient (ux, uy), degree-5 quadrature.
// `material_of` lets the exact function depend on the triangle's material (pass -1 to ignore).
ErrorNorms error_norms(const Grid& grid, const std::vector<double>& T,
                       const std::function<double(Vec2, int)>& u, const std::function<Vec2(Vec2, int)>& grad_u);

// log2(e_coarse / e_fine) for successive halvings.
std::vector<double> observed_rates(const std::vector<double>& errors);

}  // namespace offsetmesh::fem2d::test
