// The parts of node deployment shared by deploy_nodes (a size) and deploy_nodes_in_metric (a
// metric): the boundary nodes and first row, and the geometric stages of one step (2.6 crossings
// and Booleans, 2.7 loop fates, the placement order). Where the two differ (the distance
// tolerance, the snap of split pieces, the placement test) the caller passes a callable.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "formats/boundary_file.hpp"
#include "libcommon/segment_grid.hpp"
#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/loop_boolean.hpp"
#include "tools/mesh2d/node_deployment.hpp"
#include "tools/mesh2d/region_guard.hpp"
#include "tools/mesh2d/row_termination.hpp"
#include "tools/mesh2d/self_intersection.hpp"

namespace offsetmesh::mesh2d {

// Node tags in the node grid: which clearance applies.
enum NodeTag : int { tag_deployed = 0, tag_boundary = 1, tag_fixed = 2 };

// The region's boundary as nodes, as the first row and as the guard of the placement. The
// constructor appends the boundary nodes to `nodes` (loops in file order, then slits, then fixed
// nodes, layer 0) and their loops (and the zero-area loops around the slits) to `row`; it fails
// on a loop of fewer than 3 points or a non-finite coordinate. Not copied or moved: the guard
// refers to the loops.
struct BoundaryStart {
  BoundaryStart(const BoundaryFile& boundary, std::vector<DeployedNode>& nodes, ActiveRow& row);
  BoundaryStart(const BoundaryStart&) = delete;
  BoundaryStart& operator=(const BoundaryStart&) = delete;

  std::vector<std::vector<Vec2>> region_loops, region_slits;  // loops oriented as the row's
  BoundingBox box;                                            // of the loops' points
  std::unique_ptr<RegionGuard> guard;                         // over region_loops and region_slits
};

// The collapse of overlaps in a step (2.6.1, 2.6.2, and loops that end collapsed, 2.7): a
// polygon's centre line at `size` (collapse_overlap), appended to `secondary`, against the
// previous row's segments, gridded on the first collapse of a step (most steps have none).
class StepCollapse {
 public:
  StepCollapse(const BlendedSize& size, const DeploymentOptions& options, DeploymentStats& stats)
      : size_(size), options_(options), stats_(stats) {}
  void start_step(const ActiveRow& previous_row) {
    previous_row_ = &previous_row;
    previous_grid_.reset();
  }
  void operator()(const std::vector<Vec2>& polygon, int layer, std::vector<Vec2>& secondary);

