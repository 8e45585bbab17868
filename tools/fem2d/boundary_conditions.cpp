#include "tools/fem2d/boundary_conditions.hpp"

#include <algorithm>

#include "tools/fem2d/quadrature.hpp"

namespace offsetmesh::fem2d {

Vector assemble_boundary_load(const HeatModel& model, double t) {
  const Grid& grid = *model.grid;
  Vector f = Vector::Zero(static_cast<Eigen::Index>(grid.nodes.size()));
  for (const BoundaryModel& b : model.boundaries) {
    if (b.type == BcType::dirichlet) continue;
    for (int ei : b.edges) {
      const GroupedEdge& edge = grid.boundary_edges[ei];
      const Vec2 pa = grid.nodes[edge.a], pb = grid.nodes[edge.b];
      const double len = distance(pa, pb);
      double fa = 0, fb = 0;
      const bool constant = b.type == BcType::neumann ? b.value.is_constant() : b.h.is_constant() && b.Tamb.is_constant();
      if (constant) {
        const double g = b.type == BcType::neumann ? -b.value.constant() : b.h.constant() * b.Tamb.constant();
        fa = fb = g * len / 2;
      } else {
        for (const EdgePoint& q : edge_rule_degree5()) {
          const Vec2 x = pa + (pb - pa) * q.s;
          const double g = b.type == BcType::neumann ? -b.value(x.x, x.y, t) : b.h(x.x, x.y, t) * b.Tamb(x.x, x.y, t);
          fa += g * q.w * len * (1 - q.s);
          fb += g * q.w * len * q.s;
        }
      }
      f[edge.a] += fa;
      f[edge.b] += fb;
    }
  }
  return f;
}

DirichletNodes find_dirichlet_nodes(const HeatModel& model) {
  const Grid& grid = *model.grid;
  const int n = static_cast<int>(grid.nodes.size());
  std::vector<int> owner(n, -1);
  for (int bi = static_cast<int>(model.boundaries.size()) - 1; bi >= 0; --bi) {
    const BoundaryModel& b = model.boundaries[bi];
    if (b.type != BcType::dirichlet) continue;
    for (int ei : b.edges) {
      owner[grid.boundary_edges[ei].a] = bi;
      owner[grid.boundary_edges[ei].b] = bi;
    }
  }
  DirichletNodes d;
  d.free_index.assign(n, -1);
  for (int i = 0; i < n; ++i) {
    if (owner[i] >= 0) {
      d.nodes.push_back(i);
      d.boundary.push_back(owner[i]);
    } else {
      d.free_index[i] = static_cast<int>(d.free_nodes.size());
      d.free_nodes.push_back(i);
    }
  }
  return d;
}

void apply_dirichlet_values(const HeatModel& model, const DirichletNodes& dirichlet, double t, Vector& T) {
  for (std::size_t k = 0; k < dirichlet.nodes.size(); ++k) {
    const int i = dirichlet.nodes[k];
    const Vec2 x = model.grid->nodes[i];
    T[i] = model.boundaries[dirichlet.boundary[k]].value(x.x, x.y, t);
  }
}

SparseMatrix eliminate_dirichlet(const SparseMatrix& A, const DirichletNodes& dirichlet) {
  if (dirichlet.nodes.empty()) return A;
  const int nf = static_cast<int>(dirichlet.free_nodes.size());
  SparseMatrix r(nf, nf);
  r.resizeNonZeros(A.nonZeros());  // an upper bound; shrunk below (the prefix is kept)
  int* outer = r.outerIndexPtr();
  int* inner = r.innerIndexPtr();
  double* values = r.valuePtr();
  const int* a_outer = A.outerIndexPtr();
  const int* a_inner = A.innerIndexPtr();
  const double* a_values = A.valuePtr();
  int k = 0;
  outer[0] = 0;
  for (int jf = 0; jf < nf; ++jf) {
    const int j = dirichlet.free_nodes[jf];
    for (int q = a_outer[j]; q < a_outer[j + 1]; ++q) {
      const int ir = dirichlet.free_index[a_inner[q]];
      if (ir < 0) continue;
      inner[k] = ir;  // free indices are increasing in node order, so rows stay sorted
      values[k++] = a_values[q];
    }
    outer[jf + 1] = k;
  }
  r.resizeNonZeros(k);
  return r;
}

Vector reduced_rhs(const SparseMatrix& A, const Vector& b, const Vector& T, const DirichletNodes& dirichlet) {
  // b - A T_d on the free rows; A is symmetric, so A T_d sums the Dirichlet columns.
  Vector full = b;
  for (int j : dirichlet.nodes) {
    const double tj = T[j];
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) full[it.row()] -= it.value() * tj;
  }
  Vector r(static_cast<Eigen::Index>(dirichlet.free_nodes.size()));
  for (std::size_t k = 0; k < dirichlet.free_nodes.size(); ++k) r[static_cast<Eigen::Index>(k)] = full[dirichlet.free_nodes[k]];
  return r;
}

void scatter_free(const Vector& x_free, const DirichletNodes& dirichlet, Vector& T) {
  for (std::size_t k = 0; k < dirichlet.free_nodes.size(); ++k) T[dirichlet.free_nodes[k]] = x_free[static_cast<Eigen::Index>(k)];
}

}  // namespace offsetmesh::fem2d
