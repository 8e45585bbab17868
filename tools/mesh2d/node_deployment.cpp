// deploy_nodes(): the step loop of section 2 over the units of this folder:
//   offset (offset_layer) -> distance tolerance -> angle tolerance -> termination (row_termination)
//   -> self-intersection (self_intersection) -> multi-loop Booleans (loop_boolean) -> placement of
//   the surviving points as nodes (inside the region, clear of every existing node); the stages
//   shared with deploy_nodes_in_metric are in deployment_step.
#include "tools/mesh2d/node_deployment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/mesh2d/active_row.hpp"
#include "tools/mesh2d/angle_tolerance.hpp"
#include "tools/mesh2d/deployment_step.hpp"
#include "tools/mesh2d/distance_tolerance.hpp"
#include "tools/mesh2d/loop_boolean.hpp"
#include "tools/mesh2d/offset_layer.hpp"
#include "tools/mesh2d/row_termination.hpp"
#include "libcommon/segment_grid.hpp"
#include "tools/mesh2d/point_grid.hpp"
#include "tools/mesh2d/region_guard.hpp"
#include "tools/mesh2d/self_intersection.hpp"
#include "tools/mesh2d/triangulate.hpp"

namespace offsetmesh::mesh2d {

namespace {

// How far (in units of h) a new point is searched for boundary segments to decide on which side
// of the boundary it is. A front advances about h per step, so a point that left the region is
// within this distance of the boundary it crossed.
constexpr double boundary_search_radius = 3.0;
// The fill between fixed nodes: before the rows, a filled group's triangles up to this times
// fixed_fill_max_edge (longest edge over h); the larger ones only after the rows, where these left
// them empty (a ring of fixed nodes around a wide empty area: its long triangles are the rows').
constexpr double fill_triangle_max_edge = 1.5;
// Size-field samples per side of the region's bounding box used to size the node grid's cells.
constexpr int size_samples_per_side = 48;

// Area per node of an equilateral mesh of edge h, over h^2 (two triangles of sqrt(3)/4 h^2 each).
const double node_area_per_h2 = std::sqrt(3.0) / 2.0;
// Reservation cap (the vectors still grow beyond it when needed).
constexpr double max_reserved_nodes = 2.0e7;

struct Deployer {
  const BoundaryFile& boundary;
  const BlendedSize& size;
  const DeploymentOptions& options;
  DeploymentStats& stats;
  std::vector<DeployedNode> nodes;
  std::unique_ptr<BoundaryStart> region;  // the boundary loops and the guard
  std::unique_ptr<PointGrid> node_grid;
  StepCollapse collapse;

  Deployer(const BoundaryFile& b, const BlendedSize& s, const DeploymentOptions& o, DeploymentStats& st)
      : boundary(b), size(s), options(o), stats(st), collapse(s, o, st) {}

  // Nodes keep apart by the placement's snap distance (2.4): the same rule along a row and across
  // rows or loops, which is what keeps the CDT well shaped where fronts collide. Fixed nodes keep
  // at least that too (fixed_node_clearance can only widen it: below it, la.poly r50's graded fans
  // of fixed points beside its sharp sector tips got a 17.9 degree triangle at 0.6 h).
  double clearance_of_tag(int tag, double h) const {
    const double snap = row_snap_fraction(options);
    return (tag == tag_fixed ? std::max(options.fixed_node_clearance, snap) : snap) * h;
  }

  // Places p as a node of `layer` when it is inside the region and clear of every node.
  bool place(Vec2 p, int layer, NodeOrigin origin) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    const double h = size.at(p, layer);
    if (!region->guard->accepts(p, options.boundary_clearance * h, boundary_search_radius * h)) return false;
    const double max_r = std::max(options.fixed_node_clearance, row_snap_fraction(options)) * h;
    if (node_grid->any_within(p, max_r, [&](int tag) { return clearance_of_tag(tag, h); })) return false;
    node_grid->add(p, tag_deployed);
    nodes.push_back({p, origin, layer, -1});
    return true;
  }

