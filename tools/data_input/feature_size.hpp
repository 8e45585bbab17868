// Local feature size of the boundary: where two boundary pieces come closer than a few h0 (a narrow
// gap, a thin wall, a sharp wedge) the boundary spacing must drop to at most gap/gap_spacings so
// that every gap is at least `gap_spacings` spacings wide. The spacing function is graded (Lipschitz
// with constant `grading` in space) so that neighbouring boundary segments differ smoothly.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <unordered_map>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh::data_input {

struct FeatureSizeOptions {
  // Every gap between two boundary pieces is at least this many boundary spacings wide (data_input
  // --gap-spacings): about that many elements across a thin wall or a narrow channel. 2.5: thin
  // strips get more than two rows of boundary triangles, for about 9% more mesh nodes
  // (docs/decisions.md#gap-spacings, the table in docs/tools/data_input.md).
  // The search radius (gap_spacings h0) also sets the path cutoff that tells a wedge (its sides
  // joined within path_ratio * gap_spacings h0: the wedge floor) from separate features.
  double gap_spacings = 2.5;
  // |grad h| <= grading: along the boundary a segment of length h is followed by one of at most
  // about (1 + grading) h, well inside the 1.5 ratio that the meshing stages assume.
  double grading = 0.3;
  // Two boundary points p, q at distance d count as a gap only when the path from p to q along the
  // boundary is longer than path_ratio * d; nearer pairs are the same feature bending (corners
  // wider than 2*atan(1/path_ratio), about 44 degrees, are not gaps; sharper wedges are).
  double path_ratio = 2.5;
  // The spacing never drops below min_spacing_ratio * h0 for a gap between features that the
  // boundary joins only far away (path longer than path_ratio * search radius), nor below
  // wedge_min_spacing_ratio * h0 for a gap between two sides of one nearby feature (a sharp wedge
  // would otherwise ask for ever smaller spacing towards its apex).
  double min_spacing_ratio = 0.01;
  double wedge_min_spacing_ratio = 0.1;
  // At a vertex where two straight pieces meet at less than this angle (degrees), the final
  // boundary drops the points nearer the tip than where the wedge is gap_spacings spacings wide:
  // one segment spans that zone, whose triangle lies in the input corner (curve_discretisation.cpp,
  // WedgeTip). 0 turns it off.
  double wedge_tip_angle_deg = 40.0;
  // Rounds of measure-gaps / re-discretise; the sizes usually settle in four to eight (a wedge
  // refines one layer of segments toward its apex per round).
  int max_iterations = 30;
};

// The spacing function h(p) = min(h0, min_i (h_i + grading |p - p_i|)) over the reduced samples
// (p_i, h_i), evaluated through a uniform grid of cell size h0 over the boundary's bounding box.
class SizeFunction {
 public:
  SizeFunction(BoundingBox box, double h0, double grading);
  double h0() const { return h0_; }
  double min_value() const { return min_h_; }
  std::size_t sample_count() const { return samples_.size(); }
  void add_sample(Vec2 p, double h);
  double operator()(Vec2 p) const;

 private:
  std::size_t cell_of(Vec2 p) const;
  BoundingBox box_;
  double h0_, grading_;
  double min_h_;
  int nx_ = 1, ny_ = 1;
  struct Sample { Vec2 p; double h; };
  std::vector<Sample> samples_;
  // Only cells that hold samples exist: memory follows the boundary, not its bounding box.
  struct Cell {
    std::vector<int> samples;
    double min_h = INFINITY;  // smallest sample value in the cell, for pruning
  };
  std::unordered_map<std::size_t, Cell> cells_;
  // Coarse cells of size h0 / grading (no sample reaches farther): most queries far from every
  // sample end after looking at 9 of them.
  std::unordered_map<long long, int> coarse_;
  long long coarse_key(long long x, long long y) const { return x * 2654435761LL + y; }
  double coarse_cell() const { return h0_ / grading_; }
};

// Where a boundary point is: on piece `piece` at arc length s, or a free vertex (piece -1).
struct BoundaryLocation {
  int piece = -1;
  double s = 0;
};

// The boundary as the gap search sees it: discrete segments with their piece and arc positions,
// and the graph of pieces between corner vertices (for path lengths along the boundary).
// The segments of a polyline set in an R-tree of their bounding boxes (bulk-loaded): a query costs
// O(log n + hits) whatever the ratio of the query radius to the segment lengths. (A uniform grid of
// a quarter of the search radius put 3,000 segments in each cell of a 10^6-vertex loop.)
class SegmentBoxes {
 public:
  SegmentBoxes(const std::vector<Vec2>& points, const std::vector<std::array<int, 2>>& segments);
  ~SegmentBoxes();
  SegmentBoxes(const SegmentBoxes&) = delete;
  SegmentBoxes& operator=(const SegmentBoxes&) = delete;
  // Appends to `out` the segments whose box meets the square of half-side `radius` around p (in
  // the tree's order; sort them for a machine-independent order).
  void boxes_near(Vec2 p, double radius, std::vector<int>& out) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

struct GapQueryInput {
  std::vector<Vec2> points;
  std::vector<std::array<int, 2>> segments;
  std::vector<BoundaryLocation> segment_start, segment_end;  // arc position of each segment end
  std::vector<std::array<int, 2>> piece_vertices;             // start, end vertex of each piece
  std::vector<double> piece_length;
  std::vector<bool> piece_closed;
  int vertex_count = 0;
};

struct GapSample {
  Vec2 p;
  BoundaryLocation where;
  double radius = INFINITY;  // only gaps narrower than this matter here (capped by search_radius)
};

struct GapWidth {
  double width = 0;        // +infinity: no gap nearer than the search radius
  bool connected = false;  // the two sides are joined by a boundary path shorter than the cutoff
};

// For each sample, the width of the narrowest gap it faces (distance to the nearest boundary
// segment that is not the same feature, see path_ratio), or +infinity when none is nearer than
// `search_radius`. Uses a uniform grid of segments: cost O(samples * segments nearby).
std::vector<GapWidth> gap_widths(const GapQueryInput& boundary, const std::vector<GapSample>& samples,
                               double search_radius, const FeatureSizeOptions& options);

}  // namespace offsetmesh::data_input
