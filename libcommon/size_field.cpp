#include "libcommon/size_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "libcommon/error.hpp"

namespace offsetmesh {

namespace {

// About this many triangles per bucket-grid cell on average.
constexpr double triangles_per_cell = 1.0;
// Steps of the walk from the previous query's triangle before falling back to the bucket grid.
constexpr int max_walk_steps = 12;

// Closest point to p on segment ab, as the parameter t in [0, 1].
double closest_parameter(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  return len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
}

// Weights >= 0 summing to 1 from barycentric coordinates within the inside tolerance.
void clamp_weights(const double l[3], std::array<double, 3>& w) {
  for (int k = 0; k < 3; ++k) w[k] = std::max(l[k], 0.0);
  const double s = w[0] + w[1] + w[2];
  for (double& x : w) x /= s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// TriangleLocator

TriangleLocator::TriangleLocator(std::vector<Vec2> nodes, std::vector<std::array<int, 3>> triangles)
    : nodes_(std::move(nodes)), triangles_(std::move(triangles)) {
  check_triangulation();
  size_bucket_grid();
  find_neighbours();
  fill_bucket_grid();
}

TriangleLocator::TriangleLocator(const TriangleLocator& other)
    : nodes_(other.nodes_),
      triangles_(other.triangles_),
      box_(other.box_),
      nx_(other.nx_),
      ny_(other.ny_),
      cell_w_(other.cell_w_),
      cell_h_(other.cell_h_),
      cell_start_(other.cell_start_),
      cell_triangles_(other.cell_triangles_),
      neighbours_(other.neighbours_) {}

void TriangleLocator::check_triangulation() {
  require(!triangles_.empty(), "size field: the background triangulation has no triangles");
  for (const auto& t : triangles_)
    for (int v : t) {
      if (v < 0 || static_cast<std::size_t>(v) >= nodes_.size())  // the message built only on failure
        throw InputError("size field: a triangle refers to node " + std::to_string(v) + " of " +
                         std::to_string(nodes_.size()));
      box_.add(nodes_[v]);
    }
}

// Bucket grid: square-ish cells, about one triangle per cell.
void TriangleLocator::size_bucket_grid() {
  const double w = std::max(box_.width(), 1e-300), h = std::max(box_.height(), 1e-300);
  const double cells = std::max(1.0, static_cast<double>(triangles_.size()) / triangles_per_cell);
  const double cell = std::sqrt(w * h / cells);
  nx_ = std::clamp(static_cast<int>(std::ceil(w / cell)), 1, 1 << 14);
  ny_ = std::clamp(static_cast<int>(std::ceil(h / cell)), 1, 1 << 14);
  cell_w_ = w / nx_;
  cell_h_ = h / ny_;
}

// The cells triangle t's box covers that the triangle actually meets (box-triangle separating axis
// on the three edge normals), so long thin triangles do not fill the whole grid.
template <class Visit>
void TriangleLocator::for_each_cell_met(int t, Visit&& visit) const {
  const Vec2 a = nodes_[triangles_[t][0]], b = nodes_[triangles_[t][1]], c = nodes_[triangles_[t][2]];
  BoundingBox tb;
  tb.add(a); tb.add(b); tb.add(c);
  const int x0 = std::clamp(static_cast<int>((tb.min.x - box_.min.x) / cell_w_), 0, nx_ - 1);
  const int x1 = std::clamp(static_cast<int>((tb.max.x - box_.min.x) / cell_w_), 0, nx_ - 1);
  const int y0 = std::clamp(static_cast<int>((tb.min.y - box_.min.y) / cell_h_), 0, ny_ - 1);
  const int y1 = std::clamp(static_cast<int>((tb.max.y - box_.min.y) / cell_h_), 0, ny_ - 1);
  const bool small = (x1 - x0 + 1) * (y1 - y0 + 1) <= 4;
  const Vec2 corners[3] = {a, b, c};
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      bool meets = true;
      if (!small) {
        const double cx0 = box_.min.x + ix * cell_w_, cy0 = box_.min.y + iy * cell_h_;
        const Vec2 box_corners[4] = {{cx0, cy0}, {cx0 + cell_w_, cy0}, {cx0, cy0 + cell_h_}, {cx0 + cell_w_, cy0 + cell_h_}};
        for (int e = 0; e < 3 && meets; ++e) {
          const Vec2 p = corners[e], q = corners[(e + 1) % 3], r = corners[(e + 2) % 3];
          const double side = orient2d(p, q, r);
          // The cell lies strictly on the far side of edge pq from r: separated.
          bool all_out = true;
          for (const Vec2& bc : box_corners) {
            const double o = orient2d(p, q, bc);
            if (side > 0 ? o >= 0 : o <= 0) { all_out = false; break; }
          }
          if (all_out) meets = false;
        }
      }
      if (meets) visit(iy * nx_ + ix);
    }
}

// Triangle adjacency by sorting undirected edge keys.
void TriangleLocator::find_neighbours() {
  neighbours_.assign(triangles_.size() * 3, -1);
  struct EdgeRef { std::uint64_t key; int slot; };
  std::vector<EdgeRef> refs;
  refs.reserve(triangles_.size() * 3);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = triangles_[t][(k + 1) % 3], b = triangles_[t][(k + 2) % 3];
      if (a > b) std::swap(a, b);
      refs.push_back({(static_cast<std::uint64_t>(a) << 32) | b, 3 * t + k});
    }
  std::sort(refs.begin(), refs.end(), [](const EdgeRef& x, const EdgeRef& y) { return x.key < y.key; });
  for (std::size_t i = 0; i + 1 < refs.size(); ++i)
    if (refs[i].key == refs[i + 1].key) {
      neighbours_[refs[i].slot] = refs[i + 1].slot / 3;
      neighbours_[refs[i + 1].slot] = refs[i].slot / 3;
      ++i;
    }
}

// Two passes over the cells each triangle meets: count, then fill (CSR).
void TriangleLocator::fill_bucket_grid() {
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) for_each_cell_met(t, [&](int c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_triangles_.resize(cell_start_.back());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) for_each_cell_met(t, [&](int c) { cell_triangles_[fill[c]++] = t; });
}

bool TriangleLocator::barycentric_in(int t, Vec2 p, double l[3]) const {
  const Vec2 a = nodes_[triangles_[t][0]], b = nodes_[triangles_[t][1]], c = nodes_[triangles_[t][2]];
  const double area = orient2d(a, b, c);
  if (area == 0) {
    l[0] = l[1] = l[2] = -1;  // degenerate: contains nothing; the walk steps on
    return false;
  }
  l[0] = orient2d(p, b, c) / area;
  l[1] = orient2d(a, p, c) / area;
  l[2] = 1.0 - l[0] - l[1];
  return l[0] >= -inside_tolerance && l[1] >= -inside_tolerance && l[2] >= -inside_tolerance;
}

// Ring search around cell (cx, cy). A triangle listed only in cells of ring >= r is at least
// (r - 1) * min(cell_w_, cell_h_) from p (its nearest point to p lies in a cell it meets), also when
// p is outside the grid and (cx, cy) is the clamped cell.
int TriangleLocator::nearest_triangle(Vec2 p, int cx, int cy, double* distance_out) const {
  double best = std::numeric_limits<double>::infinity();
  int best_t = -1;
  const double ring_step = std::min(cell_w_, cell_h_);
  const int max_ring = std::max(nx_, ny_);
  for (int r = 0; r <= max_ring; ++r) {
    if (best_t >= 0 && (r - 1) * ring_step > best) break;
    for (int iy = cy - r; iy <= cy + r; ++iy) {
      if (iy < 0 || iy >= ny_) continue;
      const bool edge_row = (iy == cy - r || iy == cy + r);
      for (int ix = cx - r; ix <= cx + r; ix += (edge_row ? 1 : 2 * r)) {
        if (ix >= 0 && ix < nx_) {
          const int c = iy * nx_ + ix;
          for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const int t = cell_triangles_[k];
            const Vec2 a = nodes_[triangles_[t][0]], b = nodes_[triangles_[t][1]], cc = nodes_[triangles_[t][2]];
            double l[3];
            double d;
            if (barycentric_in(t, p, l)) {
              d = 0;
            } else {
              d = std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, cc), point_segment_distance(p, cc, a)});
            }
            if (d < best) { best = d; best_t = t; }
          }
        }
        if (r == 0) break;
      }
    }
  }
  *distance_out = best;
  return best_t;
}

