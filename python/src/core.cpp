// offsetmesh._core: the stages data_input -> pre_process -> mesh2d -> post_process run in this
// process, through the tools' libraries, on a problem file (the Python package writes a dict or
// arrays to one first, offsetmesh/__init__.py). Each stage's result goes to the next in memory, no
// stage file written or read: the objects are those the executables read back from their files,
// so the mesh is the executables' mesh byte for byte (docs/decisions.md#python-in-memory); the
// grid's arrays are handed to numpy without a copy (views kept alive by a capsule owning the grid).
// The GIL is released while the stages run. InputError and UsageError come out as ValueError with
// the tool's message (the caller's temporary paths replaced by the names the caller gave),
// anything else as RuntimeError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "formats/boundary_file.hpp"
#include "formats/density_file.hpp"
#include "formats/geometry_file.hpp"
#include "formats/grid_file.hpp"
#include "formats/region_mesh_file.hpp"
#include "formats/solution_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/log.hpp"
#include "tools/data_input/boundary_resampling.hpp"
#include "tools/data_input/data_input.hpp"
#include "tools/mesh2d/loop_layout.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"
#include "tools/post_process/post_process.hpp"
#include "tools/pre_process/region_split.hpp"

namespace py = pybind11;
using namespace offsetmesh;

namespace {

struct MeshRequest {
  std::string input;          // the problem file data_input reads
  std::string work;           // the caller's temporary folder (the problem or density file it wrote)
  std::vector<std::pair<std::string, std::string>> names;  // path in messages -> the caller's name
  std::optional<int> boundary_resolution, physics_resolution;
  bool convex_hull = false;
  std::string placement = "staggered";
  std::string quality = "improve";
  std::string size_expression;
  std::string density;        // a density file (mesh2d --density, data_input --density)
  bool boundary_density = true;  // the boundary spacing also at most the density's h
  double max_nodes = mesh2d::default_max_nodes;
};

struct MeshOutcome {
  post_process::PostProcessResult post;
  double h0 = 0;
  std::size_t region_count = 0;
  // Wall and process CPU seconds per stage, in the order the stages ran.
  struct StageTime {
    const char* stage;
    double wall_s, cpu_s;
  };
  std::vector<StageTime> times;
  void timed(const char* stage, Stopwatch& t) {
    times.push_back({stage, t.wall_s(), t.cpu_s()});
    t.restart();
  }
};

// The stages as scripts/adapt runs them for one geometry-only iteration (data_input, pre_process
// --system, mesh2d on each region, post_process --system), each stage's result handed to the next
// in memory: the same objects the executables write and read back (the stage files' numbers are
// exact: shortest round-trip text or raw binary), so the same grid, without the files. Messages
// name the files the executables would have used, relative to their folder (regions/...).
MeshOutcome run_stages(const MeshRequest& request) {
  MeshOutcome out;
  const std::string geometry_path = "geometry.json", system_path = "system.json", index_path = "regions/index.json";

  Stopwatch t;
  data_input::DataInputOptions di;
  di.input = request.input;
  di.boundary_resolution = request.boundary_resolution;
  di.physics_resolution = request.physics_resolution;
  di.convex_hull = request.convex_hull;
  if (!request.density.empty() && request.boundary_density) {  // as data_input --density
    data_input::DensityNodes nodes = data_input::read_density_nodes(request.density);
    di.discretisation.spacing_samples = std::move(nodes.boundary);
    di.density_interior_nodes = std::move(nodes.interior);
  }
  data_input::DataInputResult input = data_input::run_data_input(di);
  out.timed("data_input", t);

  out.h0 = input.geometry.h0;
  pre_process::RegionSplit split = pre_process::split_regions(input.geometry, geometry_path, &input.system, system_path);
  out.timed("pre_process", t);

  out.region_count = split.index.regions.size();
  mesh2d::Mesh2dOptions m;
  m.deployment.placement = request.placement == "paper" ? mesh2d::Placement::paper : mesh2d::Placement::staggered;
  m.quality.improve = request.quality == "improve";
  m.size_expression = request.size_expression;
  m.max_nodes = request.max_nodes;
  m.compute_quality = false;
  std::optional<DensityField> density;
  if (!request.density.empty()) density = read_density_file(request.density);
  std::vector<RegionMesh> meshes;
  std::vector<std::string> sources;
  meshes.reserve(split.index.regions.size());
  for (const RegionIndexEntry& entry : split.index.regions) {
    if (entry.id < 1 || std::size_t(entry.id) > split.regions.size() || split.regions[std::size_t(entry.id - 1)].region_id != entry.id)
      throw std::logic_error("pre_process's split: no boundary for region " + std::to_string(entry.id));
    const BoundaryFile& boundary = split.regions[std::size_t(entry.id - 1)];
    mesh2d::check_loop_layout(boundary, "regions/" + entry.boundary);
    meshes.push_back(std::move(mesh2d::mesh_region(boundary, m, density ? &*density : nullptr).mesh));
    sources.push_back("regions/" + entry.mesh);
  }
  split.regions.clear();
  split.regions.shrink_to_fit();
  out.timed("mesh2d", t);

  post_process::PostProcessOptions pp;
  pp.index_path = index_path;
  pp.system_path = system_path;
  pp.write_picture = false;
  out.post = post_process::build_grid(split.index, std::move(meshes), std::move(sources), &input.system, pp);
  out.timed("post_process", t);
  return out;
}

std::string renamed(std::string message, const MeshRequest& request) {
  for (const auto& [from, to] : request.names) {
    if (from.empty()) continue;
    for (std::size_t at; (at = message.find(from)) != std::string::npos;) message.replace(at, from.size(), to);
  }
  return message;
}

// A numpy view of `count` rows of `columns` values of T, `stride` bytes apart, inside memory that
// `owner` keeps alive.
template <typename T>
py::array view(const void* data, std::size_t count, std::size_t columns, std::size_t stride, const py::object& owner) {
  if (count == 0) {
    if (columns == 0) return py::array_t<T>(0);
    return py::array_t<T>(std::vector<py::ssize_t>{0, py::ssize_t(columns)});
  }
  const auto* p = static_cast<const T*>(data);
  if (columns == 0)
    return py::array_t<T>({py::ssize_t(count)}, {py::ssize_t(stride)}, p, owner);
  return py::array_t<T>({py::ssize_t(count), py::ssize_t(columns)}, {py::ssize_t(stride), py::ssize_t(sizeof(T))}, p, owner);
}

py::list named_list(const std::vector<MaterialRef>& refs) {
  py::list l;
  for (const auto& r : refs) l.append(py::make_tuple(r.id, r.name));
  return l;
}

// The grid's arrays as numpy views (no copy) inside `owner`, and its tables as lists of (id, name).
py::dict grid_dict(const Grid& g, const py::object& owner) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double) && sizeof(Triangle) == 3 * sizeof(int) &&
                    sizeof(GroupedEdge) == 3 * sizeof(int),
                "the grid's arrays are viewed as packed rows");
  py::dict r;
  r["points"] = view<double>(g.nodes.data(), g.nodes.size(), 2, sizeof(Vec2), owner);
  r["triangles"] = view<int>(g.triangles.data(), g.triangles.size(), 3, sizeof(Triangle), owner);
  r["triangle_region"] = view<int>(g.triangle_region.data(), g.triangle_region.size(), 0, sizeof(int), owner);
  r["triangle_material"] = view<int>(g.triangle_material.data(), g.triangle_material.size(), 0, sizeof(int), owner);
  r["edges"] = view<int>(g.boundary_edges.data(), g.boundary_edges.size(), 2, sizeof(GroupedEdge), owner);
  r["edge_group"] = view<int>(g.boundary_edges.empty() ? nullptr : &g.boundary_edges[0].group, g.boundary_edges.size(), 0,
                              sizeof(GroupedEdge), owner);
  r["regions"] = named_list(g.regions);
  r["materials"] = named_list(g.materials);
  py::list groups;
  for (const auto& gr : g.groups) groups.append(py::make_tuple(gr.id, gr.name));
  r["groups"] = groups;
  return r;
}

