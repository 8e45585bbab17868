// Constrained Delaunay triangulation of the deployed nodes (CGAL, exact predicates), with every
// boundary, interface and slit segment a constraint; triangles outside the region are removed.
// No Steiner points: the mesh's nodes are exactly the input nodes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "tools/mesh2d/node_deployment.hpp"

namespace offsetmesh::mesh2d {

// What triangulate_region did with the deployed nodes (all counts are of input nodes).
struct TriangulationStats {
  std::size_t input_nodes = 0;
  std::size_t boundary_nodes = 0;          // loops + slits + fixed nodes, as listed in the boundary file
  std::size_t merged_boundary_nodes = 0;   // boundary nodes at the same coordinates as an earlier one
  std::size_t dropped_outside = 0;         // deployed nodes outside the region (or in a hole)
  std::size_t dropped_on_constraint = 0;   // deployed nodes exactly on a boundary or slit segment
  std::size_t dropped_duplicate = 0;       // deployed nodes at the coordinates of an earlier node
  // The quality pass (QualityOptions::improve), when it ran:
  std::size_t quality_bad_before = 0;      // improvable region triangles below the target angle, before
  std::size_t quality_bad_after = 0;       // and after the pass
  std::size_t quality_inserted = 0;        // interior off-centres inserted (origin secondary)
  std::size_t quality_rejected = 0;        // off-centres not inserted: outside, or encroaching a segment
  std::size_t quality_moved = 0;           // interior node moves made by the smoothing
  std::size_t quality_removed = 0;         // interior nodes removed (a bad triangle against a segment)
  std::size_t quality_mean_moved = 0;      // of those, the mean smoothing's (mean_sweeps)
  std::size_t quality_fixed_moved = 0;     // of those, the smoothing's around fixed nodes (fixed_sweeps)
};

// The quality pass after the CDT (off by default here; mesh2d turns it on, see docs/tools/mesh2d.md).
// Triangles whose smallest angle is below target_angle_deg get, in order of badness, an interior
// off-centre (Ungor 2004: on the bisector of the shortest edge, where that edge would see the apex
// under offcentre_angle_deg; the circumcentre when nearer), inserted only when it lies inside the
// region, not on a segment and encroaches no boundary, interface or slit segment (it is not inside
// a segment's diametral circle): segments are never split, boundary and fixed nodes never move.
// Where the off-centre is refused, an interior node of the triangle is removed instead when the
// faces filling its hole have a larger smallest angle than its star had.
// Around the new and old bad triangles, interior nodes are smoothed: each moves to the best of a
// few candidate positions when that raises the smallest angle of its star, and Delaunay flips
// restore the CDT. Work is proportional to the number of bad triangles, after one scan of all.
struct QualityOptions {
  bool improve = false;
  double target_angle_deg = 28.0;          // triangles below this are improved (the 25 deg target, with margin)
  double offcentre_angle_deg = 30.0;       // apex angle the shortest edge sees from the off-centre
  double corner_angle_deg = 56.0;          // a smallest angle at a boundary node whose region angle is
                                           // below this (2 x target) is the input's: not improvable
  int smoothing_sweeps = 3;                // smoothing sweeps before and after the insertions
  double max_inserted_fraction = 2.0;      // at most this many off-centres per node of the CDT: a
                                           // safety bound (a fine boundary against a coarse size
                                           // field, hyperthermia: 1.3 per node to reach 28 deg)
  int global_sweeps = 0;                   // then smoothing sweeps for the min angle, over the
  double sweep_below_angle_deg = 40.0;     // interior nodes of every triangle with an angle below this
  // Then the mean smoothing (the mean radius ratio): mean_sweeps sweeps over the interior nodes of
  // the triangles with 2r/R below mean_below_radius_ratio (later sweeps: the nodes whose star a
  // move changed); each node goes to its ODT point (area-weighted mean of its star's circumcentres)
  // or the mean apex of equilateral triangles on its link edges, whichever raises its star's sum of
  // 2r/R more, only when no star triangle ends below min(its own smallest angle before,
  // mean_guard_angle_deg). Stars with a triangle below target_angle_deg, and moves that would leave
  // the star non-Delaunay, are left alone. 0 sweeps: off.
  int mean_sweeps = 2;
  double mean_below_radius_ratio = 0.9;   // 0.97: +0.0007 mean, 3x the cost at 1M (docs/tools/mesh2d.md)
  double mean_guard_angle_deg = 35.0;
  // Before the mean smoothing, the smoothing around fixed nodes: fixed_sweeps sweeps over every
  // interior node at most fixed_rings edges from a fixed node, each moved to its ODT point or the
  // mean equilateral apex of its link when that raises its star's sum of 2r/R and keeps the star's
  // smallest angle >= min(before, mean_guard_angle_deg), with Lawson flips after each move (the
  // fixed nodes cannot move, so the topology around them must be free to change). 0: off.
  // square_circle_hole r85: mean 2r/R 0.955 -> 0.961 (docs/tools/mesh2d.md).
  int fixed_sweeps = 2;
  int fixed_rings = 2;
};

// `nodes` starts with the boundary nodes in boundary-file order (loops, slits, fixed nodes), as
// deploy_nodes() returns them; the rest are deployed nodes. Deployed nodes outside the region, on a
// constraint or duplicated are dropped and counted in stats. Throws InputError naming the region
// when boundary segments intersect (CGAL would need a Steiner point) or a fixed node is outside.
// With quality.improve, the quality pass runs on the CDT before the output is built: inserted
// nodes come after the kept input nodes, with origin secondary.
RegionMesh triangulate_region(const BoundaryFile& boundary, const std::vector<DeployedNode>& nodes,
                              TriangulationStats* stats = nullptr, const QualityOptions& quality = {});

// The region's boundary CDT (boundary nodes, every loop and slit segment a constraint, faces marked
// in or out of the region), built once by prepare_boundary_cdt for both the background mesh
// (triangulate_boundary) and the region's CDT, into which triangulate_region inserts the deployed
// nodes: the same CDT and the same mesh as building it twice, without the second build (on a
// region with many holes most of the nodes are boundary nodes). Throws what triangulate_region
// throws for the boundary (crossing segments, a node on a segment, a loop of < 3 points).
struct BoundaryCdt;
struct BoundaryCdtDeleter {
  void operator()(BoundaryCdt* b) const;
};
using BoundaryCdtPtr = std::unique_ptr<BoundaryCdt, BoundaryCdtDeleter>;
BoundaryCdtPtr prepare_boundary_cdt(const BoundaryFile& boundary);
// `boundary_cdt` from prepare_boundary_cdt(boundary), unchanged since (triangulate_boundary only reads it).
RegionMesh triangulate_region(BoundaryCdtPtr boundary_cdt, const BoundaryFile& boundary, const std::vector<DeployedNode>& nodes,
                              TriangulationStats* stats = nullptr, const QualityOptions& quality = {});

// The CDT of a region's boundary nodes alone (loops, slits, fixed nodes), with every loop and slit
// segment a constraint: the paper's background mesh. nodes are the unique boundary nodes;
// input_to_node maps each boundary node (boundary-file order) to its index in nodes; triangles are
// all finite triangles (CCW), in_region marks those inside the region.
struct BoundaryTriangulation {
  std::vector<Vec2> nodes;
  std::vector<int> input_to_node;
  std::vector<Triangle> triangles;
  std::vector<char> in_region;
};
BoundaryTriangulation triangulate_boundary(const BoundaryFile& boundary);
BoundaryTriangulation triangulate_boundary(const BoundaryCdt& boundary_cdt);

// Boundary nodes in boundary-file order (loops, slits, fixed nodes): the order both functions use.
std::vector<Vec2> boundary_nodes_in_order(const BoundaryFile& boundary);

// "region 3 (steel)" for messages.
std::string region_label(const BoundaryFile& boundary);

}  // namespace offsetmesh::mesh2d
