#include "tools/mesh2d/triangulate.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <iterator>
#include <numeric>
#include <queue>
#include <tuple>
#include <sstream>
#include <unordered_set>

#include "libcommon/error.hpp"
#include "tools/mesh2d/insertion_order.hpp"
#include "tools/mesh2d/quality_pass.hpp"
#include "tools/mesh2d/region_cdt.hpp"

namespace offsetmesh::mesh2d {

// The region's boundary CDT: boundary nodes, loop and slit constraints, faces marked by nesting.
struct BoundaryCdt {
  region_cdt::Cdt cdt;
  std::vector<region_cdt::Vertex_handle> handles;  // per boundary node (boundary-file order)
  std::size_t fixed_begin = 0;                     // index of the first fixed node
};

void BoundaryCdtDeleter::operator()(BoundaryCdt* b) const { delete b; }

namespace {

using namespace region_cdt;

std::string format_point(Vec2 p) {
  std::ostringstream out;
  out.precision(10);
  out << "(" << p.x << ", " << p.y << ")";
  return out.str();
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// A point with its input index, the unit CGAL's spatial sort moves: sorting these records instead
// of indices into `points` gives the same permutation (the same random shuffle and the same
// comparisons on the same sequence) while every access stays inside the contiguous records
// (sorting indices read a random point per comparison: 10% of mesh2d's time at 1M triangles).
using IndexedPoint = std::pair<Point, std::size_t>;

// `points` in CGAL's spatial sort order (Hilbert curve with BRIO), for insertion and location with
// the previous point as hint.
std::vector<IndexedPoint> spatially_sorted(std::vector<IndexedPoint> points) {
  if (points.empty()) return points;
  using Pmap = CGAL::First_of_pair_property_map<IndexedPoint>;
  using Sort_traits = CGAL::Spatial_sort_traits_adapter_2<Kernel, Pmap>;
  CGAL::spatial_sort(points.begin(), points.end(), Sort_traits(Pmap()));
  return points;
}

// Inserts `points` (indices 0..n-1) in spatially sorted order; returns a handle per index.
// Coincident points share one vertex whose info is the smallest index.
std::vector<Vertex_handle> insert_points(Cdt& cdt, const std::vector<Point>& points) {
  std::vector<IndexedPoint> records;
  records.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) records.emplace_back(points[i], i);
  std::vector<Vertex_handle> handles(points.size());
  Face_handle hint;
  for (const auto& [p, i] : spatially_sorted(std::move(records))) {
    Vertex_handle v = cdt.insert(p, hint);
    if (v->info().input < 0 || static_cast<int>(i) < v->info().input) v->info().input = static_cast<int>(i);
    handles[i] = v;
    hint = v->face();
  }
  return handles;
}

// Flood fill from the infinite face: crossing a loop segment raises the nesting level by one,
// crossing a slit or an unconstrained edge keeps it (a slit has the region on both sides).
// 0-1 breadth-first search, so each face gets its smallest crossing count.
void mark_nesting(Cdt& cdt, const std::unordered_set<std::uint64_t>& loop_edges) {
  for (Face_handle f : cdt.all_face_handles()) f->info().nesting = -1;
  std::deque<Face_handle> queue;
  cdt.infinite_face()->info().nesting = 0;
  queue.push_back(cdt.infinite_face());
  while (!queue.empty()) {
    Face_handle f = queue.front();
    queue.pop_front();
    const int level = f->info().nesting;
    for (int i = 0; i < 3; ++i) {
      Face_handle g = f->neighbor(i);
      bool crosses_loop = false;
      if (f->is_constrained(i)) {
        const Vertex_handle a = f->vertex(Cdt::cw(i)), b = f->vertex(Cdt::ccw(i));
        crosses_loop = !cdt.is_infinite(a) && !cdt.is_infinite(b) && loop_edges.count(edge_key(a->info().input, b->info().input)) > 0;
      }
      const int next = level + (crosses_loop ? 1 : 0);
      if (g->info().nesting < 0 || next < g->info().nesting) {
        g->info().nesting = next;
        if (crosses_loop) queue.push_back(g); else queue.push_front(g);
      }
    }
  }
}

BoundaryCdt build_boundary_cdt(const BoundaryFile& boundary) {
  const std::string label = region_label(boundary);
  require(!boundary.loops.empty(), label + ": the boundary file has no loops");
  const std::vector<Vec2> positions = boundary_nodes_in_order(boundary);
  std::vector<Point> points;
  points.reserve(positions.size());
  for (const Vec2& p : positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))  // messages built only on failure: once per node
      throw InputError(label + ": boundary node at " + format_point(p) + " is not finite");
    points.emplace_back(p.x, p.y);
  }
  BoundaryCdt result;
  result.handles = insert_points(result.cdt, points);
  Cdt& cdt = result.cdt;

