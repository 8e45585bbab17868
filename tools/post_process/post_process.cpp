#include "tools/post_process/post_process.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <future>
#include <thread>

#include "formats/region_index_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "formats/name_check.hpp"
#include "formats/system_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/json_file.hpp"
#include "libcommon/log.hpp"
#include "libcommon/mesh_picture.hpp"
#include "libcommon/output_tasks.hpp"
#include "tools/post_process/medit_export.hpp"
#include "tools/post_process/triangle_export.hpp"
#include "tools/post_process/msh_export.hpp"
#include "tools/post_process/rcm_ordering.hpp"
#include "tools/post_process/text_writer.hpp"
#include "tools/post_process/vtu_export.hpp"

namespace offsetmesh::post_process {
namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

// The system file's materials and groups must agree with the grid's by id and name (fem2d joins
// the two by id); its names fill groups and materials the meshes left unnamed.
void attach_system_names(Grid& grid, const SystemFile& system, const std::string& system_path, const std::string& index_path) {
  std::vector<NamedId> system_materials;
  for (const MaterialProps& m : system.materials) system_materials.push_back({m.id, m.name});
  const std::string remedy = "the regions and the system file come from different data_input runs; pass the "
                             "system.json written with the regions' geometry, or remake the regions (pre_process --system " +
                             system_path + ", mesh2d)";
  check_names_agree("material", index_path, named_ids(grid.materials), system_path, system_materials, remedy);
  check_names_agree("boundary group", index_path, named_ids(grid.groups), system_path, named_ids(system.groups), remedy);
  for (const auto& sg : system.groups) {
    if (sg.id <= 0) continue;
    auto it = std::find_if(grid.groups.begin(), grid.groups.end(), [&](const BoundaryGroup& g) { return g.id == sg.id; });
    if (it == grid.groups.end()) grid.groups.push_back(sg);
    else if (it->name.empty()) it->name = sg.name;
  }
  std::sort(grid.groups.begin(), grid.groups.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  for (auto& m : grid.materials)
    if (m.name.empty())
      for (const auto& sm : system.materials)
        if (sm.id == m.id) m.name = sm.name;
}

void attach_system_names(Grid& grid, const std::string& system_path, const std::string& index_path) {
  attach_system_names(grid, read_system_file(system_path), system_path, index_path);
}

// W/mesh-stats.json: the figures the driver puts into report.json, so that it need not re-read
// the grid.
void write_mesh_stats(const std::string& path, const PostProcessResult& r) {
  const Json doc = {{"format", "offsetmesh-mesh-stats"},
                    {"version", 1},
                    {"nodes", r.grid.nodes.size()},
                    {"triangles", r.grid.triangles.size()},
                    {"boundary_edges", r.grid.boundary_edges.size()},
                    {"regions", r.grid.regions.size()},
                    {"min_angle_deg", r.quality.min_angle_deg},
                    {"mean_radius_ratio", r.quality.mean_radius_ratio},
                    {"min_radius_ratio", r.quality.min_radius_ratio},
                    {"mesh_area", r.quality.area},
                    {"domain_area", r.domain_area},
                    {"bandwidth_before", r.grid.bandwidth_before},
                    {"bandwidth_after", r.grid.bandwidth_after},
                    {"coalesced_nodes", r.merge.coalesced_nodes},
                    {"interface_edges", r.merge.interface_edges},
                    {"dropped_nodes", r.merge.dropped_nodes},
                    {"warnings", r.warnings}};
  write_file_atomic(path, doc.dump(2) + "\n");
}


// An export (or the picture) left out must not survive from an earlier run beside the new grid.
void remove_left_out_outputs(const std::filesystem::path& dir, const ExportSet& exports, bool picture) {
  std::vector<std::pair<std::string, const char*>> stale;
  if (!picture) stale.emplace_back("mesh.png", "--no-picture");
  if (!exports.vtu) stale.emplace_back("mesh.vtu", "not in --exports");
  if (!exports.msh) stale.emplace_back("mesh.msh", "not in --exports");
  if (!exports.medit) stale.emplace_back("mesh.mesh", "not in --exports");
  if (!exports.triangle)
    for (const char* name : {"mesh.node", "mesh.ele", "mesh.poly"}) stale.emplace_back(name, "not in --exports");
  for (const auto& [name, why] : stale) {
    std::error_code ec;
    if (std::filesystem::remove(dir / name, ec)) log_verbose("removed " + (dir / name).string() + " (" + why + ")");
    else if (ec) throw InputError((dir / name).string() + ": cannot remove an earlier run's output: " + ec.message());
  }
}

// mesh.png: the grid drawn, materials shaded, boundary edges in black, its counts and quality in
// the title.
void draw_grid_picture(const std::string& path, const PostProcessResult& result, const PostProcessOptions& options) {
  const Grid& grid = result.grid;
  std::vector<std::pair<int, int>> edges;
  edges.reserve(grid.boundary_edges.size());
  for (const auto& e : grid.boundary_edges) edges.emplace_back(e.a, e.b);
  MeshDrawing drawing;
  drawing.nodes = grid.nodes;
  drawing.triangles = grid.triangles;
  drawing.triangle_material = grid.triangle_material;
  drawing.boundary_edges = edges;
  PictureOptions picture;
  picture.width_px = options.picture_width_px;
  picture.title = std::to_string(grid.nodes.size()) + " nodes, " + std::to_string(grid.triangles.size()) +
                  " triangles, min angle " + format("%.1f", result.quality.min_angle_deg) + " deg, mean radius ratio " +
                  format("%.3f", result.quality.mean_radius_ratio);
  draw_mesh_png(path, drawing, picture);
}

}  // namespace

ExportSet parse_export_set(const std::string& list) {
  if (list == "all") return {};
  ExportSet set{false, false, false, false};
  if (list == "none") return set;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, end - start);
    if (name == "msh") set.msh = true;
    else if (name == "vtu") set.vtu = true;
    else if (name == "medit") set.medit = true;
    else if (name == "triangle") set.triangle = true;
    else
      throw UsageError("--exports: unknown export '" + name + "' in '" + list +
                       "'; give all, none, or a comma list of msh, vtu, medit, triangle");
    start = end + 1;
  }
  return set;
}

