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

}  // namespace

namespace {

// The columns of the P1 pattern, one thread per column range: the triangle corners at each node
// (3 e + b with t[b] = node), by counting sort in triangle order, O(#triangles); column j's rows
// are the distinct corners of its triangles, found with a marker array (no sort of the ~18
// repeated corners) and sorted by insertion (~7 rows). For each column, on_column(j, corners of
// j, slot of each row) is called on the column's thread, in column order within a range; it may
// write only column j's data. Nothing depends on the thread count.
template <class OnColumn>
SparseMatrix build_columns(const Grid& grid, int threads, OnColumn&& on_column) {
  const int n = static_cast<int>(grid.nodes.size());
  const std::size_t ne = grid.triangles.size();
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0);
  for (const Triangle& t : grid.triangles)
    for (int a = 0; a < 3; ++a) ++start[static_cast<std::size_t>(t[a]) + 1];
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<int> corners(static_cast<std::size_t>(start[n]));
  for_ranges(n, threads, [&](int lo, int hi) {
    std::vector<int> fill(start.begin() + lo, start.begin() + hi);
    for (std::size_t e = 0; e < ne; ++e) {
      const Triangle& t = grid.triangles[e];
      for (int b = 0; b < 3; ++b)
        if (t[b] >= lo && t[b] < hi) corners[fill[t[b] - lo]++] = static_cast<int>(3 * e) + b;
    }
  });

  SparseMatrix m(n, n);
  int* outer = m.outerIndexPtr();
  // Pass 1: the number of distinct rows per column (an unused node keeps its diagonal).
  for_ranges(n, threads, [&](int lo, int hi) {
    std::vector<int> mark(static_cast<std::size_t>(n), -1);
    for (int j = lo; j < hi; ++j) {
      int count = 0;
      for (int k = start[j]; k < start[j + 1]; ++k) {
        const Triangle& t = grid.triangles[static_cast<std::size_t>(corners[k] / 3)];
        for (int a = 0; a < 3; ++a)
          if (mark[t[a]] != j) {
            mark[t[a]] = j;
            ++count;
          }
      }
      outer[j + 1] = count == 0 ? 1 : count;
    }
  });
  outer[0] = 0;
  for (int j = 0; j < n; ++j) outer[j + 1] += outer[j];
  m.resizeNonZeros(outer[n]);
  int* inner = m.innerIndexPtr();
  double* values = m.valuePtr();
  // Pass 2: the sorted rows of each column, then on_column. One array per thread holds, per
  // node, either the code -(j + 2) "already a row of column j" or, once column j is sorted, the
  // slot of that row (>= 0, so never mistaken for a later column's code).
  for_ranges(n, threads, [&](int lo, int hi) {
    std::vector<int> state(static_cast<std::size_t>(n), -1);
    for (int j = lo; j < hi; ++j) {
      int* rows = inner + outer[j];
      std::fill(values + outer[j], values + outer[j + 1], 0.0);
      const int seen = -(j + 2);
      int count = 0;
      for (int k = start[j]; k < start[j + 1]; ++k) {
        const Triangle& t = grid.triangles[static_cast<std::size_t>(corners[k] / 3)];
        for (int a = 0; a < 3; ++a)
          if (state[t[a]] != seen) {
            state[t[a]] = seen;
            int i = count++;  // insertion into the sorted rows
            for (; i > 0 && rows[i - 1] > t[a]; --i) rows[i] = rows[i - 1];
            rows[i] = t[a];
          }
      }
      if (count == 0) {
        rows[0] = j;
        continue;
      }
      for (int q = 0; q < count; ++q) state[rows[q]] = outer[j] + q;
      on_column(j, corners.data() + start[j], corners.data() + start[j + 1], state.data(), values);
    }
  });
  return m;
}

}  // namespace

SparsityPattern build_sparsity_pattern(const Grid& grid) {
  const std::size_t ne = grid.triangles.size();
  SparsityPattern p;
  p.triangle_slots.resize(9 * ne);
  p.matrix = build_columns(grid, assembly_threads(ne),
                           [&](int, const int* first, const int* last, const int* slot, double*) {
                             for (const int* c = first; c != last; ++c) {
                               const std::size_t e = static_cast<std::size_t>(*c / 3);
                               const int b = *c % 3;
                               const Triangle& t = grid.triangles[e];
                               for (int a = 0; a < 3; ++a) p.triangle_slots[9 * e + 3 * b + a] = slot[t[a]];
                             }
                           });
  return p;
}

