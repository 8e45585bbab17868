#include "tools/assess/hessian_size.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <string>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/number_text.hpp"
#include "tools/assess/grid_fields.hpp"

namespace offsetmesh::assess {

namespace {

struct Eigen2 {
  double high = 0, low = 0, cos = 1, sin = 0;
};

// Eigen-decomposition of a symmetric 2x2 (eigenvalues larger first).
Eigen2 symmetric_eigen(double a, double b, double d) {
  const double mean = 0.5 * (a + d), radius = std::hypot(0.5 * (a - d), b);
  Eigen2 e{mean + radius, mean - radius, 1, 0};
  double vx = b, vy = e.high - a;
  const double wx = e.high - d, wy = b;
  if (wx * wx + wy * wy > vx * vx + vy * vy) vx = wx, vy = wy;
  const double n = std::hypot(vx, vy);
  if (n > 0) e.cos = vx / n, e.sin = vy / n;
  return e;
}

// The metric's eigenvalues mu_k and the error density e^2 (header) for the scale c at one node.
struct NodeField {
  double mu_high = 0, mu_low = 0;
};

NodeField node_field(const HessianEigen& e, double c, const HessianSizing& sizing) {
  const double lo = 1 / (sizing.limits.max_size * sizing.limits.max_size);
  const double hi = 1 / (sizing.limits.min_size * sizing.limits.min_size);
  const double r2 = sizing.max_anisotropy * sizing.max_anisotropy;
  NodeField f;
  if (!sizing.anisotropic) {
    f.mu_high = f.mu_low = std::clamp(c * (e.high + e.low), lo, hi);
    return f;
  }
  const double low = std::max(e.low, e.high / r2);
  const double factor = low > 0 ? std::sqrt(std::sqrt(e.high / low)) : 1.0;
  f.mu_high = std::clamp(c * factor * e.high, lo, hi);
  f.mu_low = std::clamp(c * factor * low, lo, hi);
  f.mu_low = std::max(f.mu_low, f.mu_high / r2);
  return f;
}

double error_density(const HessianEigen& e, const NodeField& f) {
  const double s = e.high / f.mu_high + e.low / f.mu_low;
  return s * s * (f.mu_high + f.mu_low);
}

// The metric in which triangle abc is the unit equilateral triangle: e^T M e = 1 on its three edges
// (three linear equations in m11, m12, m22, by Cramer's rule). Empty for a degenerate triangle.
std::optional<Metric> element_metric(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 e[3] = {b - a, c - b, a - c};
  double r[3][3];
  for (int i = 0; i < 3; ++i) r[i][0] = e[i].x * e[i].x, r[i][1] = 2 * e[i].x * e[i].y, r[i][2] = e[i].y * e[i].y;
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det3(r);
  if (!(std::fabs(d) > 0) || !std::isfinite(d)) return std::nullopt;
  double x[3];
  for (int k = 0; k < 3; ++k) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = j == k ? 1.0 : r[i][j];
    x[k] = det3(m) / d;
  }
  const Metric metric{x[0], x[1], x[2]};
  if (!is_positive_definite(metric)) return std::nullopt;
  return metric;
}

// The error density of the model on an element of metric m, at a node whose |H| has eigen e: the
// metric's diagonal entries in |H|'s eigenbasis as its mu_k.
double element_error_density(const HessianEigen& e, const Metric& m) {
  const Vec2 q_high{e.cos, e.sin}, q_low{-e.sin, e.cos};
  auto along = [&](Vec2 q) { return m.m11 * q.x * q.x + 2 * m.m12 * q.x * q.y + m.m22 * q.y * q.y; };
  return error_density(e, NodeField{along(q_high), along(q_low)});
}

}  // namespace

Metric scaled_metric(const HessianEigen& e, double c, const HessianSizing& sizing) {
  const NodeField f = node_field(e, c, sizing);
  return metric_from_eigen(f.mu_high, f.mu_low, e.cos, e.sin);
}