int TriangleLocator::walk_from_hint(Vec2 p, double l[3]) const {
  int t = hint_.load(std::memory_order_relaxed);
  if (t < 0 || t >= static_cast<int>(triangles_.size())) t = 0;
  for (int step = 0; step < max_walk_steps; ++step) {
    if (barycentric_in(t, p, l)) return t;
    // Cross the edge opposite the most negative barycentric coordinate.
    int k = 0;
    if (l[1] < l[k]) k = 1;
    if (l[2] < l[k]) k = 2;
    const int next = neighbours_[3 * t + k];
    if (next < 0) return -1;  // p is beyond the hull on this side: leave it to the grid
    t = next;
  }
  return -1;
}

FieldLocation TriangleLocator::locate(Vec2 p) const {
  FieldLocation at;
  double l[3];
  if (const int t = walk_from_hint(p, l); t >= 0) {
    hint_.store(t, std::memory_order_relaxed);
    at.triangle = t;
    clamp_weights(l, at.weight);
    return at;
  }
  const int cx = std::clamp(static_cast<int>(std::floor((p.x - box_.min.x) / cell_w_)), 0, nx_ - 1);
  const int cy = std::clamp(static_cast<int>(std::floor((p.y - box_.min.y) / cell_h_)), 0, ny_ - 1);
  const int c = cy * nx_ + cx;
  for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
    if (barycentric_in(cell_triangles_[k], p, l)) {
      at.triangle = cell_triangles_[k];
      clamp_weights(l, at.weight);
      hint_.store(at.triangle, std::memory_order_relaxed);
      return at;
    }
  double d = 0;
  const int t = nearest_triangle(p, cx, cy, &d);
  at.triangle = t;
  if (barycentric_in(t, p, l)) {  // inside after all (a cell the bucket rounding missed): l within tolerance
    at.weight = {l[0], l[1], l[2]};
    return at;
  }
  // Outside: the weights of t's point nearest to p.
  const Vec2 v[3] = {nodes_[triangles_[t][0]], nodes_[triangles_[t][1]], nodes_[triangles_[t][2]]};
  double best = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const Vec2 a = v[e], b = v[(e + 1) % 3];
    const double s = closest_parameter(p, a, b);
    const double dist = distance(p, a + (b - a) * s);
    if (dist < best) {
      best = dist;
      at.weight[e] = 1 - s; at.weight[(e + 1) % 3] = s; at.weight[(e + 2) % 3] = 0;
    }
  }
  at.distance = best > 0 ? best : std::numeric_limits<double>::min();
  return at;
}

