// Faces of the planar segment graph via half-edges, and point location in them.
//
// Half-edge h belongs to edge h/2 and runs a->b when h is even, b->a when odd; twin(h) = h^1.
// Around each vertex the outgoing half-edges are sorted counter-clockwise (exactly); next(h) is the
// outgoing half-edge at head(h) just clockwise of twin(h), so every cycle of `next` keeps its face
// on the left: bounded faces are traced counter-clockwise (positive area), and each connected
// component's outer boundary clockwise (area <= 0, zero for a tree). A component nested in a
// bounded face of another component becomes a hole cycle of that face ("all closed loops found,
// ranked by decreasing area, nesting determined"); nesting is found by casting a ray to the left
// from the component's leftmost vertex through a SegmentGrid, not by testing all loop pairs.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "tools/pre_process/segment_graph.hpp"
#include "libcommon/segment_grid.hpp"

namespace offsetmesh::pre_process {

inline constexpr int unbounded_face = -1;  // outside every loop
inline constexpr int on_segment = -2;      // a located point lies on a segment

class PlanarFaces {
 public:
  explicit PlanarFaces(const SegmentGraph& graph);

  const SegmentGraph& graph() const { return graph_; }
  int half_edge_count() const { return static_cast<int>(next_.size()); }
  int tail(int h) const { return (h & 1) ? graph_.edges[h >> 1].b : graph_.edges[h >> 1].a; }
  int head(int h) const { return (h & 1) ? graph_.edges[h >> 1].a : graph_.edges[h >> 1].b; }
  int next(int h) const { return next_[h]; }
  // The outgoing half-edge at head(h) that comes after twin(h) turning clockwise, skipping
  // half-edges for which skip(half_edge) is true (used to trace a face with its slits removed).
  template <class Skip>
  int next_skipping(int h, Skip&& skip) const;

  int cycle_of(int h) const { return cycle_of_[h]; }
  int cycle_count() const { return static_cast<int>(cycles_.size()); }
  const std::vector<int>& cycle(int c) const { return cycles_[c]; }
  double cycle_area(int c) const { return cycle_area_[c]; }

  // The face on the left of a half-edge / cycle: a bounded face id, or unbounded_face.
  int face_of_cycle(int c) const { return cycle_face_[c]; }
  int face_of_half_edge(int h) const { return cycle_face_[cycle_of_[h]]; }

  int face_count() const { return static_cast<int>(face_outer_cycle_.size()); }
  int face_outer_cycle(int f) const { return face_outer_cycle_[f]; }
  const std::vector<int>& face_hole_cycles(int f) const { return face_hole_cycles_[f]; }
  // The face that encloses face f's connected component (unbounded_face at the top level).
  int face_parent(int f) const { return face_parent_[f]; }

  // The face containing q: a face id, unbounded_face, or on_segment when q lies on a segment.
  int locate(Vec2 q) const;

 private:
  // The constructor's steps (face_extraction.cpp).
  void order_half_edges();
  void trace_cycles();
  std::vector<int> find_components();
  void make_faces(const std::vector<int>& component_outer);
  void nest_components(const std::vector<int>& component_outer);

  // The half-edge nearest to q hit by a ray from q to the left (excluding one component), with q
  // on its left; -1 when nothing is hit, -2 when q lies on a segment.
  int cast_left(Vec2 q, int excluded_component) const;

  const SegmentGraph& graph_;
  std::vector<std::pair<int, int>> segments_;  // edge end points, for the grid
  std::unique_ptr<SegmentGrid> grid_;
  std::vector<int> edge_component_;
  std::vector<std::vector<int>> outgoing_;  // per vertex, counter-clockwise
  std::vector<int> position_;               // per half-edge: index in outgoing_[tail]
  std::vector<int> next_;
  std::vector<int> cycle_of_;
  std::vector<std::vector<int>> cycles_;
  std::vector<double> cycle_area_;
  std::vector<int> cycle_face_;
  std::vector<int> face_outer_cycle_;
  std::vector<std::vector<int>> face_hole_cycles_;
  std::vector<int> face_parent_;
};

template <class Skip>
int PlanarFaces::next_skipping(int h, Skip&& skip) const {
  const int v = head(h);
  const std::vector<int>& around = outgoing_[v];
  const int n = static_cast<int>(around.size());
  int k = position_[h ^ 1];
  for (int step = 0; step < n; ++step) {
    k = (k - 1 + n) % n;
    if (!skip(around[k])) return around[k];
  }
  return -1;
}

// Signed area (> 0 counter-clockwise) of a closed walk of points, with compensated summation about
// the first point, so that large loops with small holes keep their digits.
class AreaSum {
 public:
  void add_loop(const std::vector<Vec2>& loop);
  void add_edge(Vec2 a, Vec2 b);  // adds cross(a - o, b - o) / 2 about the first point ever added
  double value() const { return 0.5 * (sum_ + compensation_); }

 private:
  bool has_origin_ = false;
  Vec2 origin_;
  double sum_ = 0, compensation_ = 0;
};

}  // namespace offsetmesh::pre_process
