#include "tools/fem2d/heat_balance.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "formats/p1_gradients.hpp"
#include "tools/fem2d/boundary_conditions.hpp"
#include "tools/fem2d/quadrature.hpp"
#include "tools/fem2d/sources.hpp"

namespace offsetmesh::fem2d {

double HeatBalance::relative_imbalance() const {
  const double scale = std::max({flow_scale, std::fabs(sources), std::fabs(boundary_outflow), std::fabs(perfusion), std::fabs(storage)});
  const double gap = std::fabs(sources - boundary_outflow - perfusion - storage);
  return scale > 0 ? gap / scale : gap;
}

namespace {

// Heat leaving through one Neumann or Robin edge: int q0, or int h (T - Tamb), with the same
// integration rules as the assembly, so the sum over a group equals its assembled terms.
double edge_outflow(const BoundaryModel& b, Vec2 pa, Vec2 pb, double Ta, double Tb, double t) {
  const double len = distance(pa, pb);
  if (b.type == BcType::neumann) {
    if (b.value.is_constant()) return b.value.constant() * len;
    double s = 0;
    for (const EdgePoint& q : edge_rule_degree5()) {
      const Vec2 x = pa + (pb - pa) * q.s;
      s += b.value(x.x, x.y, t) * q.w * len;
    }
    return s;
  }
  if (b.h.is_constant() && b.Tamb.is_constant())
    return b.h.constant() * len * (0.5 * (Ta + Tb) - b.Tamb.constant());
  double s = 0;
  for (const EdgePoint& q : edge_rule_degree5()) {
    const Vec2 x = pa + (pb - pa) * q.s;
    const double T = Ta * (1 - q.s) + Tb * q.s;
    s += b.h(x.x, x.y, t) * (T - b.Tamb(x.x, x.y, t)) * q.w * len;
  }
  return s;
}

double perfusion_integral(const HeatModel& model, const Vector& T, double* abs_sum = nullptr) {
  double s = 0;
  for (std::size_t e = 0; e < model.grid->triangles.size(); ++e) {
    const MaterialModel& m = model.materials[model.triangle_material[e]];
    if (m.omega == 0) continue;
    const Triangle& t = model.grid->triangles[e];
    const double p = m.omega * model.triangle_area[e] * ((T[t[0]] + T[t[1]] + T[t[2]]) / 3 - m.Ta);
    s += p;
    if (abs_sum) *abs_sum += std::fabs(p);
  }
  return s;
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

// The full residual R = [M (T1 - T0) / dt] + theta (K(t1) T1 - F(t1)) + (1 - theta) (K(t0) T0 - F(t0)),
// adding the sources, perfusion and storage it sums (and their sizes) to `hb`.
Vector step_residual(const HeatModel& model, const SparseMatrix& K_int, const SparseMatrix* M, const StepState& step,
                     double theta, HeatBalance& hb) {
  const bool steady = step.T0 == nullptr;
  const Vector& T1 = *step.T1;
  const Vector Fp = assemble_perfusion_load(model);
  Vector R = Vector::Zero(T1.size());
  auto add_part = [&](double weight, double t, const Vector& T) {
    if (weight == 0) return;
    Vector KT = K_int * T;
    add_robin_product(model, t, T, KT);
    const Vector Fs = assemble_source_load(model, t);
    R += weight * (KT - Fs - assemble_boundary_load(model, t) - Fp);
    hb.sources += weight * Fs.sum();
    hb.flow_scale += weight * Fs.cwiseAbs().sum();
    double perfusion_abs = 0;
    hb.perfusion += weight * perfusion_integral(model, T, &perfusion_abs);
    hb.flow_scale += weight * perfusion_abs;
  };
  add_part(theta, step.t1, T1);
  if (!steady) {
    add_part(1 - theta, step.t0, *step.T0);
    const Vector storage = (*M) * (T1 - *step.T0) / step.dt;
    R += storage;
    hb.storage = storage.sum();
    hb.flow_scale += storage.cwiseAbs().sum();
  }
  return R;
}

// The Dirichlet groups' outflow: the reactions -R at their nodes, a node's split between its
// groups by the lengths of its edges on each.
void add_dirichlet_reactions(const HeatModel& model, const Vector& R, HeatBalance& hb) {
  const Grid& grid = *model.grid;
  std::unordered_map<int, std::vector<std::pair<int, double>>> node_share;
  for (std::size_t bi = 0; bi < model.boundaries.size(); ++bi) {
    const BoundaryModel& b = model.boundaries[bi];
    if (b.type != BcType::dirichlet) continue;
    for (int ei : b.edges) {
      const GroupedEdge& e = grid.boundary_edges[ei];
      const double half = 0.5 * distance(grid.nodes[e.a], grid.nodes[e.b]);
      for (int v : {e.a, e.b}) {
        auto& shares = node_share[v];
        auto it = std::find_if(shares.begin(), shares.end(), [&](auto& s) { return s.first == static_cast<int>(bi); });
        if (it == shares.end()) shares.emplace_back(static_cast<int>(bi), half);
        else it->second += half;
      }
    }
  }
  for (const auto& [node, shares] : node_share) {
    double total = 0;
    for (const auto& s : shares) total += s.second;
    for (const auto& s : shares) hb.groups[s.first].outflow += -R[node] * s.second / total;
    hb.flow_scale += std::fabs(R[node]);
  }
}

// The triangle of each boundary edge (the last one in triangle order, as a map over all edges
// would give); only triangles with two corners on the boundary are looked up.
std::unordered_map<std::uint64_t, int> boundary_edge_triangles(const Grid& grid) {
  std::unordered_map<std::uint64_t, int> triangle_of_edge;
  std::vector<char> on_boundary(grid.nodes.size(), 0);
  for (const GroupedEdge& e : grid.boundary_edges) {
    triangle_of_edge[edge_key(e.a, e.b)] = -1;
    on_boundary[e.a] = on_boundary[e.b] = 1;
  }
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const Triangle& t = grid.triangles[k];
    if (on_boundary[t[0]] + on_boundary[t[1]] + on_boundary[t[2]] < 2) continue;
    for (int a = 0; a < 3; ++a) {
      if (!on_boundary[t[a]] || !on_boundary[t[(a + 1) % 3]]) continue;
      auto it = triangle_of_edge.find(edge_key(t[a], t[(a + 1) % 3]));
      if (it != triangle_of_edge.end()) it->second = static_cast<int>(k);
    }
  }
  return triangle_of_edge;
}

// Heat leaving through boundary edge `e` of triangle `tri` by the recovered gradients `g`:
// -k grad T . n with the mean of the edge's two nodal gradients, n outward of length |ab|.
double recovered_edge_outflow(const HeatModel& model, const GroupedEdge& e, int tri, const std::vector<Vec2>& g) {
  const Grid& grid = *model.grid;
  const Vec2 pa = grid.nodes[e.a], pb = grid.nodes[e.b];
  const Triangle& t = grid.triangles[tri];
  int c = t[0];
  for (int v : t)
    if (v != e.a && v != e.b) c = v;
  Vec2 n = perp_left(pb - pa);  // length |ab|
  if (dot(n, grid.nodes[c] - pa) > 0) n = n * -1.0;
  const MaterialModel& m = model.materials[model.triangle_material[tri]];
  const Vec2 gm = (g[e.a] + g[e.b]) * 0.5;
  const Vec2 q{-(m.k[0] * gm.x + m.k[1] * gm.y), -(m.k[2] * gm.x + m.k[3] * gm.y)};
  return dot(q, n);
}

// Every group's flows: Neumann and Robin groups from their assembled terms, and the
// recovered-gradient flow of every group; the boundary outflow is their sum.
void add_boundary_flows(const HeatModel& model, const StepState& step, double theta, const std::vector<Vec2>& g,
                        HeatBalance& hb) {
  const Grid& grid = *model.grid;
  const bool steady = step.T0 == nullptr;
  const Vector& T1 = *step.T1;
  std::unordered_map<std::uint64_t, int> triangle_of_edge = boundary_edge_triangles(grid);
  for (std::size_t bi = 0; bi < model.boundaries.size(); ++bi) {
    const BoundaryModel& b = model.boundaries[bi];
    GroupFlow& flow = hb.groups[bi];
    flow.group = b.group;
    flow.name = b.name;
    flow.type = b.type;
    for (int ei : b.edges) {
      const GroupedEdge& e = grid.boundary_edges[ei];
      const Vec2 pa = grid.nodes[e.a], pb = grid.nodes[e.b];
      if (b.type != BcType::dirichlet) {
        double f = theta * edge_outflow(b, pa, pb, T1[e.a], T1[e.b], step.t1);
        if (!steady && theta < 1) f += (1 - theta) * edge_outflow(b, pa, pb, (*step.T0)[e.a], (*step.T0)[e.b], step.t0);
        flow.outflow += f;
        hb.flow_scale += std::fabs(f);
      }
      const int tri = triangle_of_edge[edge_key(e.a, e.b)];
      if (tri >= 0) flow.outflow_recovered += recovered_edge_outflow(model, e, tri, g);
    }
    hb.boundary_outflow += flow.outflow;
  }
}

}  // namespace

HeatBalance compute_heat_balance(const HeatModel& model, const SparsityPattern& /*pattern*/, const SparseMatrix& K_int,
                                 const SparseMatrix* M, const StepState& step, const std::vector<Vec2>* gradients) {
  const bool steady = step.T0 == nullptr;
  const double theta = steady ? 1.0 : step.theta;
  HeatBalance hb;
  const Vector R = step_residual(model, K_int, M, step, theta, hb);
  hb.groups.resize(model.boundaries.size());
  add_dirichlet_reactions(model, R, hb);
  std::vector<Vec2> recovered;
  if (!gradients) {
    const Vector T_theta = steady ? *step.T1 : Vector(theta * *step.T1 + (1 - theta) * *step.T0);
    recovered = recovered_gradients(*model.grid, {T_theta.data(), static_cast<std::size_t>(T_theta.size())});
  }
  add_boundary_flows(model, step, theta, gradients ? *gradients : recovered, hb);
  return hb;
}

}  // namespace offsetmesh::fem2d