std::size_t output_threads() { return offsetmesh::output_threads(max_output_threads); }

MeshQuality mesh_quality(const Grid& grid, double warning_angle_deg) {
  MeshQuality q;
  if (grid.triangles.empty()) return q;
  q.min_angle_deg = 180;
  q.min_radius_ratio = 1;
  double sum = 0;
  // The smallest angle exactly (min_angle_deg: three atan2) only where it can lower the minimum or
  // fall below the warning angle. The sine squared of a triangle's smallest angle (opposite its
  // shortest edge) is area2^2 over the product of its two longer squared edges; a triangle whose
  // value exceeds the threshold angle's by a relative 1e-9 (far above the rounding of either) has
  // its smallest angle above the threshold, so the figures are those of every angle computed.
  double threshold_deg = -1, threshold_sin2 = 0;
  for (std::size_t i = 0; i < grid.triangles.size(); ++i) {
    const Triangle& t = grid.triangles[i];
    const Vec2 a = grid.nodes[std::size_t(t[0])], b = grid.nodes[std::size_t(t[1])], c = grid.nodes[std::size_t(t[2])];
    const double rr = radius_ratio(a, b, c);
    sum += rr;
    q.min_radius_ratio = std::min(q.min_radius_ratio, rr);
    q.area += 0.5 * orient2d(a, b, c);
    const double limit_deg = std::max(q.min_angle_deg, warning_angle_deg);
    if (limit_deg != threshold_deg) {
      threshold_deg = limit_deg;  // sin is increasing below 90 degrees only
      threshold_sin2 = limit_deg < 90 ? std::pow(std::sin(limit_deg * M_PI / 180), 2) * (1 + 1e-9) : HUGE_VAL;
    }
    const double ab = dot(b - a, b - a), bc = dot(c - b, c - b), ca = dot(a - c, a - c);
    const double area2 = orient2d(a, b, c);
    const double longest = std::max({ab, bc, ca}), middle = std::max(std::min(ab, bc), std::min(std::max(ab, bc), ca));
    if (area2 * area2 > threshold_sin2 * (longest * middle)) continue;
    const double angle = min_angle_deg(a, b, c);
    if (angle < q.min_angle_deg) q.min_angle_deg = angle, q.worst_triangle = i;
    if (angle < warning_angle_deg) ++q.below_warning;
  }
  q.mean_radius_ratio = sum / double(grid.triangles.size());
  return q;
}