std::vector<Metric> hessian_metric(const Grid& grid, const std::vector<Hessian>& hessians, const ZzEstimate& estimate,
                                   const HessianTarget& target, const HessianSizing& sizing, const std::string& where) {
  require(target.relative_error.has_value() != target.nodes.has_value(),
          where + ": give exactly one of --target-nodes and --target-error");
  require(hessians.size() == grid.nodes.size(), where + ": one recovered Hessian per node expected");
  if (target.relative_error)
    require(*target.relative_error > 0,
            where + ": --target-error must be > 0 (got " + number_text(*target.relative_error, 6) + ")");
  if (target.nodes)
    require(*target.nodes >= 1, where + ": --target-nodes must be >= 1 (got " + std::to_string(*target.nodes) + ")");
  const auto areas = triangle_areas(grid);
  const auto node_area = lumped_node_areas(grid, areas);
  std::vector<HessianEigen> eigen(hessians.size());
  double lambda_max = 0, lambda_min = INFINITY;
  for (std::size_t i = 0; i < hessians.size(); ++i) {
    eigen[i] = absolute_eigen(hessians[i]);
    const double l = eigen[i].high + eigen[i].low;
    lambda_max = std::max(lambda_max, l);
    if (l > 0) lambda_min = std::min(lambda_min, l);
  }
  const double h_min = sizing.limits.min_size, h_max = sizing.limits.max_size;
  auto nodes_for = [&](double c) {
    double sum = 0;
    for (std::size_t i = 0; i < eigen.size(); ++i) {
      const NodeField f = node_field(eigen[i], c, sizing);
      sum += node_area[i] * std::sqrt(f.mu_high * f.mu_low);
    }
    return 2 / std::sqrt(3.0) * sum;
  };
  // Error model, calibrated on the current mesh: the isotropic size as isotropic elements of their
  // equilateral edge; the metric with each element's own shape (the metric in which it is the unit
  // equilateral triangle), since the current mesh is anisotropic after the first iteration and its
  // thin elements carry an error the isotropic reading misjudges (the loop then ended at 1.3 E).
  double current = 0;
  for (std::size_t k = 0; k < grid.triangles.size(); ++k) {
    const Triangle& t = grid.triangles[k];
    const std::optional<Metric> mk =
        sizing.anisotropic ? element_metric(grid.nodes[t[0]], grid.nodes[t[1]], grid.nodes[t[2]]) : std::nullopt;
    if (mk) {
      double density = 0;
      for (int v : t) density += element_error_density(eigen[v], *mk) / 3;
      current += std::fabs(areas[k]) * density;
      continue;
    }
    double l = 0;
    for (int v : t) l += (eigen[v].high + eigen[v].low) / 3;
    const double hk = equilateral_edge_for_area(std::fabs(areas[k]));
    current += std::fabs(areas[k]) * 2 * hk * hk * l * l;
  }
  const double calibration = current > 0 ? estimate.total * estimate.total / current : 0;
  auto error_for = [&](double c) {
    double sum = 0;
    for (std::size_t i = 0; i < eigen.size(); ++i) sum += node_area[i] * error_density(eigen[i], node_field(eigen[i], c, sizing));
    return std::sqrt(calibration * sum);
  };

  // c between "every node at max_size" and "every node with a Hessian at min_size" (the factor of
  // the anisotropic rule is at most max_anisotropy^(1/2), hence the margins).
  require(std::isfinite(1 / (h_min * h_min)), where + ": the metric's spacing underflows (--min-size " +
                                                  number_text(h_min, 3) + " gives 1 / min-size^2 out of range); raise --min-size");
  // A field that P1 represents exactly (the ZZ estimate's noise rule found no error anywhere) has a
  // Hessian of rounding noise: as coarse as allowed, as zz does.
  if (estimate.total <= 0) lambda_max = 0;
  double c = 0;
  if (lambda_max > 0) {
    lambda_min = std::max(lambda_min, 1e-12 * lambda_max);  // keeps c_hi finite; smaller ones sit at max_size
    double c_lo = 1 / (h_max * h_max * lambda_max * (1 + sizing.max_anisotropy));
    double c_hi = 2 * (1 + sizing.max_anisotropy * sizing.max_anisotropy) / (h_min * h_min * lambda_min);
    if (target.nodes) {
      const double wanted = static_cast<double>(*target.nodes);
      const double most = nodes_for(c_hi);
      if (wanted > most * (1 + 1e-9))
        throw InputError(where + ": --target-nodes " + number_text(wanted, 6) + " needs spacings below --min-size " +
                         number_text(h_min, 3) + " (the most nodes that --min-size allows on this domain is about " +
                         number_text(most, 3) + "); lower --target-nodes or pass a smaller --min-size");
      for (int it = 0; it < 100 && c_hi / c_lo > 1 + 1e-12; ++it) {
        const double mid = std::sqrt(c_lo * c_hi);
        (nodes_for(mid) < wanted ? c_lo : c_hi) = mid;
      }
    } else {
      const double wanted = *target.relative_error * estimate.gradient_norm;
      const double least = error_for(c_hi);
      if (wanted < least) {
        log_warning(where + ": --target-error " + number_text(*target.relative_error, 3) +
                    " is below what --min-size " + number_text(h_min, 3) + " allows (about " +
                    number_text(estimate.gradient_norm > 0 ? least / estimate.gradient_norm : 0.0, 3) +
                    "); the field is the finest the size limits allow");
        c_lo = c_hi;
      }
      for (int it = 0; it < 100 && c_hi / c_lo > 1 + 1e-12; ++it) {
        const double mid = std::sqrt(c_lo * c_hi);
        (error_for(mid) > wanted ? c_lo : c_hi) = mid;
      }
    }
    c = c_hi;
  }
  std::vector<Metric> metric(eigen.size());
  for (std::size_t i = 0; i < eigen.size(); ++i) {
    metric[i] = scaled_metric(eigen[i], c, sizing);
    if (!is_positive_definite(metric[i]))
      throw InputError(where + ": the metric at node " + std::to_string(i) +
                       " is not a finite positive definite tensor (its spacing underflows); check --min-size and "
                       "--max-size");
  }
  return metric;
}

