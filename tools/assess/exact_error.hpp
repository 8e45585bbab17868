// The error of the P1 solution against an exact solution given as a muparser expression of x, y
// (the problem's `exact`): the energy (H1-seminorm) error || grad(u - u_h) ||_{L2}. Beyond the
// paper; it lets the adaptive loop report how well each mesh actually does.
#pragma once

#include <string>
#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::assess {

struct ExactError {
  double energy = 0;        // || grad(u - u_h) ||_{L2(domain)}
  double exact_energy = 0;  // || grad u ||_{L2(domain)}
};

// Step of the central differences that give grad u, relative to the grid extent. 1e-6 balances
// truncation (step^2 |D^3 u|) against rounding (1e-16 / step) for O(1) solutions.
inline constexpr double exact_gradient_step_fraction = 1e-6;

// Degree-4 quadrature (6 points) on every triangle; grad u by central differences of the
// expression. The expression may use x, y, t (t = time) and muparser's built-ins (atan2, _pi, ...).
// Throws InputError naming `where` on a bad expression.
ExactError exact_energy_error(const Grid& grid, const std::vector<double>& T, const std::string& expression,
                              double time, const std::string& where);

}  // namespace offsetmesh::assess
