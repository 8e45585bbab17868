// Recovery of the Hessian (the second derivatives) of a P1 field at the grid's nodes: a quadratic
// least-squares fit to the nodal values on each node's two-ring patch. The fit reproduces every
// quadratic exactly, at interior and boundary nodes alike (a boundary node's two-ring still spans
// the six coefficients), where differentiating a recovered gradient again loses an order at the
// boundary. What the `hessian` criterion and the anisotropic metric of assess are built from.
#pragma once

#include <span>
#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::assess {

// A symmetric 2x2 tensor [[xx, xy], [xy, yy]]; not definite in general.
struct Hessian {
  double xx = 0, xy = 0, yy = 0;
};

// |H| = Q diag(|lambda_1|, |lambda_2|) Q^T, as the absolute eigenvalues (larger first) and the unit
// eigenvector of the larger one.
struct HessianEigen {
  double high = 0, low = 0;  // |lambda|, high >= low >= 0
  double cos = 1, sin = 0;   // eigenvector of `high`
};
HessianEigen absolute_eigen(const Hessian& h);

// Nodal Hessians (#nodes) of the field with nodal values T (#nodes): for node i, the quadratic
// u(x) = a + b.d + d^T H d / 2 (d = x - x_i) that fits T in least squares over the nodes of the
// triangles within two rings of i. Where materials meet, each material's triangles form their own
// patch (the gradient may jump across an interface) and the node takes the fit with the larger
// |lambda|. A patch whose fit is singular (fewer than six nodes, or all on one conic) grows one ring
// more, up to four; past that the node gets a zero Hessian. Linear in the grid size.
std::vector<Hessian> recovered_hessians(const Grid& grid, std::span<const double> T);

}  // namespace offsetmesh::assess