// ---------------------------------------------------------------------------------------------
// Interpolation

double interpolate(const TriangleLocator& locator, const FieldLocation& at, const std::vector<double>& values) {
  const auto& t = locator.triangles()[at.triangle];
  return at.weight[0] * values[t[0]] + at.weight[1] * values[t[1]] + at.weight[2] * values[t[2]];
}

void interpolate(const TriangleLocator& locator, const FieldLocation& at, const std::vector<double>& values,
                 int components, double* out) {
  const auto& t = locator.triangles()[at.triangle];
  const std::size_t m = static_cast<std::size_t>(components);
  for (std::size_t c = 0; c < m; ++c)
    out[c] = at.weight[0] * values[m * t[0] + c] + at.weight[1] * values[m * t[1] + c] + at.weight[2] * values[m * t[2] + c];
}

// ---------------------------------------------------------------------------------------------
// P1Field

P1Field::P1Field(std::vector<Vec2> nodes, std::vector<std::array<int, 3>> triangles, std::vector<double> values)
    : locator_(std::move(nodes), std::move(triangles)) {
  replace_values(std::move(values));
}

void P1Field::replace_values(std::vector<double> values) {
  require(values.size() == locator_.nodes().size(), "size field: " + std::to_string(values.size()) + " values for " +
                                                        std::to_string(locator_.nodes().size()) + " nodes");
  values_ = std::move(values);
  note_if_constant();
}

// A uniform field (the geometric field of a uniformly split boundary) needs no location.
void P1Field::note_if_constant() {
  constant_.reset();
  if (!values_.empty() && std::all_of(values_.begin(), values_.end(), [&](double v) { return v == values_.front(); }))
    constant_ = values_.front();
}