  // Constraints: every loop segment (closed) and every slit segment (open).
  std::unordered_set<std::uint64_t> loop_edges;
  std::size_t base = 0;
  for (std::size_t li = 0; li < boundary.loops.size(); ++li) {
    const std::size_t m = boundary.loops[li].points.size();
    if (m < 3) throw InputError(label + ": loop " + std::to_string(li) + " has " + std::to_string(m) + " points; a loop needs at least 3");
    for (std::size_t i = 0; i < m; ++i) {
      const Vertex_handle a = result.handles[base + i], b = result.handles[base + (i + 1) % m];
      if (a == b)
        throw InputError(label + ": loop " + std::to_string(li) + " segment " + std::to_string(i) + " has zero length at " +
                         format_point(boundary.loops[li].points[i]));
      cdt.insert_constraint(a, b);
      loop_edges.insert(edge_key(a->info().input, b->info().input));
    }
    base += m;
  }
  for (std::size_t si = 0; si < boundary.slits.size(); ++si) {
    const std::size_t m = boundary.slits[si].points.size();
    for (std::size_t i = 0; i + 1 < m; ++i) {
      const Vertex_handle a = result.handles[base + i], b = result.handles[base + i + 1];
      if (a == b) throw InputError(label + ": slit " + std::to_string(si) + " segment " + std::to_string(i) + " has zero length");
      cdt.insert_constraint(a, b);
    }
    base += m;
  }
  result.fixed_begin = base;

  // No Steiner points: a vertex CGAL created at a constraint intersection means the boundary
  // segments cross each other.
  for (Vertex_handle v : cdt.finite_vertex_handles())
    if (v->info().input < 0)
      throw InputError(label + ": boundary segments intersect at " + format_point({v->point().x(), v->point().y()}) +
                       "; the region's loops and slits must not cross (check the geometry for self-intersections)");

  // Every segment must be one CDT edge: a boundary node (of another loop, a slit or a fixed node)
  // lying exactly on a segment splits it, and the mesh could not carry the segment as one edge.
  base = 0;
  auto check_edge = [&](Vertex_handle a, Vertex_handle b, const std::string& what, std::size_t i) {
    if (!cdt.is_edge(a, b))
      throw InputError(label + ": a boundary node lies on " + what + " segment " + std::to_string(i) + " from " +
                       format_point({a->point().x(), a->point().y()}) + " to " + format_point({b->point().x(), b->point().y()}) +
                       "; split the segment at that node in the geometry");
  };
  for (std::size_t li = 0; li < boundary.loops.size(); ++li) {
    const std::size_t m = boundary.loops[li].points.size();
    for (std::size_t i = 0; i < m; ++i)
      check_edge(result.handles[base + i], result.handles[base + (i + 1) % m], "loop " + std::to_string(li), i);
    base += m;
  }
  for (std::size_t si = 0; si < boundary.slits.size(); ++si) {
    const std::size_t m = boundary.slits[si].points.size();
    for (std::size_t i = 0; i + 1 < m; ++i)
      check_edge(result.handles[base + i], result.handles[base + i + 1], "slit " + std::to_string(si), i);
    base += m;
  }

  // After the constraints: the loop edge keys use the representative vertices' inputs, which are
  // final now (coincident nodes were merged on insertion).
  mark_nesting(cdt, loop_edges);
  return result;
}

// The steps of triangulate_region.