 private:
  const BlendedSize& size_;
  const DeploymentOptions& options_;
  DeploymentStats& stats_;
  const ActiveRow* previous_row_ = nullptr;
  std::unique_ptr<SegmentGrid> previous_grid_;
};

// The points of a step that leave the row: secondary points (angle tolerance, collapses) and the
// points of loops that end as one element.
struct StepPoints {
  std::vector<Vec2> secondary, final_points;
};

// The crossings of the new row: per loop its self-crossings (2.6.1), and the pairs of loops that
// cross each other (2.6.2), both found by one grid over the whole row.
struct RowCrossings {
  std::vector<std::vector<LoopCrossing>> self;
  std::vector<std::pair<int, int>> pairs;
};
RowCrossings find_row_crossings(const std::vector<RowLoop>& advancing);

// 2.7 for an offset loop: kept as advancing, ended as one element, dropped or collapsed
// (collapse(points, layer, secondary)).
template <class Collapse>
void sort_offset_loop(RowLoop&& loop, int layer, StepPoints& points, std::vector<RowLoop>& advancing, Collapse&& collapse) {
  switch (classify_loop(loop)) {
    case LoopFate::too_few:
    case LoopFate::element:
      points.final_points.insert(points.final_points.end(), loop.points.begin(), loop.points.end());
      return;
    case LoopFate::drop:
      return;
    case LoopFate::collapse:
      collapse(loop.points, layer, points.secondary);
      return;
    case LoopFate::advance:
      advancing.push_back(std::move(loop));
      return;
  }
}

// 2.6.1: every self-crossing loop split into simple pieces (each snapped by snap(piece)), its
// overlaps collapsed; `any_split` says whether a piece was made.
template <class Collapse, class Snap>
std::vector<RowLoop> split_self_crossings(std::vector<RowLoop>& advancing, const RowCrossings& crossings, int layer,
                                          std::vector<Vec2>& secondary, bool& any_split, DeploymentStats& stats,
                                          Collapse&& collapse, Snap&& snap) {
  std::vector<RowLoop> loops;
  for (std::size_t k = 0; k < advancing.size(); ++k) {
    if (crossings.self[k].empty()) {
      loops.push_back(std::move(advancing[k]));
      continue;
    }
    any_split = true;
    SelfIntersectionSplit split = split_at_crossings(advancing[k], crossings.self[k]);
    stats.crossings += split.crossings;
    for (const auto& overlap : split.overlaps) collapse(overlap, layer, secondary);
    for (RowLoop& piece : split.loops) {
      snap(piece);
      loops.push_back(std::move(piece));
    }
  }
  return loops;
}

// 2.6.2: each group of colliding loops replaced by their Boolean union (its loops given the
// distance tolerance by distance_tolerance(loop)), its overlaps collapsed; the combined loops go
// after the loops kept.
template <class Collapse, class DistanceTolerance>
void combine_colliding_loops(std::vector<RowLoop>& loops, const std::vector<std::vector<int>>& groups, int layer,
                             std::vector<Vec2>& secondary, DeploymentStats& stats, Collapse&& collapse,
                             DistanceTolerance&& distance_tolerance) {
  if (groups.empty()) return;
  std::vector<char> replaced(loops.size(), 0);
  std::vector<RowLoop> combined;
  for (const auto& group : groups) {
    std::vector<RowLoop> members;
    for (int k : group) members.push_back(loops[k]);
    LoopBooleanResult result = combine_loops(members);
    if (!result.ok) continue;  // a non-simple loop: leave the group as it is this step
    ++stats.boolean_operations;
    for (int k : group) replaced[k] = 1;
    for (const auto& overlap : result.overlaps) collapse(overlap, layer, secondary);
    for (RowLoop& l : result.loops) {
      distance_tolerance(l);
      combined.push_back(std::move(l));
    }
  }
  std::vector<RowLoop> kept;
  for (std::size_t k = 0; k < loops.size(); ++k)
    if (!replaced[k]) kept.push_back(std::move(loops[k]));
  for (RowLoop& l : combined) kept.push_back(std::move(l));
  loops.swap(kept);
}

// Placement by place(p, layer, origin) (true: placed): row points first (they carry the front),
// then the points that leave the row. Returns the next row: the loops with more than an
// element's nodes placed.
template <class Place>
ActiveRow place_row(std::vector<RowLoop>& loops, const StepPoints& points, int layer, DeploymentStats& stats, Place&& place) {
  ActiveRow next;
  for (RowLoop& loop : loops) {
    std::vector<Vec2> placed;
    placed.reserve(loop.size());
    for (const Vec2& p : loop.points) {
      if (place(p, layer, NodeOrigin::layer))
        placed.push_back(p);
      else
        ++stats.rejected_points;
    }
    loop.points.swap(placed);
    if (loop.size() > element_node_count) next.loops.push_back(std::move(loop));
  }
  for (const Vec2& p : points.final_points)
    if (!place(p, layer, NodeOrigin::layer)) ++stats.rejected_points;
  for (const Vec2& p : points.secondary) {
    if (place(p, layer, NodeOrigin::secondary))
      ++stats.secondary_points;
    else
      ++stats.rejected_points;
  }
  return next;
}

// The progress line after step `layer` (only where progress is shown: on a terminal).
void log_step_progress(const BoundaryFile& boundary, int layer, std::size_t nodes, const ActiveRow& row);
// The warning when options.max_layers ended the deployment with `row` still active (none when it
// is empty); `field` names what to check ("the size field", "the metric").
void warn_if_unfinished(const BoundaryFile& boundary, const DeploymentOptions& options, const ActiveRow& row,
                        const std::string& field);

// One step: the row `row` (layer - 1) becomes layer `layer`; returns the new row.
//   2.3 - 2.5, loop by loop: offset(parent, secondary) gives the offset loop with its distance and
//   angle tolerances applied (the points leaving it appended to `secondary`); 2.7 its fate;
//   2.6.1 the self-crossings split (pieces snapped by snap(piece)); 2.6.2 the colliding loops
//   combined (distance_tolerance(loop) on the unions); then the placement by place(p, layer, origin).
template <class Offset, class Snap, class DistanceTolerance, class Place>
ActiveRow deployment_step(const ActiveRow& row, int layer, DeploymentStats& stats, StepCollapse& collapse,
                          Offset&& offset, Snap&& snap, DistanceTolerance&& distance_tolerance, Place&& place) {
  collapse.start_step(row);
  StepPoints points;
  std::vector<RowLoop> advancing;
  for (const RowLoop& parent : row.loops) sort_offset_loop(offset(parent, points.secondary), layer, points, advancing, collapse);
  const RowCrossings crossings = find_row_crossings(advancing);
  bool any_split = false;
  std::vector<RowLoop> loops =
      split_self_crossings(advancing, crossings, layer, points.secondary, any_split, stats, collapse, snap);
  // Crossings found again if pieces were made.
  combine_colliding_loops(loops, any_split ? find_colliding_loops(loops) : group_colliding_loops(loops.size(), crossings.pairs),
                          layer, points.secondary, stats, collapse, distance_tolerance);
  return place_row(loops, points, layer, stats, place);
}

}  // namespace offsetmesh::mesh2d
