// Heat flows and the energy balance of a solved step.
//   sources = boundary outflow + int omega (T - Ta) [+ storage int c dT/dt]
// Boundary flows come from the assembled residual: on Neumann and Robin groups the assembled
// boundary terms, on Dirichlet groups the reactions R = A T - F at their nodes (a node shared by
// two Dirichlet groups is split by the lengths of its edges on each), so the balance holds to
// round-off. Flows from recovered gradients (-k grad T . n on the edges) are reported alongside;
// they converge to the residual flows under refinement.
#pragma once

#include <string>
#include <vector>

#include "tools/fem2d/assembly.hpp"

namespace offsetmesh::fem2d {

struct GroupFlow {
  int group = 0;
  std::string name;
  BcType type = BcType::dirichlet;
  double outflow = 0;            // from the assembled residual, > 0: heat leaves
  double outflow_recovered = 0;  // from recovered nodal gradients
};

struct HeatBalance {
  double sources = 0;            // total scaled source power
  double boundary_outflow = 0;   // sum of the groups' outflow
  double perfusion = 0;          // int omega (T - Ta)
  double storage = 0;            // int c (T1 - T0) / dt, transient only
  std::vector<GroupFlow> groups;
  // The size of the flows the balance sums: sum of |nodal source loads| + |Dirichlet reactions| +
  // |edge flows| + |element perfusion| + |nodal storage|; a problem without sources, whose heat
  // enters and leaves through the boundary, still has a meaningful scale.
  double flow_scale = 0;
  // |sources - outflow - perfusion - storage| / flow_scale
  double relative_imbalance() const;
};

// The pieces of the discrete system a step was solved with.
struct StepState {
  const Vector* T1 = nullptr;    // the solution at t1
  const Vector* T0 = nullptr;    // transient: the previous step at t0; null for steady
  double t1 = 0, t0 = 0, theta = 1, dt = 0;
};

// `gradients`: the recovered nodal gradients of theta T1 + (1 - theta) T0 when the caller has
// them already (recomputed when null).
HeatBalance compute_heat_balance(const HeatModel& model, const SparsityPattern& pattern, const SparseMatrix& K_int,
                                 const SparseMatrix* M, const StepState& step,
                                 const std::vector<Vec2>* gradients = nullptr);

}  // namespace offsetmesh::fem2d