// The deployment lists the boundary nodes first, in boundary-file order; fixed nodes lie inside the
// region (on a segment is allowed: they then split nothing, since CGAL found them before the
// constraints; the constraint passes through them).
void check_boundary_nodes(const BoundaryFile& boundary, const std::vector<DeployedNode>& nodes, const BoundaryCdt& b,
                          TriangulationStats& stats) {
  const std::string label = region_label(boundary);
  const Cdt& cdt = b.cdt;
  const std::size_t nb = b.handles.size();
  stats.boundary_nodes = nb;
  if (nodes.size() < nb)
    throw std::logic_error(label + ": triangulate_region got " + std::to_string(nodes.size()) +
                           " nodes, fewer than the " + std::to_string(nb) + " boundary nodes");
  {
    const std::vector<Vec2> positions = boundary_nodes_in_order(boundary);
    for (std::size_t i = 0; i < nb; ++i)
      if (!(nodes[i].position == positions[i]))
        throw std::logic_error(label + ": node " + std::to_string(i) + " at " + format_point(nodes[i].position) +
                               " is not boundary node " + format_point(positions[i]) + " (deployment must list boundary nodes first)");
  }
  for (std::size_t i = 0; i < nb; ++i)
    if (b.handles[i]->info().input != static_cast<int>(i)) ++stats.merged_boundary_nodes;
  for (std::size_t i = b.fixed_begin; i < nb; ++i) {
    bool inside = false;
    Cdt::Face_circulator fc = cdt.incident_faces(b.handles[i]), done = fc;
    do {
      if (!cdt.is_infinite(fc) && fc->info().in_region()) inside = true;
    } while (++fc != done && !inside);
    require(inside, label + ": fixed node " + std::to_string(i - b.fixed_begin) + " at " + format_point(nodes[i].position) +
                        " lies outside the region");
  }
}

// Deployed nodes, spatially ordered, each located (with the previous one as hint) and inserted only
// when strictly inside the region, not on a constraint and not a duplicate. All faces a Delaunay
// insertion creates are incident to the new vertex and lie in the cavity, which no constraint
// crosses, so they inherit the located face's nesting level. The order: Hilbert curve in BRIO
// rounds (insertion_order.hpp; 10% faster than CGAL's spatial_sort at 1M triangles and the same
// triangulation). The sorted copy is freed on return, before the output is built beside the CDT
// (where the peak memory is reached).
void insert_deployed_nodes(BoundaryCdt& b, const std::vector<DeployedNode>& nodes, TriangulationStats& stats) {
  Cdt& cdt = b.cdt;
  const std::size_t nb = b.handles.size();
  const std::vector<OrderedPoint> deployed =
      insertion_order(nodes.size() - nb, [&](std::size_t i) { return nodes[nb + i].position; });
  Face_handle hint = cdt.infinite_face();
  for (const OrderedPoint& o : deployed) {
    if (!std::isfinite(o.position.x) || !std::isfinite(o.position.y)) { ++stats.dropped_outside; continue; }
    const Point p(o.position.x, o.position.y);
    Cdt::Locate_type lt;
    int li;
    Face_handle f = cdt.locate(p, lt, li, hint);
    hint = f;
    if (lt == Cdt::VERTEX) { ++stats.dropped_duplicate; continue; }
    if (lt == Cdt::OUTSIDE_CONVEX_HULL || lt == Cdt::OUTSIDE_AFFINE_HULL || !f->info().in_region()) {
      ++stats.dropped_outside;
      continue;
    }
    if (lt == Cdt::EDGE && f->is_constrained(li)) { ++stats.dropped_on_constraint; continue; }
    const int level = f->info().nesting;
    Vertex_handle v = cdt.insert(p, lt, f, li);
    v->info().input = static_cast<int>(nb + o.index);
    Cdt::Face_circulator fc = cdt.incident_faces(v), done = fc;
    do fc->info().nesting = level;
    while (++fc != done);
    hint = v->face();
  }
}

// The output index of every input (-1: not in the CDT), numbered in input order; each CDT vertex
// records its own. Boundary nodes keep their input coordinates; deployed and inserted ones come
// from the CDT (smoothing moves nodes). The CDT's vertices are read in their own (memory) order
// and each writes its output slot: reading them in input order instead chased one random vertex
// per node (at 1M triangles the largest cost of this step).
std::vector<int> number_kept_nodes(Cdt& cdt, std::size_t total, const std::vector<DeployedNode>& nodes, std::size_t nb,
                                   RegionMesh& mesh) {
  std::vector<int> mesh_index(total, -1);  // kept inputs: 0 first, then their output index
  for (Vertex_handle v : cdt.finite_vertex_handles()) mesh_index[v->info().input] = 0;
  int kept = 0;
  for (int& k : mesh_index)
    if (k >= 0) k = kept++;
  mesh.nodes.resize(kept);
  for (Vertex_handle v : cdt.finite_vertex_handles()) {
    const std::size_t i = static_cast<std::size_t>(v->info().input);
    v->info().output = mesh_index[i];
    mesh.nodes[v->info().output] = i < nb ? nodes[i].position : Vec2{v->point().x(), v->point().y()};
  }
  return mesh_index;
}