Metric intersect_metrics(const Metric& a, const Metric& b) {
  // A^(-1/2) B A^(-1/2) = R diag(beta) R^T; the intersection is A^(1/2) R diag(max(1, beta)) R^T A^(1/2).
  const Eigen2 ea = symmetric_eigen(a.m11, a.m12, a.m22);
  auto power = [&](double p) {
    return metric_from_eigen(std::pow(ea.high, p), std::pow(ea.low, p), ea.cos, ea.sin);
  };
  const Metric s = power(-0.5), r = power(0.5);
  auto product = [](const Metric& x, const Metric& y, const Metric& z) {
    // x y z for symmetric x, z and symmetric y; the result is symmetric.
    const double p11 = x.m11 * y.m11 + x.m12 * y.m12, p12 = x.m11 * y.m12 + x.m12 * y.m22;
    const double p21 = x.m12 * y.m11 + x.m22 * y.m12, p22 = x.m12 * y.m12 + x.m22 * y.m22;
    return Metric{p11 * z.m11 + p12 * z.m12, 0.5 * (p11 * z.m12 + p12 * z.m22 + p21 * z.m11 + p22 * z.m12),
                  p21 * z.m12 + p22 * z.m22};
  };
  const Metric c = product(s, b, s);
  const Eigen2 ec = symmetric_eigen(c.m11, c.m12, c.m22);
  const Metric d = metric_from_eigen(std::max(1.0, ec.high), std::max(1.0, ec.low), ec.cos, ec.sin);
  return product(r, d, r);
}


void limit_metric_gradation(const Grid& grid, std::vector<Metric>& metric, double gradation) {
  if (gradation <= 0 || metric.empty()) return;
  const auto edges = unique_edges(grid);
  std::vector<int> offset(grid.nodes.size() + 1, 0);
  for (const auto& e : edges) {
    ++offset[e[0] + 1];
    ++offset[e[1] + 1];
  }
  for (std::size_t i = 0; i < grid.nodes.size(); ++i) offset[i + 1] += offset[i];
  std::vector<int> neighbour(offset.back());
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (const auto& e : edges) {
    neighbour[fill[e[0]]++] = e[1];
    neighbour[fill[e[1]]++] = e[0];
  }
  using Entry = std::pair<double, int>;  // (shortest spacing, node), smallest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  std::vector<double> queued(metric.size());
  for (std::size_t i = 0; i < metric.size(); ++i) {
    queued[i] = shortest_spacing(metric[i]);
    queue.push({queued[i], static_cast<int>(i)});
  }
  while (!queue.empty()) {
    const auto [hi, i] = queue.top();
    queue.pop();
    if (hi != queued[i]) continue;  // stale: i changed after this entry was queued
    const Eigen2 e = symmetric_eigen(metric[i].m11, metric[i].m12, metric[i].m22);
    const double h1 = 1 / std::sqrt(e.high), h2 = 1 / std::sqrt(e.low);
    for (int k = offset[i]; k < offset[i + 1]; ++k) {
      const int j = neighbour[k];
      const double d = gradation * distance(grid.nodes[i], grid.nodes[j]);
      const double g1 = h1 + d, g2 = h2 + d;
      const Metric grown = metric_from_eigen(1 / (g1 * g1), 1 / (g2 * g2), e.cos, e.sin);
      const Metric& old = metric[j];
      const Metric next = intersect_metrics(old, grown);
      if (determinant(next) > determinant(old) * (1 + 1e-9)) {
        metric[j] = next;
        queued[j] = shortest_spacing(next);
        queue.push({queued[j], j});
      }
    }
  }
}

}  // namespace offsetmesh::assess