  void add_boundary_nodes(ActiveRow& row) {
    region = std::make_unique<BoundaryStart>(boundary, nodes, row);
    const BoundingBox& box = region->box;

    // Node grid cells of about half the smallest size met on a lattice over the region; the
    // expected node count (for reserving) from the lattice mean of 1 / (node area at h).
    double h_min = INFINITY, nodes_per_area = 0;
    for (const DeployedNode& n : nodes) h_min = std::min(h_min, size.at(n.position, 1));
    for (int iy = 0; iy <= size_samples_per_side; ++iy)
      for (int ix = 0; ix <= size_samples_per_side; ++ix) {
        const Vec2 p{box.min.x + box.width() * ix / size_samples_per_side,
                     box.min.y + box.height() * iy / size_samples_per_side};
        const double h1 = size.at(p, 1), h2 = size.at(p, 2);
        h_min = std::min({h_min, h1, h2});
        nodes_per_area += 1.0 / (node_area_per_h2 * h2 * h2);
      }
    require(std::isfinite(h_min) && h_min > 0,
            "region " + std::to_string(boundary.region_id) + ": the size field gives no positive size");
    nodes_per_area /= (size_samples_per_side + 1) * (size_samples_per_side + 1);
    const double expected = std::min(nodes_per_area * std::fabs(boundary.area), max_reserved_nodes);
    nodes.reserve(nodes.size() + static_cast<std::size_t>(expected));
    node_grid = std::make_unique<PointGrid>(box, 0.5 * h_min, static_cast<std::size_t>(expected));
    for (const DeployedNode& n : nodes) node_grid->add(n.position, n.origin == NodeOrigin::fixed ? tag_fixed : tag_boundary);
  }

  // The fill between fixed nodes (DeploymentOptions::fixed_fill_min_edge, fixed_fill_max_edge):
  // the centroids of the region triangles of the boundary CDT whose three vertices are fixed
  // nodes, in the CDT's face order (deterministic), kept for the triangles of the connected
  // groups (triangles sharing an edge) that are filled as a whole.
  std::vector<Vec2> fill_centroids;
  std::vector<double> fill_longest;