std::string quality_warning(const Grid& grid, const MeshQuality& q, double warning_angle_deg) {
  if (grid.triangles.empty() || !(q.min_angle_deg < warning_angle_deg)) return {};
  const Triangle& t = grid.triangles[q.worst_triangle];
  const Vec2 a = grid.nodes[std::size_t(t[0])], b = grid.nodes[std::size_t(t[1])], c = grid.nodes[std::size_t(t[2])];
  const Vec2 centroid{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3};
  std::vector<char> on_boundary(grid.nodes.size(), 0);
  for (const GroupedEdge& e : grid.boundary_edges) on_boundary[std::size_t(e.a)] = on_boundary[std::size_t(e.b)] = 1;
  int boundary_nodes = 0;
  for (int v : t) boundary_nodes += on_boundary[std::size_t(v)];
  const double longest = std::max({distance(a, b), distance(b, c), distance(c, a)});
  const double height = std::fabs(orient2d(a, b, c)) / longest;  // the smallest altitude
  auto named = [](const std::vector<MaterialRef>& refs, int id) {
    for (const MaterialRef& r : refs)
      if (r.id == id) return std::to_string(id) + (r.name.empty() ? "" : " '" + r.name + "'");
    return std::to_string(id);
  };
  std::string where = "at (" + format("%.9g", centroid.x) + ", " + format("%.9g", centroid.y) + ") in region " +
                      named(grid.regions, grid.triangle_region[q.worst_triangle]) + " (material " +
                      named(grid.materials, grid.triangle_material[q.worst_triangle]) + ")";
  std::string cause;
  if (boundary_nodes == 3) {
    cause = "all its nodes are boundary nodes: the boundary pieces there are " + format("%.3g", height) +
            " apart against a boundary spacing of " + format("%.3g", longest) + " (" + format("%.3g", longest / height) +
            ":1): likely a thin strip, a hole very near an edge, or overlapping or nearly touching segments; refine "
            "the boundary there (--boundary-resolution, a region max_size) or widen the gap";
  } else {
    cause = std::to_string(boundary_nodes) + " of its nodes are boundary nodes (height " + format("%.3g", height) +
            ", longest edge " + format("%.3g", longest) +
            "): likely a hole or segment very near the boundary, fixed points very close together, or a size field "
            "that grades faster than the mesh can follow (--gradation)";
  }
  return "mesh quality: " + std::to_string(q.below_warning) + " triangle(s) have an angle below " +
         format("%g", warning_angle_deg) + " deg; the smallest, " + format("%.3g", q.min_angle_deg) +
         " deg, is in the triangle " + where + ": " + cause;
}

