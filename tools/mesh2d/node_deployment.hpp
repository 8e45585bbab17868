// Node deployment by normal offsetting (section 2 of the paper): starting from the boundary loops,
// each step offsets the active row along its node normals by the local size, then rectifies the new
// row with the distance tolerance, angle tolerance, self-intersection and multi-loop (Boolean)
// checks, and tests for termination. The result is the set of mesh nodes; triangulation is separate.
#pragma once

#include <string>
#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "tools/mesh2d/size_field.hpp"

namespace offsetmesh::mesh2d {

enum class Placement {
  paper,      // offset each node along its normal (the paper)
  staggered,  // new point above the midpoint of each active-row edge at about sqrt(3)/2 h (frontal
              // practice; staggered_edge_weight)
};

// Every tolerance of the method, named, with its default (the paper's where it gives one).
struct DeploymentOptions {
  Placement placement = Placement::staggered;
  double offset_convergence = 0.05;        // 2.3: re-evaluate h until it changes by < 5%
  int offset_max_iterations = 10;          // 2.3: at most 10 re-evaluations
  double snap_fraction = 0.5;              // 2.4: neighbours closer than 0.5 h are merged (paper
                                           // placement), and no new node within 0.5 h of a node
  double staggered_snap_fraction = 0.7;    // the same with staggered placement: one point per edge
                                           // compresses a converging row, so neighbours merge below
                                           // 0.7 h (disk, uniform h: mean 2r/R 0.93 -> 0.96,
                                           // triangles 1.29 -> 1.06 x area/(sqrt(3)/4 h^2)); as the
                                           // node clearance it lifts the plate's min angle 19 -> 25 deg
  double staggered_edge_weight = 0;        // staggered: a new point at sqrt(3)/2 h^(1-w) s^w above
                                           // the midpoint of an edge of length s (0: sqrt(3)/2 h);
                                           // see docs/decisions.md#staggered-edge-weight
  double insert_fraction = 1.5;            // 2.4: a gap wider than 1.5 h gets a midpoint
  double secondary_angle_deg = 60.0;       // 2.5: vertex angle < 60 deg leaves the row
  double snap_angle_deg = 45.0;            // 2.5: < 45 deg also snaps the two neighbours
  double collapse_tolerance = 1.0 / 3.0;   // 2.6.1: collapsed points within h/3 of the previous row go
  double fixed_node_clearance = 0.5;       // deployed points closer than max(0.5, the snap
                                           // fraction) h to a fixed node go: 0.7 h with staggered
                                           // placement, so values up to 0.7 change nothing there
  double boundary_clearance = 0.5;         // deployed points closer than 0.5 h to a boundary/slit segment go
  double staggered_fan_angle_deg = 60.0;   // staggered: a reflex vertex turning by phi gets
                                           // round(phi / 60 deg) - 1 extra points fanned at h
  // The fill between fixed nodes (sqrt(3) refinement): the region triangles of the boundary CDT
  // whose three vertices are fixed nodes, in groups sharing edges; a group whose median of
  // (mean edge / h) lies in [fixed_fill_min_edge, fixed_fill_max_edge] gets the centroid of each
  // of its triangles as a node before the offsetting (sub-edges ~ edge / sqrt(3)), all of it or
  // none. fixed_fill_max_edge 0 = off. square_circle_hole r50: mean 2r/R 0.941 -> 0.98; the
  // bounds from a sweep of fixed lattices 1.2-4 h apart (docs/tools/mesh2d.md).
  double fixed_fill_min_edge = 1.4;
  double fixed_fill_max_edge = 2.6;
  int max_layers = 100000;                 // safety bound on the number of steps
};

// The snapping threshold of 2.4 for the chosen placement (in units of h): along a row, and as the
// clearance a new node keeps from every existing one.
inline double row_snap_fraction(const DeploymentOptions& o) {
  return o.placement == Placement::staggered ? o.staggered_snap_fraction : o.snap_fraction;
}

struct DeployedNode {
  Vec2 position;
  NodeOrigin origin = NodeOrigin::layer;
  int layer = 0;                           // 0 boundary/fixed, k >= 1 offset layer
  long boundary_id = -1;                   // geometry point id for boundary and fixed nodes
};

// One loop of the active row after a step (for tests and -v reports: the Fig. 3 fixture).
struct LoopSummary {
  BoundingBox box;
  double area = 0;                         // signed (clockwise < 0)
  bool encloses_unmeshed = true;           // false: a loop around meshed space (holes, merged holes)
  std::size_t points = 0;
};

struct DeploymentStats {
  int layers = 0;
  std::vector<int> loops_per_layer;        // number of active loops after each step
  std::vector<int> meshed_loops_per_layer; // of which loops around meshed space (holes, merged holes)
  std::vector<std::vector<LoopSummary>> loops_after_layer;  // the row after each step
  std::size_t crossings = 0;               // self-crossings resolved (2.6.1)
  std::size_t collapsed_regions = 0;       // terminal loops and overlaps collapsed (2.6.1, 2.6.2)
  std::size_t rejected_points = 0;         // points dropped: outside, or too close to a node
  std::size_t secondary_points = 0;
  std::size_t boolean_operations = 0;
  std::size_t fixed_fill_points = 0;       // centroids of fixed nodes' triangles placed (fixed_fill_max_edge)
};

// Deploys nodes for one region. The returned nodes start with the boundary nodes (loops in file
// order, then slits, then fixed nodes) followed by deployed nodes. Deterministic.
std::vector<DeployedNode> deploy_nodes(const BoundaryFile& boundary, const BlendedSize& size,
                                       const DeploymentOptions& options, DeploymentStats* stats = nullptr);

}  // namespace offsetmesh::mesh2d
