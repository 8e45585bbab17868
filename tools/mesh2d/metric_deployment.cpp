// deploy_nodes_in_metric(): the step of node_deployment.cpp (deployment_step) with the metric's
// lengths and angles (metric_deployment.hpp), over the same geometric units (self_intersection,
// loop_boolean, row_termination, region_guard).
#include "tools/mesh2d/metric_deployment.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "libcommon/segment_grid.hpp"
#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/angle_tolerance.hpp"
#include "tools/mesh2d/deployment_step.hpp"
#include "tools/mesh2d/distance_tolerance.hpp"
#include "tools/mesh2d/loop_boolean.hpp"
#include "tools/mesh2d/offset_layer.hpp"
#include "tools/mesh2d/region_guard.hpp"
#include "tools/mesh2d/row_termination.hpp"
#include "tools/mesh2d/self_intersection.hpp"

namespace offsetmesh::mesh2d {

namespace {

// How far, in the metric's longest spacings, a new point is searched for boundary segments to
// decide its side (a front advances at most that far per step).
constexpr double boundary_search_spacings = 3.0;
// Recursion bound of the midpoint insertion (a guard against a vanishing spacing).
constexpr int max_bisection_depth = 30;
// Metric samples per side of the region's box to size the node buckets.
constexpr int samples_per_side = 48;
// Bucket cells at most this many (the cell grows instead).
constexpr double max_cells = 4.0e6;
constexpr double max_cells_per_side = 16384;


// The metric's isotropic view (its shortest spacing), for the units that take a scalar size.
class ShortestSpacing : public SizeField {
 public:
  explicit ShortestSpacing(const MetricField& metric) : metric_(metric) {}
  double size_at(Vec2 p) const override { return shortest_spacing(metric_.at(p)); }

 private:
  const MetricField& metric_;
};

// Nodes in square cells, for "is there a node within metric distance r of p" queries.
class NodeBuckets {
 public:
  NodeBuckets(BoundingBox box, double cell) : box_(box) {
    const double w = std::max(box.width(), 1e-300), h = std::max(box.height(), 1e-300);
    cell_ = std::max({cell, std::sqrt(w * h / max_cells), std::max(w, h) / max_cells_per_side});
    nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)));
    cells_.resize(static_cast<std::size_t>(nx_) * ny_);
  }
  void add(Vec2 p, int tag) {
    cells_[index(cx(p.x), cy(p.y))].push_back(static_cast<int>(points_.size()));
    points_.push_back(p);
    tags_.push_back(tag);
  }
  // True when reject(q, tag) holds for some node q within the box of half-width r around p.
  template <class Reject>
  bool any(Vec2 p, double r, Reject&& reject) const {
    const int x0 = cx(p.x - r), x1 = cx(p.x + r), y0 = cy(p.y - r), y1 = cy(p.y + r);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int k : cells_[index(x, y)])
          if (reject(points_[k], tags_[k])) return true;
    return false;
  }

 private:
  // Clamped before the conversion (a point far outside the box must not overflow an int).
  static int cell_index(double v, int n) { return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1))); }
  int cx(double x) const { return cell_index((x - box_.min.x) / cell_, nx_); }
  int cy(double y) const { return cell_index((y - box_.min.y) / cell_, ny_); }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * nx_ + x; }
  BoundingBox box_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
  std::vector<Vec2> points_;
  std::vector<int> tags_;
};

struct MetricDeployer {
  const BoundaryFile& boundary;
  const MetricField& metric;
  const DeploymentOptions& options;
  DeploymentStats& stats;
  ShortestSpacing shortest;
  BlendedSize iso;  // the isotropic view, for the collapse of overlaps
  std::vector<DeployedNode> nodes;
  std::unique_ptr<BoundaryStart> region;  // the boundary loops and the guard
  std::unique_ptr<NodeBuckets> buckets;
  StepCollapse collapse;  // the centre line at the shortest spacing; the placement's metric clearance thins it

  MetricDeployer(const BoundaryFile& b, const MetricField& m, const DeploymentOptions& o, DeploymentStats& st)
      : boundary(b), metric(m), options(o), stats(st), shortest(m), collapse(iso, o, st) {
    iso.geometric = &shortest;
  }

  double metric_distance(Vec2 a, Vec2 b) const { return metric_length(metric.at((a + b) * 0.5), b - a); }

  // ---- 2.3: offsetting in the metric ----

