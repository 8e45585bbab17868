#include "tools/pre_process/face_extraction.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "libcommon/error.hpp"
#include "tools/pre_process/exact_predicates.hpp"

namespace offsetmesh::pre_process {

void AreaSum::add_edge(Vec2 a, Vec2 b) {
  if (!has_origin_) {
    origin_ = a;
    has_origin_ = true;
  }
  const double term = cross(a - origin_, b - origin_);
  // Neumaier's compensated summation.
  const double t = sum_ + term;
  compensation_ += std::fabs(sum_) >= std::fabs(term) ? (sum_ - t) + term : (term - t) + sum_;
  sum_ = t;
}

void AreaSum::add_loop(const std::vector<Vec2>& loop) {
  for (std::size_t i = 0; i < loop.size(); ++i) add_edge(loop[i], loop[(i + 1) % loop.size()]);
}

namespace {

// Counter-clockwise order of directions from a common vertex v, starting at the +x axis. Exact.
struct AngularLess {
  const std::vector<Vec2>& points;
  Vec2 v;
  static bool upper(Vec2 v, Vec2 p) { return p.y > v.y || (p.y == v.y && p.x > v.x); }
  bool operator()(int p_id, int q_id) const {
    const Vec2 p = points[p_id], q = points[q_id];
    const bool up = upper(v, p), uq = upper(v, q);
    if (up != uq) return up;
    return orientation_sign(v, p, q) > 0;
  }
};

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

}  // namespace

PlanarFaces::PlanarFaces(const SegmentGraph& graph) : graph_(graph) {
  order_half_edges();                                       // 1. angular order around each vertex
  trace_cycles();                                           // 2. next(h) and its cycles
  const std::vector<int> component_outer = find_components();  // 3. connected components
  make_faces(component_outer);                              // 4. bounded faces
  nest_components(component_outer);                         // 5. nesting
}

// Angular order of the outgoing half-edges around each vertex.
void PlanarFaces::order_half_edges() {
  const int n_half = 2 * static_cast<int>(graph_.edges.size());
  const int n_points = static_cast<int>(graph_.points.size());
  const std::vector<Vec2>& P = graph_.points;
  outgoing_.assign(n_points, {});
  for (int h = 0; h < n_half; ++h) outgoing_[tail(h)].push_back(h);
  position_.assign(n_half, 0);
  for (int v = 0; v < n_points; ++v) {
    auto& around = outgoing_[v];
    if (around.size() > 1) {
      const AngularLess less{P, P[v]};
      std::sort(around.begin(), around.end(), [&](int g, int h) { return less(head(g), head(h)); });
    }
    for (int k = 0; k < static_cast<int>(around.size()); ++k) position_[around[k]] = k;
  }
}

// next(h): clockwise neighbour of twin(h) at head(h); cycles of next, with their areas.
void PlanarFaces::trace_cycles() {
  const int n_half = 2 * static_cast<int>(graph_.edges.size());
  const std::vector<Vec2>& P = graph_.points;
  next_.assign(n_half, -1);
  for (int h = 0; h < n_half; ++h) next_[h] = next_skipping(h, [](int) { return false; });
  cycle_of_.assign(n_half, -1);
  for (int h = 0; h < n_half; ++h) {
    if (cycle_of_[h] >= 0) continue;
    const int c = static_cast<int>(cycles_.size());
    cycles_.emplace_back();
    AreaSum area;
    for (int g = h; cycle_of_[g] < 0; g = next_[g]) {
      cycle_of_[g] = c;
      cycles_[c].push_back(g);
      area.add_edge(P[tail(g)], P[head(g)]);
    }
    cycle_area_.push_back(area.value());
  }
}

// Connected components (edge_component_); returns each one's outer cycle, its most negative one.
std::vector<int> PlanarFaces::find_components() {
  const int n_edges = static_cast<int>(graph_.edges.size());
  const int n_points = static_cast<int>(graph_.points.size());
  DisjointSets sets(n_points);
  for (const GraphEdge& e : graph_.edges) sets.unite(e.a, e.b);
  std::vector<int> component_of_root(n_points, -1);
  int n_components = 0;
  edge_component_.assign(n_edges, -1);
  for (int e = 0; e < n_edges; ++e) {
    const int root = sets.find(graph_.edges[e].a);
    if (component_of_root[root] < 0) component_of_root[root] = n_components++;
    edge_component_[e] = component_of_root[root];
  }
  std::vector<int> component_outer(n_components, -1);
  for (int c = 0; c < cycle_count(); ++c) {
    int& outer = component_outer[edge_component_[cycles_[c][0] >> 1]];
    if (outer < 0 || cycle_area_[c] < cycle_area_[outer]) outer = c;
  }
  return component_outer;
}

// Bounded faces: every cycle that is not a component's outer cycle.
void PlanarFaces::make_faces(const std::vector<int>& component_outer) {
  cycle_face_.assign(cycle_count(), unbounded_face);
  std::vector<char> is_outer(cycle_count(), 0);
  for (int c : component_outer) is_outer[c] = 1;
  for (int c = 0; c < cycle_count(); ++c)
    if (!is_outer[c]) {
      cycle_face_[c] = static_cast<int>(face_outer_cycle_.size());
      face_outer_cycle_.push_back(c);
    }
  face_hole_cycles_.assign(face_count(), {});
}

// Nesting: the face enclosing each component, found from its leftmost (then lowest) vertex by a
// ray to the left. A ray that hits another component's outer cycle means "same enclosing face as
// that component", which has a strictly smaller leftmost x and so is resolved first.
void PlanarFaces::nest_components(const std::vector<int>& component_outer) {
  const int n_components = static_cast<int>(component_outer.size());
  const std::vector<Vec2>& P = graph_.points;
  segments_.reserve(graph_.edges.size());
  for (const GraphEdge& e : graph_.edges) segments_.emplace_back(e.a, e.b);
  grid_ = std::make_unique<SegmentGrid>(P, segments_);
  std::vector<int> leftmost(n_components, -1);
  for (const GraphEdge& e : graph_.edges)
    for (int v : {e.a, e.b}) {
      int& l = leftmost[edge_component_[&e - graph_.edges.data()]];
      if (l < 0 || P[v].x < P[l].x || (P[v].x == P[l].x && P[v].y < P[l].y)) l = v;
    }
  std::vector<int> order(n_components);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Vec2 pa = P[leftmost[a]], pb = P[leftmost[b]];
    return pa.x != pb.x ? pa.x < pb.x : pa.y < pb.y;
  });
  std::vector<int> container(n_components, unbounded_face);
  for (int comp : order) {
    const int hit = cast_left(P[leftmost[comp]], comp);
    container[comp] = hit < 0 ? unbounded_face : cycle_face_[cycle_of_[hit]];
    cycle_face_[component_outer[comp]] = container[comp];
    if (container[comp] >= 0) face_hole_cycles_[container[comp]].push_back(component_outer[comp]);
  }
  face_parent_.assign(face_count(), unbounded_face);
  for (int f = 0; f < face_count(); ++f)
    face_parent_[f] = container[edge_component_[cycles_[face_outer_cycle_[f]][0] >> 1]];
}

