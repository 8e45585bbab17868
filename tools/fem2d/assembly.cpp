#include "tools/fem2d/assembly.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "libcommon/error.hpp"
#include "tools/fem2d/quadrature.hpp"

namespace offsetmesh::fem2d {

namespace {
std::atomic<int> thread_limit{0};
}  // namespace

void set_assembly_thread_limit(int limit) { thread_limit = std::max(limit, 0); }

int assembly_threads(std::size_t triangles) {
  if (triangles < parallel_assembly_min_triangles) return 1;
  const unsigned hw = std::thread::hardware_concurrency();
  int threads = std::clamp(hw == 0 ? 1 : static_cast<int>(hw), 1, max_assembly_threads);
  if (thread_limit > 0) threads = std::min(threads, thread_limit.load());
  return threads;
}

namespace {

// Runs f(begin, end) on `parts` contiguous pieces of [0, n), piece 0 on the calling thread; the
// first exception of any piece is rethrown after all have finished.
template <class F>
void for_ranges(int n, int parts, F&& f) {
  if (parts <= 1 || n < parts) {
    f(0, n);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(parts));
  auto piece = [&](int k) {
    try {
      f(static_cast<int>(static_cast<long long>(n) * k / parts), static_cast<int>(static_cast<long long>(n) * (k + 1) / parts));
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int k = 1; k < parts; ++k) threads.emplace_back(piece, k);
  piece(0);
  for (auto& t : threads) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// The value index of entry (row, col) in a column of about 7 sorted rows: a linear scan.
inline int find_slot(const int* inner, int begin, int end, int row) {
  for (int k = begin; k < end; ++k)
    if (inner[k] == row) return k;
  throw std::logic_error("fem2d: sparsity pattern lacks an entry");
}

}  // namespace

SparsityPattern build_sparsity_pattern(const Grid& grid) {
  const int n = static_cast<int>(grid.nodes.size());
  const std::size_t ne = grid.triangles.size();
  const int threads = assembly_threads(ne);
  // Neighbours of each node by counting sort of the directed triangle edges, then a small
  // sort + unique per column: O(#triangles) overall. Columns are split into ranges, one per
  // thread; each thread fills only its own columns, in triangle order, so the pattern does not
  // depend on the thread count.
  std::vector<int> count(n + 1, 0);
  for (const Triangle& t : grid.triangles)
    for (int a = 0; a < 3; ++a) count[t[a] + 1] += 3;  // column t[a] gets rows t[0], t[1], t[2]
  for (int i = 0; i < n; ++i) count[i + 1] += count[i];
  std::vector<int> rows(count[n]);
  std::vector<int> unique_rows(n, 0);
  for_ranges(n, threads, [&](int lo, int hi) {
    std::vector<int> fill(count.begin() + lo, count.begin() + hi);
    for (const Triangle& t : grid.triangles)
      for (int b = 0; b < 3; ++b)
        if (t[b] >= lo && t[b] < hi)
          for (int a = 0; a < 3; ++a) rows[fill[t[b] - lo]++] = t[a];
    for (int j = lo; j < hi; ++j) {
      auto first = rows.begin() + count[j], last = rows.begin() + count[j + 1];
      std::sort(first, last);
      unique_rows[j] = first == last ? 1 : static_cast<int>(std::unique(first, last) - first);  // an unused node keeps its diagonal
    }
  });

  SparsityPattern p;
  SparseMatrix& m = p.matrix;
  m.resize(n, n);
  int* outer = m.outerIndexPtr();
  outer[0] = 0;
  for (int j = 0; j < n; ++j) outer[j + 1] = outer[j] + unique_rows[j];
  const int nnz = outer[n];
  m.resizeNonZeros(nnz);
  int* inner = m.innerIndexPtr();
  double* values = m.valuePtr();
  for_ranges(n, threads, [&](int lo, int hi) {
    for (int j = lo; j < hi; ++j) {
      if (count[j] == count[j + 1]) inner[outer[j]] = j;
      else std::copy(rows.begin() + count[j], rows.begin() + count[j] + unique_rows[j], inner + outer[j]);
      std::fill(values + outer[j], values + outer[j + 1], 0.0);
    }
  });
  rows = {};

  p.triangle_slots.resize(9 * ne);
  for_ranges(static_cast<int>(ne), threads, [&](int lo, int hi) {
    for (std::size_t e = std::size_t(lo); e < std::size_t(hi); ++e) {
      const Triangle& t = grid.triangles[e];
      for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a) p.triangle_slots[9 * e + 3 * b + a] = find_slot(inner, outer[t[b]], outer[t[b] + 1], t[a]);
    }
  });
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

// The element loops below run on column ranges: the thread of columns [lo, hi) visits every
// triangle with a node there and adds only the entries of its own columns (column = t[b]), in
// triangle order. Each entry is thus summed in the serial order: bitwise the same result for any
// number of threads, no per-thread copies of the matrix.
inline bool touches(const Triangle& t, int lo, int hi) {
  return (t[0] >= lo && t[0] < hi) || (t[1] >= lo && t[1] < hi) || (t[2] >= lo && t[2] < hi);
}

// Adds s * (consistent P1 mass of triangle e) into the columns of t in [lo, hi).
inline void add_mass(double* values, const int* slots, const Triangle& t, int lo, int hi, double s_area) {
  const double d = s_area / 6, o = s_area / 12;
  for (int b = 0; b < 3; ++b)
    if (t[b] >= lo && t[b] < hi)
      for (int a = 0; a < 3; ++a) values[slots[3 * b + a]] += a == b ? d : o;
}

}  // namespace

SparseMatrix assemble_interior_operator(const HeatModel& model, const SparsityPattern& pattern) {
  const Grid& grid = *model.grid;
  SparseMatrix m = zero_like(pattern);
  double* values = m.valuePtr();
  for_ranges(static_cast<int>(grid.nodes.size()), assembly_threads(grid.triangles.size()), [&](int lo, int hi) {
    for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
      const Triangle& t = grid.triangles[e];
      if (!touches(t, lo, hi)) continue;
      const MaterialModel& mat = model.materials[model.triangle_material[e]];
      const double area = model.triangle_area[e];
      const Vec2 p0 = grid.nodes[t[0]], p1 = grid.nodes[t[1]], p2 = grid.nodes[t[2]];
      // grad(phi_a) * 2A = perp of the opposite edge, pointing inwards.
      const double gx[3] = {p1.y - p2.y, p2.y - p0.y, p0.y - p1.y};
      const double gy[3] = {p2.x - p1.x, p0.x - p2.x, p1.x - p0.x};
      const double s = 1.0 / (4 * area);
      const int* slots = &pattern.triangle_slots[9 * e];
      for (int b = 0; b < 3; ++b) {
        if (t[b] < lo || t[b] >= hi) continue;
        const double kx = mat.k[0] * gx[b] + mat.k[1] * gy[b];
        const double ky = mat.k[2] * gx[b] + mat.k[3] * gy[b];
        for (int a = 0; a < 3; ++a) values[slots[3 * b + a]] += s * (gx[a] * kx + gy[a] * ky);
      }
      if (mat.omega > 0) add_mass(values, slots, t, lo, hi, mat.omega * area);
    }
  });
  return m;
}

SparseMatrix assemble_capacity(const HeatModel& model, const SparsityPattern& pattern) {
  const Grid& grid = *model.grid;
  SparseMatrix m = zero_like(pattern);
  for_ranges(static_cast<int>(grid.nodes.size()), assembly_threads(grid.triangles.size()), [&](int lo, int hi) {
    for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
      const Triangle& t = grid.triangles[e];
      if (!touches(t, lo, hi)) continue;
      add_mass(m.valuePtr(), &pattern.triangle_slots[9 * e], t, lo, hi,
               model.materials[model.triangle_material[e]].c * model.triangle_area[e]);
    }
  });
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