namespace {

void warn(PostProcessResult& result, const std::string& message) {
  log_warning(message);
  result.warnings.push_back(message);
}

// The region index and the region meshes it lists, each checked against its entry.
struct IndexedMeshes {
  RegionIndex index;
  std::vector<RegionMesh> meshes;
  std::vector<std::string> sources;  // the mesh files
};

// A region mesh against its entry in the index: the region it holds, and the material and groups
// it carries (copied from the boundary file), which must be the index's.
void check_indexed_mesh(const std::string& index_path, const RegionIndex& index, const RegionIndexEntry& entry,
                        const RegionMesh& mesh, const std::string& mesh_path, const std::string& boundary_path) {
  if (mesh.region_id != entry.id)
    throw InputError(mesh_path + ": holds region " + std::to_string(mesh.region_id) + " but " + index_path +
                     " lists it as region " + std::to_string(entry.id));
  check_names_agree("material", mesh_path, named_ids(std::vector<MaterialRef>{mesh.material}), index_path,
                    {{entry.material_id != 0 ? entry.material_id : mesh.material.id, entry.material}},
                    "the mesh was made from another pre_process run; rerun mesh2d on " + boundary_path);
  check_names_agree("boundary group", mesh_path, named_ids(mesh.groups), index_path, named_ids(index.groups),
                    "the mesh was made from another pre_process run; rerun mesh2d on " + boundary_path);
}

IndexedMeshes read_indexed_meshes(const PostProcessOptions& options) {
  PhaseTimer timer("read region meshes");
  IndexedMeshes in;
  in.index = read_region_index_file(options.index_path);
  if (in.index.regions.empty())
    throw InputError(options.index_path + ": regions: the index lists no regions; pre_process found no closed loop");
  for (const auto& entry : in.index.regions) {
    const std::string mesh_path = resolve_region_file(options.index_path, entry.mesh);
    const std::string boundary_path = resolve_region_file(options.index_path, entry.boundary);
    if (!std::filesystem::exists(mesh_path))
      throw InputError(options.index_path + ": region " + std::to_string(entry.id) + " (" + entry.name +
                       "): mesh file " + mesh_path + " does not exist; run mesh2d on " + boundary_path);
    RegionMesh mesh = read_region_mesh_file(mesh_path);
    check_indexed_mesh(options.index_path, in.index, entry, mesh, mesh_path, boundary_path);
    in.meshes.push_back(std::move(mesh));
    in.sources.push_back(mesh_path);
  }
  return in;
}

// Sources: fem2d applies them from the system file; pre_process located each point and disc
// source in its region, and one outside every region would heat nothing.
void warn_unplaced_sources(const PostProcessOptions& options, const RegionIndex& index, PostProcessResult& result) {
  for (std::size_t i = 0; i < index.sources.size(); ++i) {
    const LocatedSource& src = index.sources[i];
    if (src.region == 0)
      warn(result, options.index_path + ": source " + std::to_string(i) + " (" + src.name +
                       ") lies outside every region and heats nothing");
  }
  if (!index.sources.empty()) log_verbose(std::to_string(index.sources.size()) + " located source(s) in the index");
}

// Merge, coalescing interface nodes; the grid's groups are the index's, by id.
// `system` (optional) stands for options.system_path's file.
// The region meshes are given up to the grid (a lone region's arrays become the grid's).
void merge_indexed_meshes(const PostProcessOptions& options, IndexedMeshes& in, PostProcessResult& result,
                          const SystemFile* system = nullptr) {
  PhaseTimer timer("merge");
  result.grid = merge_region_meshes(std::move(in.meshes), in.sources, {}, &result.merge);
  in.meshes = {};
  for (const auto& g : in.index.groups) {
    if (g.id <= 0) continue;  // reserved (interface, internal): not listed in the grid
    auto it = std::find_if(result.grid.groups.begin(), result.grid.groups.end(), [&](const BoundaryGroup& x) { return x.id == g.id; });
    if (it == result.grid.groups.end()) result.grid.groups.push_back(g);
    else if (it->name.empty()) it->name = g.name;
  }
  std::sort(result.grid.groups.begin(), result.grid.groups.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  if (system != nullptr) attach_system_names(result.grid, *system, options.system_path, options.index_path);
  else if (!options.system_path.empty()) attach_system_names(result.grid, options.system_path, options.index_path);
}

// The merge's figures in the log; warnings for dropped nodes, an area other than the domain's and
// poor quality.
void report_grid(const PostProcessOptions& options, std::size_t region_count, PostProcessResult& result) {
  const Grid& g = result.grid;
  log_verbose("merged " + std::to_string(region_count) + " regions: " + std::to_string(result.merge.input_nodes) +
              " region nodes, " + std::to_string(result.merge.coalesced_nodes) + " coalesced, " +
              std::to_string(result.merge.interface_edges) + " interface edges written once");
  log_verbose("bandwidth before RCM " + std::to_string(g.bandwidth_before) + ", after " + std::to_string(g.bandwidth_after));
  if (result.merge.dropped_nodes)
    warn(result, std::to_string(result.merge.dropped_nodes) + " region mesh nodes are in no triangle and were dropped");
  if (result.domain_area > 0) {
    const double rel = std::abs(result.quality.area - result.domain_area) / result.domain_area;
    log_verbose("mesh area " + format("%.15g", result.quality.area) + ", domain area " + format("%.15g", result.domain_area) +
                ", relative difference " + format("%.2e", rel));
    if (rel > options.area_tolerance)
      warn(result, "mesh area " + format("%.15g", result.quality.area) + " differs from the domain area " +
                       format("%.15g", result.domain_area) + " (relative " + format("%.2e", rel) +
                       "): a hole is meshed or part of a region is missing");
  }
  const std::string quality = quality_warning(result.grid, result.quality, options.quality_warning_angle_deg);
  if (!quality.empty()) warn(result, quality);
}

}  // namespace

PostProcessResult build_grid(const PostProcessOptions& options) {
  PostProcessResult result;
  IndexedMeshes in = read_indexed_meshes(options);        // 1. the index and the region meshes it lists
  result.domain_area = in.index.domain_area;
  warn_unplaced_sources(options, in.index, result);
  const std::size_t region_count = in.meshes.size();
  merge_indexed_meshes(options, in, result);              // 2. merge, coalescing interface nodes (and freeing the region meshes)
  {
    PhaseTimer timer("reverse Cuthill-McKee");            // 3. bandwidth reduction
    reduce_bandwidth(result.grid);
  }
  result.quality = mesh_quality(result.grid, options.quality_warning_angle_deg);
  report_grid(options, region_count, result);
  return result;
}

PostProcessResult build_grid(const RegionIndex& index, std::vector<RegionMesh> meshes, std::vector<std::string> sources,
                             const SystemFile* system, const PostProcessOptions& options) {
  if (index.regions.empty())
    throw InputError(options.index_path + ": regions: the index lists no regions; pre_process found no closed loop");
  if (meshes.size() != index.regions.size() || sources.size() != meshes.size())
    throw InputError(options.index_path + ": " + std::to_string(index.regions.size()) + " regions but " +
                     std::to_string(meshes.size()) + " region meshes (" + std::to_string(sources.size()) + " named)");
  for (std::size_t r = 0; r < meshes.size(); ++r)
    check_indexed_mesh(options.index_path, index, index.regions[r], meshes[r], sources[r],
                       resolve_region_file(options.index_path, index.regions[r].boundary));
  PostProcessResult result;
  std::size_t region_count = meshes.size();
  {
    IndexedMeshes in{index, std::move(meshes), std::move(sources)};
    result.domain_area = in.index.domain_area;
    warn_unplaced_sources(options, in.index, result);
    merge_indexed_meshes(options, in, result, system);  // the region meshes are freed here, before RCM's peak
  }
  {
    PhaseTimer timer("reverse Cuthill-McKee");
    reduce_bandwidth(result.grid);
  }
  result.quality = mesh_quality(result.grid, options.quality_warning_angle_deg);
  report_grid(options, region_count, result);
  return result;
}

void write_outputs(const PostProcessOptions& options, const PostProcessResult& result) {
  const std::filesystem::path dir(options.output_dir);
  std::filesystem::create_directories(dir);
  const Grid& grid = result.grid;
  const ExportSet& exports = options.exports;
  remove_left_out_outputs(dir, exports, options.write_picture);
  auto path = [&dir](const char* name) { return (dir / name).string(); };

  // The output files are independent (each reads the finished grid only): one task each, run on up
  // to output_threads() workers and published together (libcommon/output_tasks.hpp). The node
  // lines are formatted once for the three text exports that hold them, by whichever needs them
  // first (the others wait for it). Roughly the longest first, so that the last to start are short.
  const std::shared_future<NodeLines> node_lines =
      std::async(std::launch::deferred, [&grid] { return NodeLines(grid); }).share();
  std::vector<OutputTask> tasks;
  if (exports.msh)
    tasks.push_back({"write mesh.msh", {path("mesh.msh")},
                     [&, node_lines] { write_msh_file(path("mesh.msh"), grid, node_lines.get()); }});
  if (exports.triangle)
    tasks.push_back({"write mesh.node, mesh.ele, mesh.poly", {path("mesh.node"), path("mesh.ele"), path("mesh.poly")},
                     [&, node_lines] { write_triangle_files(path("mesh"), grid, node_lines.get()); }});
  if (exports.medit)
    tasks.push_back({"write mesh.mesh", {path("mesh.mesh")},
                     [&, node_lines] { write_medit_file(path("mesh.mesh"), grid, node_lines.get()); }});
  tasks.push_back({"write grid.json", {path("grid.json")}, [&] { write_grid_file(path("grid.json"), grid); }});
  if (exports.vtu)
    tasks.push_back({"write mesh.vtu", {path("mesh.vtu")}, [&] { write_vtu_file(path("mesh.vtu"), grid); }});
  if (options.write_picture)
    tasks.push_back({"draw mesh.png", {path("mesh.png")}, [&] { draw_grid_picture(path("mesh.png"), result, options); }});
  tasks.push_back({"write mesh-stats.json", {path("mesh-stats.json")},
                   [&] { write_mesh_stats(path("mesh-stats.json"), result); }});
  run_output_tasks(tasks, std::min(output_threads(), tasks.size()));
}

PostProcessResult run_post_process(const PostProcessOptions& options) {
  PostProcessResult result = build_grid(options);
  write_outputs(options, result);
  const auto& q = result.quality;
  log_info(std::to_string(result.grid.nodes.size()) + " nodes, " + std::to_string(result.grid.triangles.size()) +
           " triangles, min angle " + format("%.1f", q.min_angle_deg) + " deg, mean radius ratio " +
           format("%.3f", q.mean_radius_ratio) + ", bandwidth " + std::to_string(result.grid.bandwidth_before) + " -> " +
           std::to_string(result.grid.bandwidth_after));
  return result;
}

}  // namespace offsetmesh::post_process
