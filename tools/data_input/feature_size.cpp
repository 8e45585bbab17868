#include "tools/data_input/feature_size.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <queue>
#include <unordered_map>

namespace offsetmesh::data_input {

namespace {
constexpr double infinity = std::numeric_limits<double>::infinity();
// Uniform grids stay bounded for any input: at most this many cells per axis.
constexpr int max_grid_cells_per_axis = 4096;

struct UniformGrid {
  BoundingBox box;
  double cell = 1;
  int nx = 1, ny = 1;
  UniformGrid(BoundingBox b, double cell_size) : box(b), cell(cell_size) {
    if (box.empty()) box.add({0, 0});
    cell = std::max(cell, std::max(box.width(), box.height()) / max_grid_cells_per_axis);
    if (!(cell > 0)) cell = 1;
    nx = std::max(1, int(std::ceil(box.width() / cell)) + 1);
    ny = std::max(1, int(std::ceil(box.height() / cell)) + 1);
  }
  int ix(double x) const { return std::clamp(int(std::floor((x - box.min.x) / cell)), 0, nx - 1); }
  int iy(double y) const { return std::clamp(int(std::floor((y - box.min.y) / cell)), 0, ny - 1); }
};
}  // namespace

SizeFunction::SizeFunction(BoundingBox box, double h0, double grading)
    : box_(box), h0_(h0), grading_(grading), min_h_(h0) {
  const UniformGrid grid(box_, h0_);
  box_ = grid.box;
  nx_ = grid.nx;
  ny_ = grid.ny;
}

std::size_t SizeFunction::cell_of(Vec2 p) const {
  UniformGrid grid(box_, h0_);
  return std::size_t(grid.iy(p.y)) * nx_ + grid.ix(p.x);
}

void SizeFunction::add_sample(Vec2 p, double h) {
  if (!(h < h0_)) return;
  min_h_ = std::min(min_h_, h);
  ++coarse_[coarse_key((long long)std::floor((p.x - box_.min.x) / coarse_cell()),
                        (long long)std::floor((p.y - box_.min.y) / coarse_cell()))];
  Cell& cell = cells_[cell_of(p)];
  cell.samples.push_back(int(samples_.size()));
  cell.min_h = std::min(cell.min_h, h);
  samples_.push_back({p, h});
}

double SizeFunction::operator()(Vec2 p) const {
  double h = h0_;
  if (samples_.empty()) return h;
  {
    const long long qx = (long long)std::floor((p.x - box_.min.x) / coarse_cell());
    const long long qy = (long long)std::floor((p.y - box_.min.y) / coarse_cell());
    bool near = false;
    for (long long y = qy - 1; y <= qy + 1 && !near; ++y)
      for (long long x = qx - 1; x <= qx + 1 && !near; ++x) near = coarse_.count(coarse_key(x, y)) > 0;
    if (!near) return h;
  }
  // A sample can lower h only within (h0 - h_i) / grading of itself.
  const UniformGrid grid(box_, h0_);
  const double reach = (h0_ - min_h_) / grading_;
  const int r = int(std::ceil(reach / grid.cell));
  const int cx = grid.ix(p.x), cy = grid.iy(p.y);
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return;
    const auto found = cells_.find(std::size_t(y) * nx_ + x);
    if (found == cells_.end()) return;
    const Cell& cell = found->second;
    // No sample of the cell can beat h when even its smallest value, at the cell's nearest point,
    // does not.
    const double gx = std::max({0.0, box_.min.x + x * grid.cell - p.x, p.x - (box_.min.x + (x + 1) * grid.cell)});
    const double gy = std::max({0.0, box_.min.y + y * grid.cell - p.y, p.y - (box_.min.y + (y + 1) * grid.cell)});
    if (cell.min_h + grading_ * std::sqrt(gx * gx + gy * gy) >= h) return;
    for (const int i : cell.samples) {
      const Sample& s = samples_[i];
      if (s.h >= h) continue;
      const Vec2 d = p - s.p;
      const double d2 = dot(d, d), reach_i = (h - s.h) / grading_;
      if (d2 >= reach_i * reach_i) continue;
      h = s.h + grading_ * std::sqrt(d2);
    }
  };
  // Rings of cells outward; ring k+1 lies at least k cells away, so stop once that cannot beat h.
  for (int k = 0; k <= r; ++k) {
    if (k >= 2 && min_h_ + grading_ * (k - 1) * grid.cell >= h) break;
    if (k == 0) { visit(cx, cy); continue; }
    for (int x = cx - k; x <= cx + k; ++x) { visit(x, cy - k); visit(x, cy + k); }
    for (int y = cy - k + 1; y <= cy + k - 1; ++y) { visit(cx - k, y); visit(cx + k, y); }
  }
  return h;
}