  // origin + d, d along `normal` (or along M^-1 normal, the direction M-orthogonal to the segment
  // whose normal it is) with metric length `factor`, M re-evaluated at the new point until d
  // changes by less than the offset convergence.
  Vec2 offset_point(Vec2 origin, Vec2 normal, double factor, bool m_orthogonal) const {
    auto step = [&](const Metric& m) {
      const Vec2 v = m_orthogonal ? metric_inverse_times(m, normal) : normal;
      return v * (factor / metric_length(m, v));
    };
    Vec2 d = step(metric.at(origin));
    for (int it = 0; it < options.offset_max_iterations; ++it) {
      const Vec2 d_new = step(metric.at(origin + d));
      const bool converged = norm(d_new - d) < options.offset_convergence * norm(d);
      d = d_new;
      if (converged) break;
    }
    return origin + d;
  }

  RowLoop offset_loop(const RowLoop& loop) const {
    RowLoop out = offspring_loop(loop);
    const std::size_t n = loop.size();
    if (n == 0) return out;
    if (options.placement == Placement::paper) {
      out.points.reserve(n + 4);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 prev = loop.points[(i + n - 1) % n], cur = loop.points[i], next = loop.points[(i + 1) % n];
        const Vec2 n0 = segment_normal(prev, cur), n1 = segment_normal(cur, next);
        if (norm(n0 + n1) <= cancelled_normal && norm(n0) > 0) {
          out.points.push_back(offset_point(cur, n0, 1.0, false));
          out.points.push_back(offset_point(cur, node_normal(prev, cur, next), 1.0, false));
          out.points.push_back(offset_point(cur, n1, 1.0, false));
        } else {
          out.points.push_back(offset_point(cur, node_normal(prev, cur, next), 1.0, false));
        }
      }
      return out;
    }
    out.points.reserve(n + n / 4);
    const double fan_step = options.staggered_fan_angle_deg * M_PI / 180.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 prev = loop.points[(i + n - 1) % n], a = loop.points[i], b = loop.points[(i + 1) % n];
      const Vec2 n0 = segment_normal(prev, a), n1 = segment_normal(a, b);
      if (norm(n1) == 0) continue;
      if (cross(a - prev, b - a) > 0 || (dot(n0, n1) < 0 && cross(a - prev, b - a) == 0)) {
        // The turn measured in the metric at the vertex, so the fan has one point per metric 60 deg.
        const Metric m = metric.at(a);
        const Mat2 s = metric_sqrt(m);
        const Vec2 s0 = s * (a - prev), s1 = s * (b - a);
        double phi = std::atan2(cross(s0, s1), dot(s0, s1));
        if (phi < 0) phi += 2 * M_PI;
        const int k = std::max(0, static_cast<int>(std::floor(phi / fan_step + 0.5)) - 1);
        double e_phi = std::atan2(cross(n0, n1), dot(n0, n1));
        if (e_phi < 0) e_phi += 2 * M_PI;
        for (int j = 1; j <= k; ++j) {
          const double t = e_phi * j / (k + 1);
          const Vec2 dir{n0.x * std::cos(t) - n0.y * std::sin(t), n0.x * std::sin(t) + n0.y * std::cos(t)};
          out.points.push_back(offset_point(a, dir, 1.0, false));
        }
      }
      out.points.push_back(offset_point((a + b) * 0.5, n1, equilateral_height, true));
    }
    return out;
  }

  // ---- 2.4: the distance tolerance in metric length ----

  std::size_t snap_pass(std::vector<Vec2>& pts, bool closed) const {
    if (pts.size() < 2) return 0;
    const double fraction = row_snap_fraction(options);
    std::vector<Vec2> out;
    out.reserve(pts.size());
    std::size_t merges = 0;
    for (const Vec2& p : pts) {
      if (!out.empty() && metric_distance(out.back(), p) < fraction) {
        out.back() = (out.back() + p) * 0.5;
        ++merges;
      } else {
        out.push_back(p);
      }
    }
    if (closed && out.size() >= 2 && metric_distance(out.back(), out.front()) < fraction) {
      out.front() = (out.back() + out.front()) * 0.5;
      out.pop_back();
      ++merges;
    }
    pts.swap(out);
    return merges;
  }

  void snap(std::vector<Vec2>& pts, bool closed) const {
    for (int pass = 0; pass < 8; ++pass)
      if (snap_pass(pts, closed) == 0) break;
  }

  void bisect(Vec2 a, Vec2 b, int depth, std::vector<Vec2>& out) const {
    if (depth >= max_bisection_depth || metric_distance(a, b) <= options.insert_fraction) return;
    const Vec2 m = (a + b) * 0.5;
    bisect(a, m, depth + 1, out);
    out.push_back(m);
    bisect(m, b, depth + 1, out);
  }

  void apply_distance_tolerance(RowLoop& loop) const {
    snap(loop.points, true);
    const std::size_t n = loop.size();
    if (n < 2) return;
    std::vector<Vec2> out;
    out.reserve(n + n / 8);
    for (std::size_t i = 0; i < n; ++i) {
      out.push_back(loop.points[i]);
      bisect(loop.points[i], loop.points[(i + 1) % n], 0, out);
    }
    loop.points.swap(out);
  }

  // ---- 2.5: the angle tolerance, angles after mapping by M^(1/2) at the vertex ----

  void apply_angle_tolerance(RowLoop& loop, std::vector<Vec2>& secondary) const {
    apply_angle_tolerance_with(loop, options, secondary,
                               [this](Vec2 a, Vec2 b, Vec2 c) { return metric_interior_angle_deg(metric.at(b), a, b, c); });
  }

  // ---- placement ----

  double clearance_of_tag(int tag) const {
    const double snap_fraction = row_snap_fraction(options);
    return tag == tag_fixed ? std::max(options.fixed_node_clearance, snap_fraction) : snap_fraction;
  }

  bool place(Vec2 p, int layer, NodeOrigin origin) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    const Metric m = metric.at(p);
    const double h_short = shortest_spacing(m), h_long = longest_spacing(m);
    if (!region->guard->accepts(p, options.boundary_clearance * h_short, boundary_search_spacings * h_long)) return false;
    const double max_clearance = std::max(options.fixed_node_clearance, row_snap_fraction(options));
    if (buckets->any(p, max_clearance * h_long, [&](Vec2 q, int tag) { return metric_length(m, q - p) < clearance_of_tag(tag); }))
      return false;
    buckets->add(p, tag_deployed);
    nodes.push_back({p, origin, layer, -1});
    return true;
  }

  void add_boundary_nodes(ActiveRow& row) {
    region = std::make_unique<BoundaryStart>(boundary, nodes, row);
    const BoundingBox& box = region->box;
    // Bucket cells of half the smallest longest-spacing met on a lattice over the region.
    double cell = INFINITY;
    for (const DeployedNode& n : nodes) cell = std::min(cell, longest_spacing(metric.at(n.position)));
    for (int iy = 0; iy <= samples_per_side; ++iy)
      for (int ix = 0; ix <= samples_per_side; ++ix)
        cell = std::min(cell, longest_spacing(metric.at({box.min.x + box.width() * ix / samples_per_side,
                                                         box.min.y + box.height() * iy / samples_per_side})));
    require(std::isfinite(cell) && cell > 0, "region " + std::to_string(boundary.region_id) + ": the metric gives no positive spacing");
    buckets = std::make_unique<NodeBuckets>(box, 0.5 * cell);
    for (const DeployedNode& n : nodes) buckets->add(n.position, n.origin == NodeOrigin::fixed ? tag_fixed : tag_boundary);
  }

  // ---- one step; 2.6: crossings, collapses, Booleans (the geometric units) ----

  ActiveRow step(const ActiveRow& row, int layer) {
    return deployment_step(
        row, layer, stats, collapse,
        [this](const RowLoop& parent, std::vector<Vec2>& secondary) {
          RowLoop loop = offset_loop(parent);
          apply_distance_tolerance(loop);
          apply_angle_tolerance(loop, secondary);
          return loop;
        },
        [this](RowLoop& piece) { snap(piece.points, true); }, [this](RowLoop& l) { apply_distance_tolerance(l); },
        [this](Vec2 p, int l, NodeOrigin origin) { return place(p, l, origin); });
  }
};

}  // namespace

std::vector<DeployedNode> deploy_nodes_in_metric(const BoundaryFile& boundary, const MetricField& metric,
                                                 const DeploymentOptions& options, DeploymentStats* stats_out) {
  require(!boundary.loops.empty(), "boundary of region " + std::to_string(boundary.region_id) + ": no loops");
  DeploymentStats stats;
  MetricDeployer d(boundary, metric, options, stats);
  ActiveRow row;
  d.add_boundary_nodes(row);
  const bool show_progress = progress_enabled();
  for (int layer = 1; layer <= options.max_layers && !row.loops.empty(); ++layer) {
    row = d.step(row, layer);
    if (show_progress) log_step_progress(boundary, layer, d.nodes.size(), row);
    stats.layers = layer;
    stats.loops_per_layer.push_back(static_cast<int>(row.loops.size()));
  }
  if (show_progress) log_progress_end();
  warn_if_unfinished(boundary, options, row, "the metric");
  if (stats_out) *stats_out = std::move(stats);
  return std::move(d.nodes);
}

}  // namespace offsetmesh::mesh2d
