#include "tools/data_input/feature_size.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <queue>
#include <unordered_map>

#include <boost/function_output_iterator.hpp>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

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

// Shortest paths along the boundary. Pieces that meet at a vertex of degree 2 (a polyline's
// vertices, a chain of arcs) are fused into chains with a running arc length, so a path inside one
// chain is a subtraction; Dijkstra (bounded by the cutoff, cached per source) runs only over the
// junctions, the vertices where the boundary branches or ends. A loop of 10^6 polyline vertices is
// then one closed chain with no junction, instead of a graph in which every source reaches the
// 10^4..10^5 vertices within the cutoff.
class BoundaryPaths {
 public:
  BoundaryPaths(const GapQueryInput& b, double cutoff) : b_(b), cutoff_(cutoff), adjacency_(b.vertex_count),
                                                         cache_(b.vertex_count) {
    build_chains();
    for (std::size_t c = 0; c < chains_.size(); ++c) {
      const Chain& chain = chains_[c];
      if (chain.closed || chain.start == chain.end) continue;
      adjacency_[chain.start].push_back({chain.end, chain.length});
      adjacency_[chain.end].push_back({chain.start, chain.length});
    }
  }

  // Shortest path along the boundary between two located points (infinity beyond the cutoff).
  double between(BoundaryLocation p, BoundaryLocation q) {
    if (p.piece < 0 || q.piece < 0) return infinity;
    const ChainLocation cp = locate(p), cq = locate(q);
    const Chain& chain_p = chains_[cp.chain];
    const Chain& chain_q = chains_[cq.chain];
    double best = infinity;
    if (cp.chain == cq.chain) {
      const double d = std::fabs(cp.s - cq.s);
      best = chain_p.closed ? std::min(d, chain_p.length - d) : d;
      if (chain_p.closed) return best;  // a closed chain touches nothing else
    }
    if (chain_p.closed || chain_q.closed) return best;
    const std::array<std::pair<int, double>, 2> ends_p{{{chain_p.start, cp.s}, {chain_p.end, chain_p.length - cp.s}}};
    const std::array<std::pair<int, double>, 2> ends_q{{{chain_q.start, cq.s}, {chain_q.end, chain_q.length - cq.s}}};
    for (const auto& [u, du] : ends_p) {
      if (du >= best) continue;
      for (const auto& [w, dw] : ends_q) best = std::min(best, du + between_vertices(u, w) + dw);
    }
    return best;
  }

 private:
  struct Chain {
    int start = -1, end = -1;  // junction vertices (equal for a loop through one junction)
    double length = 0;
    bool closed = false;       // a loop with no junction: touches no other chain
  };
  struct PieceInChain {
    int chain = -1;
    double offset = 0;  // arc length of the piece's start (reversed: of its end) along the chain
    bool reversed = false;
  };
  struct ChainLocation {
    int chain;
    double s;
  };

  ChainLocation locate(BoundaryLocation p) const {
    const PieceInChain& pc = piece_chain_[p.piece];
    const double s = pc.reversed ? b_.piece_length[p.piece] - p.s : p.s;
    return {pc.chain, pc.offset + s};
  }

  void build_chains() {
    const std::size_t n_pieces = b_.piece_vertices.size();
    piece_chain_.assign(n_pieces, {});
    std::vector<int> degree(b_.vertex_count, 0);
    std::vector<std::vector<int>> incident(b_.vertex_count);
    for (std::size_t i = 0; i < n_pieces; ++i) {
      const auto [u, w] = b_.piece_vertices[i];
      if (u == w) {  // a closed piece counts twice at its vertex: anything else there makes a junction
        degree[u] += 2;
        continue;
      }
      ++degree[u];
      ++degree[w];
      incident[u].push_back(int(i));
      incident[w].push_back(int(i));
    }
    auto other_piece = [&](int v, int piece) {
      return incident[v][0] == piece ? incident[v][1] : incident[v][0];
    };
    for (std::size_t first = 0; first < n_pieces; ++first) {
      if (piece_chain_[first].chain >= 0) continue;
      const int id = int(chains_.size());
      chains_.push_back({});
      Chain& chain = chains_.back();
      const auto [u0, w0] = b_.piece_vertices[first];
      if (u0 == w0) {  // a closed piece (circle, closed spline) is a chain of its own
        chain = {u0, u0, b_.piece_length[first], degree[u0] == 2};
        piece_chain_[first] = {id, 0.0, false};
        continue;
      }
      // Walk back from the first piece's start to the chain's start (a junction, or all the way
      // round a loop of degree-2 vertices), then forwards laying out the offsets.
      int piece = int(first), at = u0;  // `at`: the vertex behind `piece` in the walking direction
      bool loop = false;
      while (degree[at] == 2) {
        const int prev = other_piece(at, piece);
        const auto [a, c] = b_.piece_vertices[prev];
        const int behind = a == at ? c : a;
        piece = prev;
        at = behind;
        if (piece == int(first)) { loop = true; break; }
      }
      // Now walk forwards from vertex `at` through `piece`.
      if (loop) { piece = int(first); at = u0; }
      chain.start = at;
      chain.closed = loop;
      double offset = 0;
      for (;;) {
        const auto [a, c] = b_.piece_vertices[piece];
        const bool reversed = a != at;
        piece_chain_[piece] = {id, offset, reversed};
        offset += b_.piece_length[piece];
        at = reversed ? a : c;
        if (degree[at] != 2) break;
        const int next = other_piece(at, piece);
        if (piece_chain_[next].chain >= 0) break;  // back at the start of a loop
        piece = next;
      }
      chain.end = loop ? chain.start : at;
      chain.length = offset;
    }
  }

