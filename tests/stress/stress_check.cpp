#include "tests/stress/stress_check.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "formats/geometry_file.hpp"
#include "formats/grid_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/mesh_conformity.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::stress {

namespace fs = std::filesystem;

namespace {

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string tail_of(const std::string& path, std::size_t max_chars = 600) {
  std::string text;
  try {
    text = read_file_text(path);
  } catch (...) {
    return "(no log)";
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text.size() > max_chars ? "..." + text.substr(text.size() - max_chars) : text;
}

// Triangle centroids inside any of the polygons (holes), with a bounding-box prefilter.
std::size_t centroids_in(const std::vector<Vec2>& nodes, const std::vector<Triangle>& tris,
                         const std::vector<const StressPolygon*>& holes) {
  std::vector<BoundingBox> boxes;
  for (const auto* h : holes) boxes.push_back(bounding_box(h->points));
  std::size_t n = 0;
  for (const Triangle& t : tris) {
    const Vec2 c = (nodes[t[0]] + nodes[t[1]] + nodes[t[2]]) * (1.0 / 3);
    for (std::size_t k = 0; k < holes.size(); ++k) {
      const BoundingBox& b = boxes[k];
      if (c.x < b.min.x || c.x > b.max.x || c.y < b.min.y || c.y > b.max.y) continue;
      if (point_in_polygon(c, holes[k]->points)) {
        ++n;
        break;
      }
    }
  }
  return n;
}

}  // namespace

std::string check_grid(const StressDomain& domain, const std::string& geometry_path, const std::string& grid_path,
                       CaseResult* counts) {
  const GeometryFile geometry = read_geometry_file(geometry_path);
  const Grid grid = read_grid_file(grid_path);
  std::ostringstream problems;
  const test::ConformityReport r = test::check_conformity(grid.nodes, grid.triangles, test::segments_of(geometry));
  if (counts) {
    counts->nodes = grid.nodes.size();
    counts->triangles = grid.triangles.size();
    counts->regions = grid.regions.size();
    counts->min_angle_deg = r.min_angle_deg;
  }
  if (!r.ok()) problems << "conformity: " << test::summary(r) << "\n";
  const double area = domain.domain_area();
  if (std::abs(r.mesh_area - area) > k_area_rel_tol * area)
    problems << "area: mesh " << r.mesh_area << " vs domain " << area << " (relative " << (r.mesh_area - area) / area << ")\n";
  // Region areas, by region name.
  std::vector<double> region_area(grid.regions.size() + 1, 0.0);
  std::map<int, std::size_t> index_of_id;
  for (std::size_t k = 0; k < grid.regions.size(); ++k) index_of_id[grid.regions[k].id] = k;
  for (std::size_t t = 0; t < grid.triangles.size() && t < grid.triangle_region.size(); ++t) {
    const auto it = index_of_id.find(grid.triangle_region[t]);
    const Triangle& tri = grid.triangles[t];
    const double a = 0.5 * orient2d(grid.nodes[tri[0]], grid.nodes[tri[1]], grid.nodes[tri[2]]);
    region_area[it == index_of_id.end() ? grid.regions.size() : it->second] += a;
  }
  if (region_area.back() != 0) problems << "regions: triangles with an unknown region id\n";
  auto expect_region = [&](const std::string& name, double expected) {
    for (std::size_t k = 0; k < grid.regions.size(); ++k)
      if (grid.regions[k].name == name) {
        if (std::abs(region_area[k] - expected) > k_area_rel_tol * area)
          problems << "region '" << name << "': area " << region_area[k] << " vs " << expected << "\n";
        return;
      }
    problems << "region '" << name << "' missing from the grid\n";
  };
  expect_region("matrix", domain.matrix_area());
  for (std::size_t j = 0; j < domain.inclusions.size(); ++j) expect_region(domain.inclusions[j].name, domain.inclusion_area(j));
  if (grid.regions.size() != 1 + domain.inclusions.size())
    problems << "grid has " << grid.regions.size() << " regions, domain " << 1 + domain.inclusions.size() << "\n";
  std::vector<const StressPolygon*> holes;
  for (const auto& h : domain.holes) holes.push_back(&h);
  for (const auto& h : domain.inclusion_holes) holes.push_back(&h);
  if (const std::size_t in_holes = centroids_in(grid.nodes, grid.triangles, holes))
    problems << in_holes << " triangles inside holes\n";
  return problems.str();
}

StageRun run_stages(const std::string& problem, const std::string& work, const std::string& bin_dir,
                    const std::string& mesh2d_options) {
  StageRun run;
  auto stage = [&](const std::string& name, const std::string& args, const std::string& log_name) {
    const std::string log = work + "/" + log_name + ".log";
    const int rc = test::run_command(quoted(bin_dir + "/" + name) + " " + args + " -q", log);
    if (rc != 0) {
      run.failed_stage = name;
      run.exit_status = rc;
      run.message = tail_of(log);
    }
    return rc == 0;
  };
  if (!stage("data_input", quoted(problem) + " -o " + quoted(work), "data_input")) return run;
  if (!stage("pre_process", quoted(work + "/geometry.json") + " -o " + quoted(work + "/regions") + " --system " +
                                quoted(work + "/system.json"),
             "pre_process"))
    return run;
  try {
    const Json index = read_json_file(work + "/regions/index.json");
    for (const Json& region : index.at("regions")) {
      const std::string id = std::to_string(region.at("id").get<int>());
      const std::string b = work + "/regions/" + region.at("boundary").get<std::string>();
      const std::string m = work + "/regions/" + region.at("mesh").get<std::string>();
      if (!stage("mesh2d", quoted(b) + " -o " + quoted(m) + (mesh2d_options.empty() ? "" : " " + mesh2d_options),
                 "mesh2d-" + id)) {
        run.message = "region " + id + ": " + run.message;
        return run;
      }
    }
  } catch (const std::exception& e) {
    run.failed_stage = "pre_process";
    run.exit_status = 255;
    run.message = std::string("index.json: ") + e.what();
    return run;
  }
  if (!stage("post_process", quoted(work + "/regions/index.json") + " -o " + quoted(work) + " --no-picture --system " +
                                 quoted(work + "/system.json"),
             "post_process"))
    return run;
  run.ok = true;
  return run;
}

CaseResult run_case(const StressDomain& domain, const std::string& work, const std::string& bin_dir) {
  const auto start = std::chrono::steady_clock::now();
  CaseResult result;
  result.seed = domain.seed;
  fs::remove_all(work);
  fs::create_directories(work);
  write_file_atomic(work + "/problem.json", domain.problem_json());
  const StageRun run = run_stages(work + "/problem.json", work, bin_dir);
  if (!run.ok) {
    result.failed_stage = run.failed_stage;
    result.message = "exit " + std::to_string(run.exit_status) + ": " + run.message;
  } else {
    try {
      result.message = check_grid(domain, work + "/geometry.json", work + "/grid.json", &result);
    } catch (const std::exception& e) {
      result.message = std::string("reading the outputs: ") + e.what();
    }
    if (!result.message.empty()) result.failed_stage = "check";
    result.ok = result.message.empty();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace offsetmesh::stress
