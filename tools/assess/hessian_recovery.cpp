#include "tools/assess/hessian_recovery.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "tools/assess/grid_fields.hpp"

namespace offsetmesh::assess {

HessianEigen absolute_eigen(const Hessian& h) {
  const double mean = 0.5 * (h.xx + h.yy);
  const double radius = std::hypot(0.5 * (h.xx - h.yy), h.xy);
  const double l1 = mean + radius, l2 = mean - radius;
  HessianEigen e;
  const double big = std::fabs(l1) >= std::fabs(l2) ? l1 : l2;
  e.high = std::fabs(big);
  e.low = std::fabs(big == l1 ? l2 : l1);
  // Eigenvector of `big`: (xy, big - xx) or (big - yy, xy), whichever is longer (stable).
  double vx = h.xy, vy = big - h.xx;
  const double wx = big - h.yy, wy = h.xy;
  if (wx * wx + wy * wy > vx * vx + vy * vy) vx = wx, vy = wy;
  const double n = std::hypot(vx, vy);
  if (n > 0) e.cos = vx / n, e.sin = vy / n;
  return e;
}

namespace {

constexpr int unknowns = 6;  // a, b_x, b_y, H_xx, H_xy, H_yy
constexpr int first_depth = 2, last_depth = 4;

// Solves the 6x6 system A c = r in place (Gauss, partial pivoting); false when A is singular
// relative to its largest diagonal entry.
bool solve6(std::array<std::array<double, unknowns>, unknowns>& A, std::array<double, unknowns>& r) {
  double scale = 0;
  for (int i = 0; i < unknowns; ++i) scale = std::max(scale, std::fabs(A[i][i]));
  if (!(scale > 0)) return false;
  for (int col = 0; col < unknowns; ++col) {
    int pivot = col;
    for (int row = col + 1; row < unknowns; ++row)
      if (std::fabs(A[row][col]) > std::fabs(A[pivot][col])) pivot = row;
    if (std::fabs(A[pivot][col]) < 1e-11 * scale) return false;
    std::swap(A[pivot], A[col]);
    std::swap(r[pivot], r[col]);
    for (int row = col + 1; row < unknowns; ++row) {
      const double f = A[row][col] / A[col][col];
      for (int k = col; k < unknowns; ++k) A[row][k] -= f * A[col][k];
      r[row] -= f * r[col];
    }
  }
  for (int col = unknowns - 1; col >= 0; --col) {
    double s = r[col];
    for (int k = col + 1; k < unknowns; ++k) s -= A[col][k] * r[k];
    r[col] = s / A[col][col];
  }
  return true;
}

// The least-squares quadratic through the patch's values, centred at `centre`; false when singular.
bool fit_quadratic(const Grid& grid, std::span<const double> T, int centre, const std::vector<int>& patch, Hessian& out) {
  const Vec2 c = grid.nodes[centre];
  double s = 0;
  for (int p : patch) s = std::max(s, distance(grid.nodes[p], c));
  if (!(s > 0)) return false;
  std::array<std::array<double, unknowns>, unknowns> A{};
  std::array<double, unknowns> r{};
  for (int p : patch) {
    const double dx = (grid.nodes[p].x - c.x) / s, dy = (grid.nodes[p].y - c.y) / s;
    const std::array<double, unknowns> phi = {1, dx, dy, 0.5 * dx * dx, dx * dy, 0.5 * dy * dy};
    const double v = T[p] - T[centre];  // centred values: the constant term stays small
    for (int i = 0; i < unknowns; ++i) {
      for (int j = 0; j < unknowns; ++j) A[i][j] += phi[i] * phi[j];
      r[i] += phi[i] * v;
    }
  }
  if (!solve6(A, r)) return false;
  const double s2 = s * s;
  out = {r[3] / s2, r[4] / s2, r[5] / s2};
  return std::isfinite(out.xx) && std::isfinite(out.xy) && std::isfinite(out.yy);
}

}  // namespace

std::vector<Hessian> recovered_hessians(const Grid& grid, std::span<const double> T) {
  const NodeTriangles adjacency = node_triangles(grid);
  const bool by_material = grid.triangle_material.size() == grid.triangles.size();
  auto material = [&](int k) { return by_material ? grid.triangle_material[k] : 0; };

  std::vector<Hessian> hessians(grid.nodes.size());
  std::vector<long> stamp(grid.nodes.size(), -1);
  long patch_id = 0;
  std::vector<int> patch, materials;
  for (std::size_t n = 0; n < grid.nodes.size(); ++n) {
    const int i = static_cast<int>(n);
    materials.clear();
    for (int a = adjacency.offset[i]; a < adjacency.offset[i + 1]; ++a) {
      const int m = material(adjacency.triangle[a]);
      if (std::find(materials.begin(), materials.end(), m) == materials.end()) materials.push_back(m);
    }
    double best = -1;
    for (int m : materials) {
      // Grow the patch ring by ring through triangles of material m; fit from depth 2 on.
      ++patch_id;
      patch.assign(1, i);
      stamp[i] = patch_id;
      std::size_t ring_begin = 0;
      for (int depth = 1; depth <= last_depth; ++depth) {
        const std::size_t ring_end = patch.size();
        for (std::size_t q = ring_begin; q < ring_end; ++q) {
          const int node = patch[q];
          for (int a = adjacency.offset[node]; a < adjacency.offset[node + 1]; ++a) {
            const int t = adjacency.triangle[a];
            if (material(t) != m) continue;
            for (int v : grid.triangles[t])
              if (stamp[v] != patch_id) {
                stamp[v] = patch_id;
                patch.push_back(v);
              }
          }
        }
        ring_begin = ring_end;
        if (depth < first_depth || patch.size() < static_cast<std::size_t>(unknowns)) continue;
        Hessian h;
        if (!fit_quadratic(grid, T, i, patch, h)) continue;
        const double size = absolute_eigen(h).high;
        if (size > best) {
          best = size;
          hessians[n] = h;
        }
        break;
      }
    }
  }
  return hessians;
}

}  // namespace offsetmesh::assess