double P1Field::value_at(Vec2 p) const {
  if (constant_) return *constant_;
  return interpolate(locator_, locator_.locate(p), values_);
}

// ---------------------------------------------------------------------------------------------
// Gradation

namespace {

// Node -> neighbours along the triangles' edges, CSR (start #N+1, each node's neighbours sorted).
struct Adjacency {
  std::vector<std::size_t> start;
  std::vector<int> next;
};

Adjacency edge_adjacency(std::size_t n, const std::vector<std::array<int, 3>>& triangles) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(triangles.size() * 6);
  for (const auto& t : triangles)
    for (int e = 0; e < 3; ++e) {
      edges.emplace_back(t[e], t[(e + 1) % 3]);
      edges.emplace_back(t[(e + 1) % 3], t[e]);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Adjacency a;
  a.start.assign(n + 1, 0);
  for (const auto& e : edges) ++a.start[e.first + 1];
  for (std::size_t i = 1; i <= n; ++i) a.start[i] += a.start[i - 1];
  a.next.reserve(edges.size());
  for (const auto& e : edges) a.next.push_back(e.second);
  return a;
}

void check_gradation_input(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                           const std::vector<double>& h, double slope) {
  require(std::isfinite(slope) && slope >= 0,
          "gradation: the slope must be finite and >= 0 (|grad h| <= slope), got " + std::to_string(slope));
  require(h.size() == nodes.size(),
          "gradation: " + std::to_string(h.size()) + " sizes for " + std::to_string(nodes.size()) + " nodes");
  for (const auto& t : triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= nodes.size())
        throw InputError("gradation: a triangle refers to node " + std::to_string(v) + " of " + std::to_string(nodes.size()));
}

// Dijkstra keyed by h from the given start nodes: the smallest sizes propagate first.
void sweep(const std::vector<Vec2>& nodes, const Adjacency& a, std::vector<double>& h, double slope,
           const std::vector<int>& starts) {
  using Item = std::pair<double, int>;  // (size, node), smallest first
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int i : starts) queue.emplace(h[i], i);
  std::vector<char> done(nodes.size(), 0);
  while (!queue.empty()) {
    const auto [hi, i] = queue.top();
    queue.pop();
    if (done[i] || hi > h[i]) continue;  // settled, or a stale entry (i was lowered after it was queued)
    done[i] = 1;
    for (std::size_t k = a.start[i]; k < a.start[i + 1]; ++k) {
      const int j = a.next[k];
      const double bound = hi + slope * distance(nodes[i], nodes[j]);
      if (bound < h[j]) {
        h[j] = bound;
        queue.emplace(bound, j);
      }
    }
  }
}

}  // namespace

void limit_gradation(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                     std::vector<double>& h, double slope) {
  check_gradation_input(nodes, triangles, h, slope);
  if (slope == 0 || h.empty()) return;
  std::vector<int> all(nodes.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  sweep(nodes, edge_adjacency(nodes.size(), triangles), h, slope, all);
}

void propagate_gradation(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                         std::vector<double>& h, double slope, const std::vector<int>& lowered) {
  check_gradation_input(nodes, triangles, h, slope);
  if (slope == 0 || lowered.empty()) return;
  for (int i : lowered)
    require(i >= 0 && static_cast<std::size_t>(i) < nodes.size(), "gradation: node " + std::to_string(i) + " out of range");
  sweep(nodes, edge_adjacency(nodes.size(), triangles), h, slope, lowered);
}

std::vector<char> boundary_nodes(std::size_t node_count, const std::vector<std::array<int, 3>>& triangles) {
  std::vector<std::uint64_t> keys;
  keys.reserve(triangles.size() * 3);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = static_cast<std::uint32_t>(t[k]), b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      keys.push_back((std::min(a, b) << 32) | std::max(a, b));
    }
  std::sort(keys.begin(), keys.end());
  std::vector<char> on(node_count, 0);
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i == 1) {
      const std::size_t a = keys[i] >> 32, b = keys[i] & 0xffffffffu;
      if (a < node_count) on[a] = 1;
      if (b < node_count) on[b] = 1;
    }
    i = j;
  }
  return on;
}

}  // namespace offsetmesh