  // A group is filled when the median over its triangles of (mean edge / h at the centroid) lies
  // in [fixed_fill_min_edge, fixed_fill_max_edge]: all of it or none, since a group filled in
  // part mixes split and unsplit triangles (flat ones between them: a lattice 1.4 h apart fell
  // from 0.946 to 0.890 with a per-triangle rule).
  void find_fill_triangles() {
    if (boundary.fixed_nodes.empty()) return;
    const BoundaryTriangulation bt = triangulate_boundary(boundary);
    std::vector<char> fixed(bt.nodes.size(), 0);
    const std::size_t first_fixed = bt.input_to_node.size() - boundary.fixed_nodes.size();
    for (std::size_t i = first_fixed; i < bt.input_to_node.size(); ++i) fixed[bt.input_to_node[i]] = 1;
    std::vector<int> tris;  // indices into bt.triangles
    for (std::size_t t = 0; t < bt.triangles.size(); ++t) {
      const Triangle& tri = bt.triangles[t];
      if (bt.in_region[t] && fixed[tri[0]] && fixed[tri[1]] && fixed[tri[2]]) tris.push_back(static_cast<int>(t));
    }
    if (tris.empty()) return;
    // Groups: union-find over shared edges (sorted edge keys).
    std::vector<int> parent(tris.size());
    for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
    auto root = [&](int i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    std::vector<std::pair<std::uint64_t, int>> edges;
    edges.reserve(3 * tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        std::uint32_t u = bt.triangles[tris[i]][k], v = bt.triangles[tris[i]][(k + 1) % 3];
        if (u > v) std::swap(u, v);
        edges.emplace_back((static_cast<std::uint64_t>(u) << 32) | v, static_cast<int>(i));
      }
    std::sort(edges.begin(), edges.end());
    for (std::size_t e = 0; e + 1 < edges.size(); ++e)
      if (edges[e].first == edges[e + 1].first) parent[root(edges[e].second)] = root(edges[e + 1].second);
    std::vector<Vec2> centroid(tris.size());
    std::vector<double> ratio(tris.size()), longest(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
      const Triangle& tri = bt.triangles[tris[i]];
      const Vec2 a = bt.nodes[tri[0]], b = bt.nodes[tri[1]], c = bt.nodes[tri[2]];
      const double ab = distance(a, b), bc = distance(b, c), ca = distance(c, a);
      centroid[i] = {(a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0};
      longest[i] = std::max({ab, bc, ca});
      ratio[i] = (ab + bc + ca) / (3.0 * size.at(centroid[i], fill_layer));
    }
    // Median ratio per group (group members gathered by root, in triangle order).
    std::vector<std::vector<double>> by_root(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) by_root[root(static_cast<int>(i))].push_back(ratio[i]);
    std::vector<char> filled(tris.size(), 0);
    for (std::size_t r = 0; r < by_root.size(); ++r) {
      std::vector<double>& v = by_root[r];
      if (v.empty()) continue;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      const double median = v[v.size() / 2];
      filled[r] = median >= options.fixed_fill_min_edge && median <= options.fixed_fill_max_edge;
    }
    for (std::size_t i = 0; i < tris.size(); ++i)
      if (filled[root(static_cast<int>(i))]) {
        fill_centroids.push_back(centroid[i]);
        fill_longest.push_back(longest[i]);
      }
  }

  // Places the centroids of the filled groups' triangles whose longest edge is at most max_edge
  // times h there (h of the interior: layer 2), where the clearances allow.
  void fill_fixed_triangles(double max_edge) {
    for (std::size_t i = 0; i < fill_centroids.size(); ++i)
      if (fill_longest[i] <= max_edge * size.at(fill_centroids[i], fill_layer) &&
          place(fill_centroids[i], fill_layer, NodeOrigin::secondary))
        ++stats.fixed_fill_points;
  }
  static constexpr int fill_layer = 2;

  // One step: the row `row` (layer - 1) becomes layer `layer`. Returns the new row.
  ActiveRow step(const ActiveRow& row, int layer) {
    return deployment_step(
        row, layer, stats, collapse,
        [&](const RowLoop& parent, std::vector<Vec2>& secondary) {
          RowLoop loop = offset_loop(parent, size, layer, options);
          apply_distance_tolerance(loop, size, layer, options);
          apply_angle_tolerance(loop, options, secondary);
          return loop;
        },
        [&](RowLoop& piece) { snap_close_points(piece, size, layer, options); },
        [&](RowLoop& l) { apply_distance_tolerance(l, size, layer, options); },
        [this](Vec2 p, int l, NodeOrigin origin) { return place(p, l, origin); });
  }
};

}  // namespace

std::vector<DeployedNode> deploy_nodes(const BoundaryFile& boundary, const BlendedSize& size,
                                       const DeploymentOptions& options, DeploymentStats* stats_out) {
  require(size.geometric != nullptr, "node deployment: no geometric size field");
  require(!boundary.loops.empty(), "boundary of region " + std::to_string(boundary.region_id) + ": no loops");
  DeploymentStats stats;
  Deployer d(boundary, size, options, stats);
  ActiveRow row;
  d.add_boundary_nodes(row);
  // Fixed nodes spaced like a lattice about sqrt(3) h apart: their triangles' centroids first, so
  // that fixed and deployed nodes form one lattice (sqrt(3) refinement) and the offset rows, held
  // off by the clearances, fill only what lies between that lattice and the boundary.
  if (options.fixed_fill_max_edge > 0) {
    d.find_fill_triangles();
    d.fill_fixed_triangles(fill_triangle_max_edge * options.fixed_fill_max_edge);
  }
  const bool show_progress = progress_enabled();  // layers offset, on a terminal only
  for (int layer = 1; layer <= options.max_layers && !row.loops.empty(); ++layer) {
    row = d.step(row, layer);
    if (show_progress) log_step_progress(boundary, layer, d.nodes.size(), row);
    stats.layers = layer;
    stats.loops_per_layer.push_back(static_cast<int>(row.loops.size()));
    int meshed = 0;
    std::vector<LoopSummary> summary;
    summary.reserve(row.loops.size());
    for (const RowLoop& l : row.loops) {
      meshed += l.encloses_unmeshed ? 0 : 1;
      summary.push_back({bounding_box(l.points), signed_area(l.points), l.encloses_unmeshed, l.size()});
    }
    stats.meshed_loops_per_layer.push_back(meshed);
    stats.loops_after_layer.push_back(std::move(summary));
  }
  if (show_progress) log_progress_end();
  // Fixed triangles the rows left empty (larger ones whose rows died against the filled ones):
  // their centroids too, of any size, where the clearances allow.
  if (options.fixed_fill_max_edge > 0) d.fill_fixed_triangles(std::numeric_limits<double>::infinity());
  warn_if_unfinished(boundary, options, row, "the size field");
  if (stats_out) *stats_out = std::move(stats);
  return std::move(d.nodes);
}

}  // namespace offsetmesh::mesh2d
