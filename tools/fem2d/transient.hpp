// The theta-method in time for  M dT/dt + K(t) T = F(t):
//   (M/dt + theta K) T1 = (M/dt - (1 - theta) K) T0 + theta F(t1) + (1 - theta) F(t0),
// Dirichlet values imposed at t1 and eliminated. With constant dt and an operator that does not
// depend on t the matrix is factored once for the whole run.
#pragma once

#include "tools/fem2d/heat_solver.hpp"

namespace offsetmesh::fem2d {

// Power iterations that estimate the largest eigenvalue of the step operator when theta < 1/2
// (the estimate only grows with more; the stepping's growth guard catches what it misses).
inline constexpr int stability_power_iterations = 30;
// The growth guard (theta < 1/2): max |T| above this factor times the largest max |T| of the
// initial field and the first growth_reference_steps nonzero steps stops the run as unstable. A
// stable run from T = 0 with a source reaches about (time constant / dt) times its first step:
// 1e12 leaves that room.
inline constexpr double growth_guard_factor = 1e12;
inline constexpr int growth_reference_steps = 10;

SolveResult solve_transient(const HeatModel& model, const SolveOptions& options);

// Shared with the steady solve.
SolutionStep make_step(const Grid& grid, double t, const Vector& T);

}  // namespace offsetmesh::fem2d