int PlanarFaces::cast_left(Vec2 q, int excluded_component) const {
  const std::vector<Vec2>& P = graph_.points;
  const int row = grid_->row_of(q.y);
  int best = -1;
  double best_x = -INFINITY;
  int best_low = -1, best_up = -1;
  // The ray runs at height q.y + epsilon: an end point exactly at q.y counts as below it (the
  // half-open rule), and segments meeting at such an end point are ordered by their slope.
  for (int column = grid_->column_of(q.x); column >= 0; --column) {
    for (const int e : grid_->cell(column, row)) {
      if (edge_component_[e] == excluded_component) continue;
      const int a = graph_.edges[e].a, b = graph_.edges[e].b;
      if (excluded_component < 0 && on_closed_segment(q, P[a], P[b])) return on_segment;
      if ((P[a].y > q.y) == (P[b].y > q.y)) continue;
      const int low = P[a].y > q.y ? b : a, up = low == a ? b : a;
      if (orientation_sign(P[low], P[up], q) >= 0) continue;  // q must be right of the upward segment
      const double x = P[low].y == q.y ? P[low].x
                                       : P[low].x + (q.y - P[low].y) * (P[up].x - P[low].x) / (P[up].y - P[low].y);
      bool better = x > best_x;
      if (x == best_x && low == best_low && P[low].y == q.y) {
        const Vec2 v = P[low];
        better = (P[up].x - v.x) * (P[best_up].y - v.y) > (P[best_up].x - v.x) * (P[up].y - v.y);
      }
      if (better) {
        best = e;
        best_x = x;
        best_low = low;
        best_up = up;
      }
    }
    if (best >= 0 && best_x >= grid_->cell_min_x(column)) break;
  }
  if (best < 0) return -1;
  // q is on the left of the half-edge running downward (up -> low).
  return graph_.edges[best].a == best_up ? 2 * best : 2 * best + 1;
}

int PlanarFaces::locate(Vec2 q) const {
  if (graph_.edges.empty()) return unbounded_face;
  const int hit = cast_left(q, -1);
  if (hit == on_segment) return on_segment;
  return hit < 0 ? unbounded_face : face_of_half_edge(hit);
}

}  // namespace offsetmesh::pre_process
