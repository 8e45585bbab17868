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
#include "libcommon/output_set.hpp"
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
void attach_system_names(Grid& grid, const std::string& system_path, const std::string& index_path) {
  const SystemFile system = read_system_file(system_path);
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

std::size_t output_threads() {
  const unsigned hw = std::thread::hardware_concurrency();
  return std::clamp<std::size_t>(hw == 0 ? 1 : hw, 1, max_output_threads);
}

MeshQuality mesh_quality(const Grid& grid, double warning_angle_deg) {
  MeshQuality q;
  if (grid.triangles.empty()) return q;
  q.min_angle_deg = 180;
  q.min_radius_ratio = 1;
  double sum = 0;
  for (std::size_t i = 0; i < grid.triangles.size(); ++i) {
    const Triangle& t = grid.triangles[i];
    const Vec2 a = grid.nodes[std::size_t(t[0])], b = grid.nodes[std::size_t(t[1])], c = grid.nodes[std::size_t(t[2])];
    const double rr = radius_ratio(a, b, c);
    sum += rr;
    q.min_radius_ratio = std::min(q.min_radius_ratio, rr);
    const double angle = min_angle_deg(a, b, c);
    if (angle < q.min_angle_deg) q.min_angle_deg = angle, q.worst_triangle = i;
    if (angle < warning_angle_deg) ++q.below_warning;
    q.area += 0.5 * orient2d(a, b, c);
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

PostProcessResult build_grid(const PostProcessOptions& options) {
  PostProcessResult result;
  auto warn = [&result](const std::string& message) {
    log_warning(message);
    result.warnings.push_back(message);
  };

  // 1. The index and the region meshes it lists.
  std::vector<RegionMesh> meshes;
  std::vector<std::string> sources;
  RegionIndex index;
  {
    PhaseTimer timer("read region meshes");
    index = read_region_index_file(options.index_path);
    if (index.regions.empty())
      throw InputError(options.index_path + ": regions: the index lists no regions; pre_process found no closed loop");
    for (const auto& entry : index.regions) {
      const std::string mesh_path = resolve_region_file(options.index_path, entry.mesh);
      const std::string boundary_path = resolve_region_file(options.index_path, entry.boundary);
      if (!std::filesystem::exists(mesh_path))
        throw InputError(options.index_path + ": region " + std::to_string(entry.id) + " (" + entry.name +
                         "): mesh file " + mesh_path + " does not exist; run mesh2d on " + boundary_path);
      RegionMesh mesh = read_region_mesh_file(mesh_path);
      if (mesh.region_id != entry.id)
        throw InputError(mesh_path + ": holds region " + std::to_string(mesh.region_id) + " but " +
                         options.index_path + " lists it as region " + std::to_string(entry.id));
      // The mesh carries its region's material and groups (copied from the boundary file); they
      // must be the index's.
      check_names_agree("material", mesh_path, named_ids(std::vector<MaterialRef>{mesh.material}), options.index_path,
                        {{entry.material_id != 0 ? entry.material_id : mesh.material.id, entry.material}},
                        "the mesh was made from another pre_process run; rerun mesh2d on " + boundary_path);
      check_names_agree("boundary group", mesh_path, named_ids(mesh.groups), options.index_path, named_ids(index.groups),
                        "the mesh was made from another pre_process run; rerun mesh2d on " + boundary_path);
      meshes.push_back(std::move(mesh));
      sources.push_back(mesh_path);
    }
  }
  result.domain_area = index.domain_area;
  // Sources: fem2d applies them from the system file; pre_process located each point and disc
  // source in its region, and one outside every region would heat nothing.
  for (std::size_t i = 0; i < index.sources.size(); ++i) {
    const LocatedSource& src = index.sources[i];
    if (src.region == 0)
      warn(options.index_path + ": source " + std::to_string(i) + " (" + src.name +
                  ") lies outside every region and heats nothing");
  }
  if (!index.sources.empty()) log_verbose(std::to_string(index.sources.size()) + " located source(s) in the index");

  // 2. Merge, coalescing interface nodes.
  {
    PhaseTimer timer("merge");
    result.grid = merge_region_meshes(meshes, sources, {}, &result.merge);
    for (const auto& g : index.groups) {
      if (g.id <= 0) continue;  // reserved (interface, internal): not listed in the grid
      auto it = std::find_if(result.grid.groups.begin(), result.grid.groups.end(), [&](const BoundaryGroup& x) { return x.id == g.id; });
      if (it == result.grid.groups.end()) result.grid.groups.push_back(g);
      else if (it->name.empty()) it->name = g.name;
    }
    std::sort(result.grid.groups.begin(), result.grid.groups.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    if (!options.system_path.empty()) attach_system_names(result.grid, options.system_path, options.index_path);
  }

  // 3. Bandwidth reduction.
  {
    PhaseTimer timer("reverse Cuthill-McKee");
    reduce_bandwidth(result.grid);
  }
  result.quality = mesh_quality(result.grid, options.quality_warning_angle_deg);

  const Grid& g = result.grid;
  log_verbose("merged " + std::to_string(meshes.size()) + " regions: " + std::to_string(result.merge.input_nodes) +
              " region nodes, " + std::to_string(result.merge.coalesced_nodes) + " coalesced, " +
              std::to_string(result.merge.interface_edges) + " interface edges written once");
  log_verbose("bandwidth before RCM " + std::to_string(g.bandwidth_before) + ", after " + std::to_string(g.bandwidth_after));
  if (result.merge.dropped_nodes)
    warn(std::to_string(result.merge.dropped_nodes) + " region mesh nodes are in no triangle and were dropped");
  if (result.domain_area > 0) {
    const double rel = std::abs(result.quality.area - result.domain_area) / result.domain_area;
    log_verbose("mesh area " + format("%.15g", result.quality.area) + ", domain area " + format("%.15g", result.domain_area) +
                ", relative difference " + format("%.2e", rel));
    if (rel > options.area_tolerance)
      warn("mesh area " + format("%.15g", result.quality.area) + " differs from the domain area " +
                  format("%.15g", result.domain_area) + " (relative " + format("%.2e", rel) +
                  "): a hole is meshed or part of a region is missing");
  }
  const std::string quality = quality_warning(result.grid, result.quality, options.quality_warning_angle_deg);
  if (!quality.empty()) warn(quality);
  return result;
}

void write_outputs(const PostProcessOptions& options, const PostProcessResult& result) {
  const std::filesystem::path dir(options.output_dir);
  std::filesystem::create_directories(dir);
  const Grid& grid = result.grid;

  // The output files are independent (each reads the finished grid only): they are written by
  // up to output_threads workers at once, so the second core formats numbers and draws the picture
  // while the first writes. Each task's time is logged after all have finished, in a fixed order
  // (log lines from several threads could interleave).
  struct OutputTask {
    std::string phase;
    std::function<void()> run;
    double seconds = 0;
  };
  std::vector<OutputTask> tasks;
  const ExportSet& exports = options.exports;
  // The node lines are formatted once for the three text exports that hold them, by whichever
  // needs them first (the others wait for it).
  const std::shared_future<NodeLines> node_lines =
      std::async(std::launch::deferred, [&grid] { return NodeLines(grid); }).share();
  // Roughly the longest first, so that the last to start are short.
  if (exports.msh)
    tasks.push_back({"write mesh.msh", [&grid, &dir, node_lines] {
                       write_msh_file((dir / "mesh.msh").string(), grid, node_lines.get());
                     }});
  if (exports.triangle)
    tasks.push_back({"write mesh.node, mesh.ele, mesh.poly", [&grid, &dir, node_lines] {
                       write_triangle_files((dir / "mesh").string(), grid, node_lines.get());
                     }});
  if (exports.medit)
    tasks.push_back({"write mesh.mesh", [&grid, &dir, node_lines] {
                       write_medit_file((dir / "mesh.mesh").string(), grid, node_lines.get());
                     }});
  tasks.push_back({"write grid.json", [&] { write_grid_file((dir / "grid.json").string(), grid); }});
  if (exports.vtu) tasks.push_back({"write mesh.vtu", [&] { write_vtu_file((dir / "mesh.vtu").string(), grid); }});
  if (options.write_picture)
    tasks.push_back({"draw mesh.png", [&] {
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
                                       " triangles, min angle " + format("%.1f", result.quality.min_angle_deg) +
                                       " deg, mean radius ratio " + format("%.3f", result.quality.mean_radius_ratio);
                       draw_mesh_png((dir / "mesh.png").string(), drawing, picture);
                     }});
  // An export left out must not survive from an earlier run beside the new grid.
  std::vector<std::string> stale;
  if (!exports.vtu) stale.push_back("mesh.vtu");
  if (!exports.msh) stale.push_back("mesh.msh");
  if (!exports.medit) stale.push_back("mesh.mesh");
  if (!exports.triangle) stale.insert(stale.end(), {"mesh.node", "mesh.ele", "mesh.poly"});
  for (const auto& name : stale) {
    std::error_code ec;
    if (std::filesystem::remove(dir / name, ec)) log_verbose("removed " + (dir / name).string() + " (not in --exports)");
    else if (ec) throw InputError((dir / name).string() + ": cannot remove an earlier run's export: " + ec.message());
  }
  tasks.push_back({"write mesh-stats.json", [&] { write_mesh_stats((dir / "mesh-stats.json").string(), result); }});

  // All or nothing: the files are renamed into place only when every task has written its own;
  // a failure removes the temporaries and this set's files from an earlier run (output_set.hpp).
  std::vector<std::string> members = {(dir / "grid.json").string(), (dir / "mesh-stats.json").string()};
  if (exports.msh) members.push_back((dir / "mesh.msh").string());
  if (exports.vtu) members.push_back((dir / "mesh.vtu").string());
  if (exports.medit) members.push_back((dir / "mesh.mesh").string());
  if (exports.triangle)
    for (const char* ext : {".node", ".ele", ".poly"}) members.push_back((dir / "mesh").string() + ext);
  if (options.write_picture) members.push_back((dir / "mesh.png").string());
  OutputSet output_set(std::move(members));

  const auto wall = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(tasks.size());
  auto worker = [&] {
    for (std::size_t k; (k = next++) < tasks.size();) {
      const auto start = std::chrono::steady_clock::now();
      try {
        tasks[k].run();
      } catch (...) {
        errors[k] = std::current_exception();
      }
      tasks[k].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  };
  const std::size_t threads = std::min(tasks.size(), output_threads());
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)  // the first failing task in the fixed order
    if (e) {
      output_set.abort();
      std::rethrow_exception(e);
    }
  output_set.commit();
  for (const auto& t : tasks) log_verbose(t.phase + ": " + format("%.3f", t.seconds) + " s");
  log_verbose("outputs on " + std::to_string(threads) + " thread(s): " +
              format("%.3f", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count()) + " s");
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