namespace {

// Bounded Dijkstra over the corner-vertex graph (pieces are its edges), cached per source vertex.
class BoundaryPaths {
 public:
  BoundaryPaths(const GapQueryInput& b, double cutoff) : b_(b), cutoff_(cutoff), adjacency_(b.vertex_count),
                                                         cache_(b.vertex_count) {
    for (std::size_t i = 0; i < b.piece_vertices.size(); ++i) {
      const auto [u, w] = b.piece_vertices[i];
      if (u == w) continue;
      adjacency_[u].push_back({w, b.piece_length[i]});
      adjacency_[w].push_back({u, b.piece_length[i]});
    }
  }

  double between_vertices(int u, int w) {
    if (u == w) return 0;
    auto& from_u = distances_from(u);
    const auto it = from_u.find(w);
    return it == from_u.end() ? infinity : it->second;
  }

  // Shortest path along the boundary between two located points (infinity beyond the cutoff).
  double between(BoundaryLocation p, BoundaryLocation q) {
    if (p.piece < 0 || q.piece < 0) return infinity;
    double best = infinity;
    if (p.piece == q.piece) {
      const double d = std::fabs(p.s - q.s);
      best = b_.piece_closed[p.piece] ? std::min(d, b_.piece_length[p.piece] - d) : d;
    }
    const double lp = b_.piece_length[p.piece], lq = b_.piece_length[q.piece];
    const std::array<std::pair<int, double>, 2> ends_p{{{b_.piece_vertices[p.piece][0], p.s},
                                                        {b_.piece_vertices[p.piece][1], lp - p.s}}};
    const std::array<std::pair<int, double>, 2> ends_q{{{b_.piece_vertices[q.piece][0], q.s},
                                                        {b_.piece_vertices[q.piece][1], lq - q.s}}};
    for (const auto& [u, du] : ends_p)
      for (const auto& [w, dw] : ends_q) best = std::min(best, du + between_vertices(u, w) + dw);
    return best;
  }

 private:
  const std::unordered_map<int, double>& distances_from(int source) {
    if (cache_[source]) return *cache_[source];
    // Bounded memory: on a finely divided boundary every vertex reaches hundreds of others within
    // the cutoff. Samples are visited along the boundary, so dropping the whole cache when it is
    // full costs little recomputation. (No caller holds a reference across calls.)
    if (cached_entries_ > max_cached_entries) {
      for (auto& c : cache_) c.reset();
      cached_entries_ = 0;
    }
    auto& cached = cache_[source];
    cached = std::make_unique<std::unordered_map<int, double>>();
    auto& dist = *cached;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[source] = 0;
    queue.push({0, source});
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist[u]) continue;
      for (const auto& [w, len] : adjacency_[u]) {
        const double nd = d + len;
        if (nd > cutoff_) continue;
        const auto it = dist.find(w);
        if (it == dist.end() || nd < it->second) {
          dist[w] = nd;
          queue.push({nd, w});
        }
      }
    }
    cached_entries_ += dist.size();
    return dist;
  }

  static constexpr std::size_t max_cached_entries = 1'000'000;  // about 50 MB of map nodes
  const GapQueryInput& b_;
  std::size_t cached_entries_ = 0;
  double cutoff_;
  std::vector<std::vector<std::pair<int, double>>> adjacency_;
  std::vector<std::unique_ptr<std::unordered_map<int, double>>> cache_;
};

}  // namespace