// Runs `read` on `path` without the GIL; InputError as ValueError.
template <typename T, typename F>
std::unique_ptr<T> read_released(const std::string& path, F read) {
  auto value = std::make_unique<T>();
  std::string error;
  {
    py::gil_scoped_release release;
    try {
      *value = read(path);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty()) throw py::value_error(error);
  return value;
}

py::dict read_grid(const std::string& path) {
  Grid* g = read_released<Grid>(path, read_grid_file).release();
  const py::capsule owner(g, [](void* p) { delete static_cast<Grid*>(p); });
  return grid_dict(*g, owner);
}

py::dict read_solution(const std::string& path) {
  Solution* s = read_released<Solution>(path, read_solution_file).release();
  const py::capsule owner(s, [](void* p) { delete static_cast<Solution*>(p); });
  py::dict r;
  r["node_count"] = s->node_count;
  r["grid"] = s->grid;
  r["solver"] = s->solver;
  py::list steps;
  for (const SolutionStep& step : s->steps) {
    py::dict d;
    d["time"] = step.time;
    d["T"] = view<double>(step.T.data(), step.T.size(), 0, sizeof(double), owner);
    d["grad"] = view<double>(step.grad.data(), step.grad.size(), 2, sizeof(Vec2), owner);
    steps.append(d);
  }
  r["steps"] = steps;
  return r;
}

py::dict run_mesh(const std::string& input, const std::string& work, const std::vector<std::pair<std::string, std::string>>& names,
                  std::optional<int> boundary_resolution, std::optional<int> physics_resolution, bool convex_hull,
                  const std::string& placement, const std::string& quality, const std::string& size_expression,
                  const std::string& density, bool boundary_density, double max_nodes) {
  MeshRequest request;
  request.input = input;
  request.work = work;
  request.names = names;
  request.boundary_resolution = boundary_resolution;
  request.physics_resolution = physics_resolution;
  request.convex_hull = convex_hull;
  if (placement != "staggered" && placement != "paper")
    throw py::value_error("placement: '" + placement + "' is not one of staggered, paper");
  if (quality != "improve" && quality != "paper")
    throw py::value_error("quality: '" + quality + "' is not one of improve, paper");
  if (!size_expression.empty() && !density.empty())
    throw py::value_error("give either a size expression or a density, not both");
  request.placement = placement;
  request.quality = quality;
  request.size_expression = size_expression;
  request.density = density;
  request.boundary_density = boundary_density;
  request.max_nodes = max_nodes;

  auto outcome = std::make_unique<MeshOutcome>();
  std::string value_error, runtime_error;
  {
    py::gil_scoped_release release;
    try {
      *outcome = run_stages(request);
    } catch (const InputError& e) {
      value_error = renamed(e.what(), request);
    } catch (const UsageError& e) {
      value_error = renamed(e.what(), request);
    } catch (const std::exception& e) {
      runtime_error = renamed(e.what(), request);
      if (runtime_error.empty()) runtime_error = "offsetmesh: the stages failed";
    }
  }
  if (!value_error.empty()) throw py::value_error(value_error);
  if (!runtime_error.empty()) throw std::runtime_error(runtime_error);

  MeshOutcome* o = outcome.release();
  const py::capsule owner(o, [](void* p) { delete static_cast<MeshOutcome*>(p); });
  const Grid& g = o->post.grid;
  py::dict r = grid_dict(g, owner);
  const auto& q = o->post.quality;
  py::dict report;
  report["nodes"] = g.nodes.size();
  report["triangles"] = g.triangles.size();
  report["boundary_edges"] = g.boundary_edges.size();
  report["regions"] = o->region_count;
  report["min_angle_deg"] = q.min_angle_deg;
  report["mean_radius_ratio"] = q.mean_radius_ratio;
  report["min_radius_ratio"] = q.min_radius_ratio;
  report["mesh_area"] = q.area;
  report["domain_area"] = o->post.domain_area;
  report["h0"] = o->h0;
  report["bandwidth_before"] = g.bandwidth_before;
  report["bandwidth_after"] = g.bandwidth_after;
  py::list warnings;
  for (const auto& w : o->post.warnings) warnings.append(renamed(w, request));
  report["warnings"] = warnings;
  py::dict seconds, cpu;
  for (const MeshOutcome::StageTime& s : o->times) seconds[s.stage] = s.wall_s, cpu[s.stage] = s.cpu_s;
  report["seconds"] = seconds;
  report["cpu_seconds"] = cpu;
  r["report"] = report;
  return r;
}

// A density file from numpy arrays (size_field's result): nodes (n, 2), triangles (m, 3), h (n).
void write_density(const std::string& path, py::array_t<double, py::array::c_style | py::array::forcecast> nodes,
                   py::array_t<int, py::array::c_style | py::array::forcecast> triangles,
                   py::array_t<double, py::array::c_style | py::array::forcecast> h) {
  DensityField d;
  const auto n = nodes.unchecked<2>();
  const auto t = triangles.unchecked<2>();
  const auto hv = h.unchecked<1>();
  d.nodes.reserve(std::size_t(n.shape(0)));
  for (py::ssize_t i = 0; i < n.shape(0); ++i) d.nodes.emplace_back(n(i, 0), n(i, 1));
  d.triangles.reserve(std::size_t(t.shape(0)));
  for (py::ssize_t i = 0; i < t.shape(0); ++i) d.triangles.push_back({t(i, 0), t(i, 1), t(i, 2)});
  d.h.assign(hv.data(0), hv.data(0) + hv.shape(0));
  std::string error;
  {
    py::gil_scoped_release release;
    try {
      write_density_file(path, d);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty()) throw py::value_error(error);
}

// glibc's malloc, unless the process has its own settings for it (MALLOC_MMAP_THRESHOLD_,
// MALLOC_TRIM_THRESHOLD_, a glibc.malloc tunable): blocks up to 32 MB from the heap, and up to 64 MB
// of freed space kept there for the next call. These are the values glibc's own dynamic threshold
// reaches once a 32 MB block is freed; set from the start, the stages' big blocks (CGAL's faces and
// vertices, the deployment's and the grid's arrays) reuse freed pages instead of fresh mmap'd ones,
// as mesh2d's executable does (docs/decisions.md#python-malloc).
void tune_malloc() {
#if defined(__GLIBC__)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (std::getenv("MALLOC_MMAP_THRESHOLD_") || std::getenv("MALLOC_TRIM_THRESHOLD_") ||
      (tunables && std::strstr(tunables, "glibc.malloc.")))
    return;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "offsetmesh's stages in process (use the offsetmesh package, not this module)";
  tune_malloc();
  set_log_tool("offsetmesh");
  set_verbosity(Verbosity::quiet);  // warnings still reach stderr, and the report lists them
  m.def("run_mesh", &run_mesh, py::arg("input"), py::arg("work"), py::arg("names"), py::arg("boundary_resolution"),
        py::arg("physics_resolution"), py::arg("convex_hull"), py::arg("placement"), py::arg("quality"),
        py::arg("size_expression"), py::arg("density"), py::arg("boundary_density"), py::arg("max_nodes"));
  m.def("read_grid", &read_grid, py::arg("path"));
  m.def("read_solution", &read_solution, py::arg("path"));
  m.def("write_density", &write_density, py::arg("path"), py::arg("nodes"), py::arg("triangles"), py::arg("h"));
  m.def("set_verbose", [](bool verbose) { set_verbosity(verbose ? Verbosity::verbose : Verbosity::quiet); });
  m.attr("default_max_nodes") = mesh2d::default_max_nodes;
  m.attr("version") = OFFSETMESH_VERSION;
}
