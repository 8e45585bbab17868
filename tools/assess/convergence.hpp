// The convergence decision of the adaptive loop (the paper's Module 6): the new size field against
// the previous iteration's, interpolated onto the current grid; converged when the relative change
// in a named norm is below the tolerance.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace offsetmesh::assess {

enum class ChangeNorm {
  l2,    // sqrt( integral (h_new - h_old)^2 ) / sqrt( integral h_old^2 ), lumped nodal areas
  linf,  // max over nodes of |h_new - h_old| / h_old
  // sqrt( sum w_i r_i^2 / sum w_i ), r_i = (h_new - h_old) / h_old, w_i = area_i / h_old_i^2: the
  // relative change seen by the nodes of the mesh (w_i is about the node count around i). Unlike
  // l2, which the large coarse areas dominate, it notices a refinement that is still deepening at
  // a singular corner; use it with the zz criterion.
  nodes,
};

// "l2", "linf" or "nodes"; throws UsageError otherwise.
ChangeNorm parse_change_norm(const std::string& name);
std::string change_norm_name(ChangeNorm norm);

// Default tolerance 0.1: a 10% change in the target edge length is a ~20% change in the local node
// count, about what mesh2d's offset layers reproduce of a prescribed size (layers hold a whole
// number of nodes, distance tolerances snap them), so asking for less would chase meshing noise;
// asking for more would stop while the physics still moves the nodes.
inline constexpr double default_convergence_tolerance = 0.1;

// Relative change of h_new against h_old (both #nodes, > 0) in `norm`, with node_area (#nodes, the
// lumped area of each node) as the L2 weights.
double relative_size_change(const std::vector<double>& h_new, const std::vector<double>& h_old,
                            const std::vector<double>& node_area, ChangeNorm norm);

struct ConvergenceDecision {
  bool converged = false;
  std::optional<double> size_change;  // none on the first iteration (no previous density)
};

// Without a previous field the loop has not converged (first iteration).
ConvergenceDecision decide_convergence(const std::vector<double>& h_new, const std::optional<std::vector<double>>& h_old,
                                       const std::vector<double>& node_area, ChangeNorm norm, double tolerance);

// With an error target (zz, --target-error E) the loop has also not converged while the current
// mesh's estimated relative error is off E by more than this fraction: the size field can settle
// (a change below the tolerance) one iteration before the mesh reaches the error it asks for
// (bench/target_error.py: the peak with an interface stopped at iteration 2 with 1.52 E).
inline constexpr double target_error_band = 0.15;

// True when `estimate` is within target_error_band of `target` (both relative errors, target > 0).
bool error_target_met(double estimate, double target);

}  // namespace offsetmesh::assess
