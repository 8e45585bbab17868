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
  const int nf = static_cast<int>(dirichlet.free_nodes.size());
  SparseMatrix r(nf, nf);
  std::vector<int> outer(nf + 1, 0);
  std::vector<int> inner;
  std::vector<double> values;
  inner.reserve(A.nonZeros());
  values.reserve(A.nonZeros());
  for (int jf = 0; jf < nf; ++jf) {
    const int j = dirichlet.free_nodes[jf];
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      const int ir = dirichlet.free_index[it.row()];
      if (ir < 0) continue;
      inner.push_back(ir);  // free indices are increasing in node order, so rows stay sorted
      values.push_back(it.value());
    }
    outer[jf + 1] = static_cast<int>(inner.size());
  }
  r.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), r.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), r.innerIndexPtr());
  std::copy(values.begin(), values.end(), r.valuePtr());
  return r;
}

Vector reduced_rhs(const SparseMatrix& A, const Vector& b, const Vector& T, const DirichletNodes& dirichlet) {
  Vector td = Vector::Zero(T.size());
  for (int i : dirichlet.nodes) td[i] = T[i];
  const Vector coupling = A * td;
  Vector r(static_cast<Eigen::Index>(dirichlet.free_nodes.size()));
  for (std::size_t k = 0; k < dirichlet.free_nodes.size(); ++k) {
    const int i = dirichlet.free_nodes[k];
    r[static_cast<Eigen::Index>(k)] = b[i] - coupling[i];
  }
  return r;
}

void scatter_free(const Vector& x_free, const DirichletNodes& dirichlet, Vector& T) {
  for (std::size_t k = 0; k < dirichlet.free_nodes.size(); ++k) T[dirichlet.free_nodes[k]] = x_free[static_cast<Eigen::Index>(k)];
}

}  // namespace offsetmesh::fem2d
