#include "tools/fem2d/assembly.hpp"

#include <algorithm>

#include "libcommon/error.hpp"
#include "tools/fem2d/quadrature.hpp"

namespace offsetmesh::fem2d {

SparsityPattern build_sparsity_pattern(const Grid& grid) {
  const int n = static_cast<int>(grid.nodes.size());
  const std::size_t ne = grid.triangles.size();
  // Neighbours of each node by counting sort of the directed triangle edges, then a small
  // sort + unique per column: O(#triangles) overall.
  std::vector<int> count(n + 1, 0);
  for (const Triangle& t : grid.triangles)
    for (int a = 0; a < 3; ++a) count[t[a] + 1] += 3;  // column t[a] gets rows t[0], t[1], t[2]
  for (int i = 0; i < n; ++i) count[i + 1] += count[i];
  std::vector<int> rows(count[n]);
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (const Triangle& t : grid.triangles)
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) rows[fill[t[b]]++] = t[a];

  SparsityPattern p;
  SparseMatrix& m = p.matrix;
  m.resize(n, n);
  std::vector<int> outer(n + 1, 0);
  std::vector<int> inner;
  inner.reserve(static_cast<std::size_t>(n) * 7 + 16);
  for (int j = 0; j < n; ++j) {
    auto first = rows.begin() + count[j], last = rows.begin() + count[j + 1];
    std::sort(first, last);
    last = std::unique(first, last);
    if (first == last) inner.push_back(j);  // an unused node keeps its diagonal
    inner.insert(inner.end(), first, last);
    outer[j + 1] = static_cast<int>(inner.size());
  }
  const int nnz = static_cast<int>(inner.size());
  m.resizeNonZeros(nnz);
  std::copy(outer.begin(), outer.end(), m.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), m.innerIndexPtr());
  std::fill(m.valuePtr(), m.valuePtr() + nnz, 0.0);

  p.triangle_slots.resize(9 * ne);
  for (std::size_t e = 0; e < ne; ++e) {
    const Triangle& t = grid.triangles[e];
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) p.triangle_slots[9 * e + 3 * b + a] = pattern_slot(m, t[a], t[b]);
  }
  return p;
}

int pattern_slot(const SparseMatrix& pattern, int row, int col) {
  const int* begin = pattern.innerIndexPtr() + pattern.outerIndexPtr()[col];
  const int* end = pattern.innerIndexPtr() + pattern.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) throw std::logic_error("fem2d: sparsity pattern lacks an entry");
  return static_cast<int>(it - pattern.innerIndexPtr());
}

namespace {

SparseMatrix zero_like(const SparsityPattern& pattern) {
  SparseMatrix m = pattern.matrix;
  std::fill(m.valuePtr(), m.valuePtr() + m.nonZeros(), 0.0);
  return m;
}

// Adds s * (consistent P1 mass of triangle e) into values.
inline void add_mass(double* values, const int* slots, double s_area) {
  const double d = s_area / 6, o = s_area / 12;
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) values[slots[3 * b + a]] += a == b ? d : o;
}

}  // namespace

SparseMatrix assemble_interior_operator(const HeatModel& model, const SparsityPattern& pattern) {
  const Grid& grid = *model.grid;
  SparseMatrix m = zero_like(pattern);
  double* values = m.valuePtr();
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const Triangle& t = grid.triangles[e];
    const MaterialModel& mat = model.materials[model.triangle_material[e]];
    const double area = model.triangle_area[e];
    const Vec2 p0 = grid.nodes[t[0]], p1 = grid.nodes[t[1]], p2 = grid.nodes[t[2]];
    // grad(phi_a) * 2A = perp of the opposite edge, pointing inwards.
    const double gx[3] = {p1.y - p2.y, p2.y - p0.y, p0.y - p1.y};
    const double gy[3] = {p2.x - p1.x, p0.x - p2.x, p1.x - p0.x};
    const double s = 1.0 / (4 * area);
    const int* slots = &pattern.triangle_slots[9 * e];
    for (int b = 0; b < 3; ++b) {
      const double kx = mat.k[0] * gx[b] + mat.k[1] * gy[b];
      const double ky = mat.k[2] * gx[b] + mat.k[3] * gy[b];
      for (int a = 0; a < 3; ++a) values[slots[3 * b + a]] += s * (gx[a] * kx + gy[a] * ky);
    }
    if (mat.omega > 0) add_mass(values, slots, mat.omega * area);
  }
  return m;
}

SparseMatrix assemble_capacity(const HeatModel& model, const SparsityPattern& pattern) {
  SparseMatrix m = zero_like(pattern);
  for (std::size_t e = 0; e < model.grid->triangles.size(); ++e)
    add_mass(m.valuePtr(), &pattern.triangle_slots[9 * e], model.materials[model.triangle_material[e]].c * model.triangle_area[e]);
  return m;
}

SparseMatrix assemble_robin_operator(const HeatModel& model, const SparsityPattern& pattern, double t) {
  const Grid& grid = *model.grid;
  SparseMatrix m = zero_like(pattern);
  double* values = m.valuePtr();
  for (const BoundaryModel& b : model.boundaries) {
    if (b.type != BcType::robin) continue;
    for (int ei : b.edges) {
      const GroupedEdge& edge = grid.boundary_edges[ei];
      const Vec2 pa = grid.nodes[edge.a], pb = grid.nodes[edge.b];
      const double len = distance(pa, pb);
      double maa, mab, mbb;  // int h phi_a phi_a, phi_a phi_b, phi_b phi_b
      if (b.h.is_constant()) {
        maa = mbb = b.h.constant() * len / 3;
        mab = b.h.constant() * len / 6;
      } else {
        maa = mab = mbb = 0;
        for (const EdgePoint& q : edge_rule_degree5()) {
          const Vec2 x = pa + (pb - pa) * q.s;
          const double hw = b.h(x.x, x.y, t) * q.w * len;
          maa += hw * (1 - q.s) * (1 - q.s);
          mab += hw * (1 - q.s) * q.s;
          mbb += hw * q.s * q.s;
        }
      }
      values[pattern_slot(m, edge.a, edge.a)] += maa;
      values[pattern_slot(m, edge.b, edge.b)] += mbb;
      values[pattern_slot(m, edge.a, edge.b)] += mab;
      values[pattern_slot(m, edge.b, edge.a)] += mab;
    }
  }
  return m;
}

Vector assemble_perfusion_load(const HeatModel& model) {
  const Grid& grid = *model.grid;
  Vector f = Vector::Zero(static_cast<Eigen::Index>(grid.nodes.size()));
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const MaterialModel& mat = model.materials[model.triangle_material[e]];
    if (mat.omega == 0) continue;
    const double share = mat.omega * mat.Ta * model.triangle_area[e] / 3;
    for (int v : grid.triangles[e]) f[v] += share;
  }
  return f;
}

}  // namespace offsetmesh::fem2d