  double between_vertices(int u, int w) {
    if (u == w) return 0;
    auto& from_u = distances_from(u);
    const auto it = from_u.find(w);
    return it == from_u.end() ? infinity : it->second;
  }

  const std::unordered_map<int, double>& distances_from(int source) {
    if (cache_[source]) return *cache_[source];
    // Bounded memory: dropping the whole cache when it is full costs little recomputation, since
    // samples are visited along the boundary. (No caller holds a reference across calls.)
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
  std::vector<Chain> chains_;
  std::vector<PieceInChain> piece_chain_;
  std::vector<std::vector<std::pair<int, double>>> adjacency_;  // junction graph: chains as edges
  std::vector<std::unique_ptr<std::unordered_map<int, double>>> cache_;
};

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using RPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using RBox = bg::model::box<RPoint>;

}  // namespace

struct SegmentBoxes::Tree {
  bgi::rtree<std::pair<RBox, int>, bgi::rstar<16>> rtree;
};

SegmentBoxes::SegmentBoxes(const std::vector<Vec2>& points, const std::vector<std::array<int, 2>>& segments) {
  std::vector<std::pair<RBox, int>> boxes;
  boxes.reserve(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Vec2 a = points[segments[i][0]], b = points[segments[i][1]];
    boxes.push_back({RBox(RPoint(std::min(a.x, b.x), std::min(a.y, b.y)), RPoint(std::max(a.x, b.x), std::max(a.y, b.y))), int(i)});
  }
  tree_ = std::make_unique<Tree>(Tree{{boxes.begin(), boxes.end()}});
}

SegmentBoxes::~SegmentBoxes() = default;

void SegmentBoxes::boxes_near(Vec2 p, double radius, std::vector<int>& out) const {
  const RBox query(RPoint(p.x - radius, p.y - radius), RPoint(p.x + radius, p.y + radius));
  tree_->rtree.query(bgi::intersects(query), boost::make_function_output_iterator(
                                                 [&](const std::pair<RBox, int>& v) { out.push_back(v.second); }));
}

std::vector<GapWidth> gap_widths(const GapQueryInput& boundary, const std::vector<GapSample>& samples,
                                 double search_radius, const FeatureSizeOptions& options) {
  std::vector<GapWidth> widths(samples.size(), GapWidth{infinity, false});
  if (boundary.segments.empty()) return widths;
  const SegmentBoxes tree(boundary.points, boundary.segments);
  BoundaryPaths paths(boundary, options.path_ratio * search_radius);
  // Points this close along the boundary are the same point.
  constexpr double contact_tolerance_rel = 1e-9;
  // Far from the origin the rounding of the coordinates themselves sets the floor (at 1e9 a sample
  // on a segment sits ~1e-7 off it), so the tolerance is also relative to the largest coordinate.
  double max_abs_coordinate = 0;
  for (const Vec2& p : boundary.points) max_abs_coordinate = std::max({max_abs_coordinate, std::fabs(p.x), std::fabs(p.y)});
  const double contact = std::max(contact_tolerance_rel * search_radius,
                                  64 * std::numeric_limits<double>::epsilon() * max_abs_coordinate);
  std::vector<int> candidates;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const GapSample& sample = samples[k];
    const double radius = std::min(search_radius, sample.radius);
    candidates.clear();
    tree.boxes_near(sample.p, radius, candidates);
    // Segment order, so that ties between equally near segments go the same way on every machine.
    std::sort(candidates.begin(), candidates.end());
    double best = infinity, best2 = radius * radius;
    bool connected = false;
    for (const int i : candidates) {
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