// The boundary file's point ids per boundary node (boundary-file order; -1 where it gives none).
std::vector<long> boundary_file_ids(const BoundaryFile& boundary) {
  std::vector<long> file_ids;
  for (const BoundaryLoop& loop : boundary.loops) {
    for (std::size_t i = 0; i < loop.points.size(); ++i) file_ids.push_back(i < loop.point_ids.size() ? loop.point_ids[i] : -1);
  }
  for (const BoundarySlit& slit : boundary.slits)
    for (std::size_t i = 0; i < slit.points.size(); ++i) file_ids.push_back(i < slit.point_ids.size() ? slit.point_ids[i] : -1);
  for (std::size_t i = 0; i < boundary.fixed_nodes.size(); ++i) file_ids.push_back(i < boundary.fixed_ids.size() ? boundary.fixed_ids[i] : -1);
  return file_ids;
}

// Origin, layer and boundary id of every kept node, in output order: inputs past `nodes` are the
// quality pass's off-centres.
void node_attributes(const BoundaryFile& boundary, const BoundaryCdt& b, const std::vector<DeployedNode>& nodes,
                     const std::vector<int>& inserted_layers, const std::vector<int>& mesh_index, RegionMesh& mesh) {
  const std::size_t nb = b.handles.size();
  const std::vector<long> file_ids = boundary_file_ids(boundary);
  const std::size_t kept = mesh.nodes.size();
  mesh.origin.reserve(kept);
  mesh.layer.reserve(kept);
  mesh.boundary_ids.reserve(kept);
  for (std::size_t i = 0; i < mesh_index.size(); ++i) {
    if (mesh_index[i] < 0) continue;
    if (i >= nodes.size()) {
      mesh.origin.push_back(NodeOrigin::secondary);
      mesh.layer.push_back(inserted_layers[i - nodes.size()]);
      mesh.boundary_ids.push_back(-1);
    } else if (i < nb) {
      const DeployedNode& n = nodes[i];
      mesh.origin.push_back(i >= b.fixed_begin ? NodeOrigin::fixed : NodeOrigin::boundary);
      mesh.layer.push_back(0);
      mesh.boundary_ids.push_back(n.boundary_id >= 0 ? n.boundary_id : file_ids[i]);
    } else {
      const DeployedNode& n = nodes[i];
      mesh.origin.push_back(n.origin);
      mesh.layer.push_back(n.layer);
      mesh.boundary_ids.push_back(n.boundary_id);
    }
  }
}

// The region's triangles (CGAL faces are CCW) and its boundary edges; `mesh_index` gets every
// boundary node's representative (coincident nodes were merged on insertion).
void region_triangles_and_edges(const BoundaryFile& boundary, const BoundaryCdt& b, std::vector<int>& mesh_index,
                                RegionMesh& mesh) {
  const Cdt& cdt = b.cdt;
  for (std::size_t i = 0; i < b.handles.size(); ++i) mesh_index[i] = mesh_index[b.handles[i]->info().input];
  mesh.triangles.reserve(cdt.number_of_faces());
  for (Face_handle f : cdt.finite_face_handles())
    if (f->info().in_region())
      mesh.triangles.push_back({f->vertex(0)->info().output, f->vertex(1)->info().output, f->vertex(2)->info().output});
  std::size_t base = 0;
  for (const BoundaryLoop& loop : boundary.loops) {
    const std::size_t m = loop.points.size();
    for (std::size_t i = 0; i < m; ++i)
      mesh.boundary_edges.push_back({mesh_index[base + i], mesh_index[base + (i + 1) % m], i < loop.groups.size() ? loop.groups[i] : 0});
    base += m;
  }
  for (const BoundarySlit& slit : boundary.slits) {
    const std::size_t m = slit.points.size();
    for (std::size_t i = 0; i + 1 < m; ++i)
      mesh.boundary_edges.push_back({mesh_index[base + i], mesh_index[base + i + 1], i < slit.groups.size() ? slit.groups[i] : -1});
    base += m;
  }
}

