// The theta-method in time for  M dT/dt + K(t) T = F(t):
//   (M/dt + theta K) T1 = (M/dt - (1 - theta) K) T0 + theta F(t1) + (1 - theta) F(t0),
// Dirichlet values imposed at t1 and eliminated. With constant dt and an operator that does not
// depend on t the matrix is factored once for the whole run.
#pragma once

#include <chrono>

#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d {

SolveResult solve_transient(const HeatModel& model, const SolveOptions& options);

// Shared with the steady solve.
SolutionStep make_step(const Grid& grid, double t, const Vector& T);
double seconds_since(std::chrono::steady_clock::time_point start);

}  // namespace offsetmesh::fem2d