std::vector<GapWidth> gap_widths(const GapQueryInput& boundary, const std::vector<GapSample>& samples,
                                 double search_radius, const FeatureSizeOptions& options) {
  std::vector<GapWidth> widths(samples.size(), GapWidth{infinity, false});
  if (boundary.segments.empty()) return widths;
  BoundingBox box = bounding_box(boundary.points);
  for (const GapSample& s : samples) box.add(s.p);
  // Cells of a quarter of the search radius: dense boundaries put few segments in each.
  const UniformGrid grid(box, 0.25 * search_radius);
  // Only cells that hold segments exist: memory follows the boundary, not its bounding box.
  std::unordered_map<std::size_t, std::vector<int>> cells;
  for (std::size_t i = 0; i < boundary.segments.size(); ++i) {
    const Vec2 a = boundary.points[boundary.segments[i][0]], b = boundary.points[boundary.segments[i][1]];
    for (int y = grid.iy(std::min(a.y, b.y)); y <= grid.iy(std::max(a.y, b.y)); ++y)
      for (int x = grid.ix(std::min(a.x, b.x)); x <= grid.ix(std::max(a.x, b.x)); ++x)
        cells[std::size_t(y) * grid.nx + x].push_back(int(i));
  }
  const std::vector<int> no_segments;
  auto cell_segments = [&](std::size_t key) -> const std::vector<int>& {
    const auto it = cells.find(key);
    return it == cells.end() ? no_segments : it->second;
  };
  BoundaryPaths paths(boundary, options.path_ratio * search_radius);
  // Points this close along the boundary are the same point.
  constexpr double contact_tolerance_rel = 1e-9;
  // Far from the origin the rounding of the coordinates themselves sets the floor (at 1e9 a sample
  // on a segment sits ~1e-7 off it), so the tolerance is also relative to the largest coordinate.
  double max_abs_coordinate = 0;
  for (const Vec2& p : boundary.points) max_abs_coordinate = std::max({max_abs_coordinate, std::fabs(p.x), std::fabs(p.y)});
  const double contact = std::max(contact_tolerance_rel * search_radius,
                                  64 * std::numeric_limits<double>::epsilon() * max_abs_coordinate);
  std::vector<std::size_t> seen(boundary.segments.size(), 0);
  std::size_t stamp = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const GapSample& sample = samples[k];
    ++stamp;
    const double radius = std::min(search_radius, sample.radius);
    const int cx = grid.ix(sample.p.x), cy = grid.iy(sample.p.y);
    const int r = std::max(1, int(std::ceil(radius / grid.cell)));
    double best = infinity, best2 = radius * radius;
    bool connected = false;
    for (int y = std::max(0, cy - r); y <= std::min(grid.ny - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(grid.nx - 1, cx + r); ++x)
        for (const int i : cell_segments(std::size_t(y) * grid.nx + x)) {
          if (seen[i] == stamp) continue;
          seen[i] = stamp;
          const Vec2 a = boundary.points[boundary.segments[i][0]], b = boundary.points[boundary.segments[i][1]];
          const Vec2 ab = b - a;
          const double len2 = dot(ab, ab);
          const double t = len2 > 0 ? std::clamp(dot(sample.p - a, ab) / len2, 0.0, 1.0) : 0.0;
          const Vec2 pq = a + ab * t - sample.p;
          const double d2 = dot(pq, pq);
          if (!(d2 < best2)) continue;
          const double d = std::sqrt(d2);
          const BoundaryLocation qa = boundary.segment_start[i], qb = boundary.segment_end[i];
          const BoundaryLocation where_q{qa.piece, qa.s + (qb.s - qa.s) * t};
          // Rounding makes the sample's own segment sit a hair away: allow contact_tolerance.
          const double path = paths.between(sample.where, where_q);
          if (path <= options.path_ratio * d + contact) continue;
          best = d;
          best2 = d2;
          connected = path <= options.path_ratio * search_radius;
        }
    widths[k] = {best, connected};
  }
  return widths;
}

}  // namespace offsetmesh::data_input
