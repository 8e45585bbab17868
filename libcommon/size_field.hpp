// The size field every stage shares: a P1 (piecewise linear) field on a triangulation, its point
// location, its interpolation and the one gradation rule.
//
// Location and interpolation are two steps: locate(p) gives a triangle and the barycentric weights
// of p in it, and any nodal field on the same triangulation (one value per node, or several
// components per node, e.g. a metric [m11, m12, m22]) is interpolated with those weights. Users:
// mesh2d (the geometric background field and the density), assess (the previous density on the
// current grid), data_input (the density along the curves it re-discretises) and fem2d (the
// triangle holding a point source).
//
// The gradation rule (one meaning in every tool, `--gradation s`): along every edge ij of the
// field's triangulation, h_j <= h_i + s |x_i - x_j|, i.e. |grad h| <= s, so an element of size h
// has neighbours of size at most about (1 + s) h. The density is graded once, by assess, which
// writes it; mesh2d only grades its own addition (the region's boundary spacing) into it
// (docs/decisions.md#one-size-field).
#pragma once

#include <array>
#include <atomic>
#include <optional>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh {

// Default gradation slope s (--gradation of assess, mesh2d and scripts/adapt): 0.2, so offset rows
// widen by about 1.17 per row, few enough insert/snap seams between them for the quality targets
// (docs/decisions.md#gradation, #one-size-field).
inline constexpr double default_gradation = 0.2;

// Where a point landed: the triangle, the barycentric weights of its three nodes (>= 0, sum 1) and
// the distance from the point to the triangle (0 inside). Outside the triangulation the weights are
// those of the triangulation's nearest point to p (continuous across the hull).
struct FieldLocation {
  int triangle = -1;
  std::array<double, 3> weight{0, 0, 0};
  double distance = 0;
  bool inside() const { return distance == 0; }
};

// Point location on a triangulation: a short walk from the previous answer (queries come in
// spatially coherent order: a front, a mesh), then a uniform bucket grid of triangles (about one per
// cell, each listed in the cells it actually meets), then a ring search for the nearest triangle.
// O(1) expected per query inside. nodes #N; triangles #T, indices into nodes, any orientation.
// One locator may be queried from several threads (the walk's start is a relaxed atomic hint).
class TriangleLocator {
 public:
  // Throws InputError when there are no triangles or an index is out of range.
  TriangleLocator(std::vector<Vec2> nodes, std::vector<std::array<int, 3>> triangles);
  TriangleLocator(const TriangleLocator& other);
  TriangleLocator& operator=(const TriangleLocator&) = delete;

  // The triangle containing p (barycentric tolerance inside_tolerance, weights clamped to >= 0 and
  // renormalised), or else the nearest triangle with the weights of its point nearest to p.
  FieldLocation locate(Vec2 p) const;

  const std::vector<Vec2>& nodes() const { return nodes_; }
  const std::vector<std::array<int, 3>>& triangles() const { return triangles_; }

  // Barycentric weights within this (relative) tolerance below zero still count as inside, so that
  // a point on a shared edge is found in either neighbour without the nearest-triangle search.
  static constexpr double inside_tolerance = 1e-12;

 private:
  void check_triangulation();   // indices in range; box_
  void size_bucket_grid();      // nx_, ny_, cell_w_, cell_h_
  void find_neighbours();       // neighbours_
  void fill_bucket_grid();      // cell_start_, cell_triangles_
  template <class Visit>
  void for_each_cell_met(int t, Visit&& visit) const;  // the grid cells triangle t meets
  bool barycentric_in(int t, Vec2 p, double l[3]) const;
  int nearest_triangle(Vec2 p, int cx, int cy, double* distance) const;
  int walk_from_hint(Vec2 p, double l[3]) const;

  std::vector<Vec2> nodes_;
  std::vector<std::array<int, 3>> triangles_;
  BoundingBox box_;
  int nx_ = 1, ny_ = 1;
  double cell_w_ = 1, cell_h_ = 1;
  std::vector<int> cell_start_;  // CSR: triangles of cell c are cell_triangles_[cell_start_[c] .. cell_start_[c+1])
  std::vector<int> cell_triangles_;
  // Neighbour of triangle t across the edge opposite its vertex k: neighbours_[3 t + k], -1 on the
  // hull. Long thin triangles (a CDT of boundary nodes only) make grid cells crowded; the walk
  // avoids scanning them.
  std::vector<int> neighbours_;
  mutable std::atomic<int> hint_{0};  // only a hint: relaxed, any value is valid
};

// P1 interpolation at a location of `locator`: values #N (one per node).
double interpolate(const TriangleLocator& locator, const FieldLocation& at, const std::vector<double>& values);

// The same for a field of `components` values per node, node-major (values #N*components:
// node i's are values[components*i .. components*i + components)); writes `components` values to out.
void interpolate(const TriangleLocator& locator, const FieldLocation& at, const std::vector<double>& values,
                 int components, double* out);

// A scalar P1 field: a locator and one value per node. Points outside take the value at the
// triangulation's nearest point (FieldLocation). A field whose values are all equal answers
// without locating.
class P1Field {
 public:
  // values #nodes. Throws InputError as TriangleLocator, or when the counts differ.
  P1Field(std::vector<Vec2> nodes, std::vector<std::array<int, 3>> triangles, std::vector<double> values);
  double value_at(Vec2 p) const;
  const TriangleLocator& locator() const { return locator_; }
  const std::vector<Vec2>& nodes() const { return locator_.nodes(); }
  const std::vector<std::array<int, 3>>& triangles() const { return locator_.triangles(); }
  const std::vector<double>& values() const { return values_; }
  // New nodal values on the same triangulation (the locator is kept). values #N.
  void replace_values(std::vector<double> values);

 private:
  void note_if_constant();
  TriangleLocator locator_;
  std::vector<double> values_;
  std::optional<double> constant_;
};

// Limits the gradation of nodal sizes h (#nodes) on the triangulation's edges to the slope s:
// afterwards h_j <= h_i + s |x_i - x_j| on every edge, h_j = min over nodes i of
// (h_i + s * graph distance(i, j)). Sizes only decrease; the minimum is kept. s = 0: no limit
// (nothing changes). Throws InputError when s is negative or not finite. O(E log N).
void limit_gradation(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                     std::vector<double>& h, double slope);

// The same, propagating only from the nodes in `lowered` (those whose h was just lowered): when h
// already met the rule before they were lowered, the result equals limit_gradation's. How mesh2d
// grades the boundary spacing into an already graded density without grading the density again.
void propagate_gradation(const std::vector<Vec2>& nodes, const std::vector<std::array<int, 3>>& triangles,
                         std::vector<double>& h, double slope, const std::vector<int>& lowered);

// The nodes on the triangulation's boundary (ends of an edge used by one triangle): #nodes flags.
std::vector<char> boundary_nodes(std::size_t node_count, const std::vector<std::array<int, 3>>& triangles);

}  // namespace offsetmesh