int pattern_slot(const SparseMatrix& pattern, int row, int col) {
  const int* begin = pattern.innerIndexPtr() + pattern.outerIndexPtr()[col];
  const int* end = pattern.innerIndexPtr() + pattern.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  // The grid reader refuses a boundary edge that is no triangle's edge; a grid built in memory may not.
  if (it == end || *it != row)
    throw InputError("the boundary edge between nodes " + std::to_string(row) + " and " + std::to_string(col) +
                     " is not an edge of any triangle of the grid");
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

SparseMatrix assemble_interior_operator(const HeatModel& model) {
  const Grid& grid = *model.grid;
  // Column j adds, for each triangle at node j in triangle order, that triangle's column b
  // (t[b] = j): the same terms in the same order as the loop above, so bitwise its result.
  return build_columns(grid, assembly_threads(grid.triangles.size()),
                       [&](int, const int* first, const int* last, const int* slot, double* values) {
                         for (const int* c = first; c != last; ++c) {
                           const std::size_t e = static_cast<std::size_t>(*c / 3);
                           const int b = *c % 3;
                           const Triangle& t = grid.triangles[e];
                           const MaterialModel& mat = model.materials[model.triangle_material[e]];
                           const double area = model.triangle_area[e];
                           const Vec2 p0 = grid.nodes[t[0]], p1 = grid.nodes[t[1]], p2 = grid.nodes[t[2]];
                           const double gx[3] = {p1.y - p2.y, p2.y - p0.y, p0.y - p1.y};
                           const double gy[3] = {p2.x - p1.x, p0.x - p2.x, p1.x - p0.x};
                           const double s = 1.0 / (4 * area);
                           const double kx = mat.k[0] * gx[b] + mat.k[1] * gy[b];
                           const double ky = mat.k[2] * gx[b] + mat.k[3] * gy[b];
                           for (int a = 0; a < 3; ++a) values[slot[t[a]]] += s * (gx[a] * kx + gy[a] * ky);
                           if (mat.omega > 0) {
                             const double s_area = mat.omega * area, d = s_area / 6, o = s_area / 12;
                             for (int a = 0; a < 3; ++a) values[slot[t[a]]] += a == b ? d : o;
                           }
                         }
                       });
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

namespace {

// int h phi_a phi_a, int h phi_a phi_b, int h phi_b phi_b on one Robin edge at time t.
struct RobinEdge {
  double maa, mab, mbb;
};

RobinEdge robin_edge(const BoundaryModel& b, Vec2 pa, Vec2 pb, double t) {
  const double len = distance(pa, pb);
  if (b.h.is_constant()) return {b.h.constant() * len / 3, b.h.constant() * len / 6, b.h.constant() * len / 3};
  RobinEdge r{0, 0, 0};
  for (const EdgePoint& q : edge_rule_degree5()) {
    const Vec2 x = pa + (pb - pa) * q.s;
    const double hw = b.h(x.x, x.y, t) * q.w * len;
    r.maa += hw * (1 - q.s) * (1 - q.s);
    r.mab += hw * (1 - q.s) * q.s;
    r.mbb += hw * q.s * q.s;
  }
  return r;
}

}  // namespace

bool has_robin(const HeatModel& model) {
  for (const BoundaryModel& b : model.boundaries)
    if (b.type == BcType::robin && !b.edges.empty()) return true;
  return false;
}

void add_robin_operator(const HeatModel& model, double t, SparseMatrix& A) {
  const Grid& grid = *model.grid;
  double* values = A.valuePtr();
  for (const BoundaryModel& b : model.boundaries) {
    if (b.type != BcType::robin) continue;
    for (int ei : b.edges) {
      const GroupedEdge& edge = grid.boundary_edges[ei];
      const RobinEdge r = robin_edge(b, grid.nodes[edge.a], grid.nodes[edge.b], t);
      values[pattern_slot(A, edge.a, edge.a)] += r.maa;
      values[pattern_slot(A, edge.b, edge.b)] += r.mbb;
      values[pattern_slot(A, edge.a, edge.b)] += r.mab;
      values[pattern_slot(A, edge.b, edge.a)] += r.mab;
    }
  }
}

void add_robin_product(const HeatModel& model, double t, const Vector& T, Vector& y) {
  const Grid& grid = *model.grid;
  for (const BoundaryModel& b : model.boundaries) {
    if (b.type != BcType::robin) continue;
    for (int ei : b.edges) {
      const GroupedEdge& edge = grid.boundary_edges[ei];
      const RobinEdge r = robin_edge(b, grid.nodes[edge.a], grid.nodes[edge.b], t);
      y[edge.a] += r.maa * T[edge.a] + r.mab * T[edge.b];
      y[edge.b] += r.mab * T[edge.a] + r.mbb * T[edge.b];
    }
  }
}

SparseMatrix assemble_robin_operator(const HeatModel& model, const SparsityPattern& pattern, double t) {
  SparseMatrix m = zero_like(pattern);
  add_robin_operator(model, t, m);
  return m;
}

SparseMatrix with_robin(const HeatModel& model, const SparseMatrix& K_int, double t) {
  SparseMatrix A = K_int;
  add_robin_operator(model, t, A);
  return A;
}

Vector assemble_perfusion_load(const HeatModel& model) {
  const Grid& grid = *model.grid;
  Vector f = Vector::Zero(static_cast<Eigen::Index>(grid.nodes.size()));
  bool perfused = false;
  for (const MaterialModel& m : model.materials) perfused |= m.omega != 0;
  if (!perfused) return f;
  for (std::size_t e = 0; e < grid.triangles.size(); ++e) {
    const MaterialModel& mat = model.materials[model.triangle_material[e]];
    if (mat.omega == 0) continue;
    const double share = mat.omega * mat.Ta * model.triangle_area[e] / 3;
    for (int v : grid.triangles[e]) f[v] += share;
  }
  return f;
}

}  // namespace offsetmesh::fem2d