// The region mesh from the CDT: kept nodes in input order, their attributes, triangles, edges.
RegionMesh region_mesh(const BoundaryFile& boundary, BoundaryCdt& b, const std::vector<DeployedNode>& nodes,
                       const std::vector<int>& inserted_layers) {
  RegionMesh mesh;
  mesh.region_id = boundary.region_id;
  mesh.region_name = boundary.region_name;
  mesh.material = boundary.material;
  mesh.groups = boundary.groups;
  const std::size_t total = nodes.size() + inserted_layers.size();
  std::vector<int> mesh_index = number_kept_nodes(b.cdt, total, nodes, b.handles.size(), mesh);
  node_attributes(boundary, b, nodes, inserted_layers, mesh_index, mesh);
  region_triangles_and_edges(boundary, b, mesh_index, mesh);
  return mesh;
}

}  // namespace

std::string region_label(const BoundaryFile& boundary) {
  std::string s = "region " + std::to_string(boundary.region_id);
  if (!boundary.region_name.empty()) s += " (" + boundary.region_name + ")";
  return s;
}

std::vector<Vec2> boundary_nodes_in_order(const BoundaryFile& boundary) {
  std::vector<Vec2> nodes;
  for (const BoundaryLoop& loop : boundary.loops) nodes.insert(nodes.end(), loop.points.begin(), loop.points.end());
  for (const BoundarySlit& slit : boundary.slits) nodes.insert(nodes.end(), slit.points.begin(), slit.points.end());
  nodes.insert(nodes.end(), boundary.fixed_nodes.begin(), boundary.fixed_nodes.end());
  return nodes;
}

BoundaryCdtPtr prepare_boundary_cdt(const BoundaryFile& boundary) {
  return BoundaryCdtPtr(new BoundaryCdt(build_boundary_cdt(boundary)));
}

BoundaryTriangulation triangulate_boundary(const BoundaryFile& boundary) {
  return triangulate_boundary(*prepare_boundary_cdt(boundary));
}

BoundaryTriangulation triangulate_boundary(const BoundaryCdt& b) {
  BoundaryTriangulation out;
  std::vector<int> vertex_node(b.handles.size(), -1);  // by representative input index
  out.input_to_node.resize(b.handles.size());
  for (std::size_t i = 0; i < b.handles.size(); ++i) {
    const int rep = b.handles[i]->info().input;
    if (vertex_node[rep] < 0) {
      vertex_node[rep] = static_cast<int>(out.nodes.size());
      out.nodes.push_back({b.handles[i]->point().x(), b.handles[i]->point().y()});
    }
    out.input_to_node[i] = vertex_node[rep];
  }
  for (Face_handle f : b.cdt.finite_face_handles()) {
    out.triangles.push_back({vertex_node[f->vertex(0)->info().input], vertex_node[f->vertex(1)->info().input],
                             vertex_node[f->vertex(2)->info().input]});
    out.in_region.push_back(f->info().in_region() ? 1 : 0);
  }
  return out;
}

RegionMesh triangulate_region(const BoundaryFile& boundary, const std::vector<DeployedNode>& nodes,
                              TriangulationStats* stats_out, const QualityOptions& quality) {
  return triangulate_region(prepare_boundary_cdt(boundary), boundary, nodes, stats_out, quality);
}

RegionMesh triangulate_region(BoundaryCdtPtr boundary_cdt, const BoundaryFile& boundary, const std::vector<DeployedNode>& nodes,
                              TriangulationStats* stats_out, const QualityOptions& quality) {
  require(boundary_cdt != nullptr, region_label(boundary) + ": no boundary CDT given");
  TriangulationStats stats;
  stats.input_nodes = nodes.size();
  BoundaryCdt& b = *boundary_cdt;
  check_boundary_nodes(boundary, nodes, b, stats);
  insert_deployed_nodes(b, nodes, stats);
  std::vector<int> inserted_layers;
  if (quality.improve)
    inserted_layers = run_quality_pass(b.cdt, static_cast<int>(b.handles.size()), nodes, quality, stats,
                                       static_cast<int>(nodes.size()), b.cdt.number_of_vertices());
  RegionMesh mesh = region_mesh(boundary, b, nodes, inserted_layers);
  if (stats_out) *stats_out = stats;
  return mesh;
}

}  // namespace offsetmesh::mesh2d
