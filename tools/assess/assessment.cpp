#include "tools/assess/assessment.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

#include "formats/name_check.hpp"
#include "libcommon/number_text.hpp"
#include "libcommon/error.hpp"
#include "libcommon/json_file.hpp"
#include "libcommon/log.hpp"
#include "libcommon/output_tasks.hpp"
#include "tools/assess/contour_plot.hpp"
#include "tools/assess/density_transfer.hpp"
#include "tools/assess/exact_error.hpp"
#include "tools/assess/grid_fields.hpp"
#include "tools/assess/hessian_size.hpp"
#include "tools/assess/size_gradation.hpp"
#include "tools/assess/zz_estimator.hpp"

namespace offsetmesh::assess {

Criterion parse_criterion(const std::string& name) {
  if (name == "gradient") return Criterion::gradient;
  if (name == "zz") return Criterion::zz;
  if (name == "hessian") return Criterion::hessian;
  throw UsageError("--criterion must be gradient, zz or hessian (got '" + name + "')");
}

std::string criterion_name(Criterion criterion) {
  switch (criterion) {
    case Criterion::gradient: return "gradient";
    case Criterion::zz: return "zz";
    case Criterion::hessian: return "hessian";
  }
  return "gradient";
}


AssessResult assess_solution(const Grid& grid, const Solution& solution, const SystemFile& system,
                             const std::optional<DensityField>& previous, const AssessOptions& options,
                             const std::string& where) {
  // 1. The inputs must describe the same grid.
  require(!grid.triangles.empty(), where + ": the grid has no triangles");
  require(!solution.steps.empty(), where + ": the solution has no time step");
  const SolutionStep& step = solution.steps.back();  // steady: the only one; transient: the last
  require(step.T.size() == grid.nodes.size(),
          where + ": the solution has " + std::to_string(step.T.size()) + " nodal temperatures but the grid has " +
              std::to_string(grid.nodes.size()) + " nodes; was it solved on this grid?");
  // The message is built only on failure (building it for each of 3M corners was 9% of a 1M run).
  for (const Triangle& t : grid.triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= grid.nodes.size())
        throw InputError(where + ": a grid triangle refers to node " + std::to_string(v) + ", which does not exist");

  AssessResult result;
  result.criterion = options.criterion;
  result.metric = options.metric;
  const bool anisotropic = options.metric == MetricForm::anisotropic;
  require(!anisotropic || options.criterion == Criterion::hessian,
          where + ": --metric anisotropic derives the metric from the recovered Hessian (--criterion hessian)");
  result.norm = options.norm;
  result.nodes = grid.nodes.size();
  result.triangles = grid.triangles.size();

  // 2. Gradients: the solution's recovered ones when it has them, else recovered here the same way.
  const auto areas = triangle_areas(grid);
  std::vector<Vec2> grad = step.grad;
  if (grad.size() != grid.nodes.size()) grad = recovered_gradients(grid, step.T);

  const int resolution = options.physics_resolution.value_or(system.physics_resolution);
  const auto [t_lo, t_hi] = std::minmax_element(step.T.begin(), step.T.end());
  const double range = *t_hi - *t_lo;
  if (resolution >= 1) result.target_change = target_value_change(step.T, resolution);
  const SizeLimits limits = resolve_size_limits(grid_extent(grid), options.min_size, options.max_size, options.gradation);

  // 3. The size the physics asks for.
  std::vector<double> h;
  std::vector<Metric> metric;  // --metric anisotropic
  const ZzEstimate estimate = zz_estimate(grid, step.T);
  result.error_estimate = estimate.gradient_norm > 0 ? estimate.total / estimate.gradient_norm : 0.0;
  if (options.criterion == Criterion::gradient) {
    require(resolution >= 1, where + ": the gradient criterion needs a physics resolution >= 1 (the system file has " +
                                 std::to_string(system.physics_resolution) +
                                 "); set physics_resolution in the problem or pass --physics-resolution");
    h = gradient_size(grad, result.target_change, limits);
  } else if (options.criterion == Criterion::hessian) {
    HessianTarget target;
    target.relative_error = options.target_error;
    target.nodes = options.target_nodes;
    if (!target.relative_error && !target.nodes) target.nodes = static_cast<long>(grid.nodes.size());
    require(!(target.relative_error && target.nodes), where + ": give only one of --target-nodes and --target-error");
    HessianSizing sizing;
    sizing.limits = limits;
    sizing.anisotropic = anisotropic;
    sizing.max_anisotropy = anisotropic ? options.max_anisotropy.value_or(default_max_anisotropy) : 1.0;
    require(sizing.max_anisotropy >= 1, where + ": --max-anisotropy must be >= 1");
    metric = hessian_metric(grid, recovered_hessians(grid, step.T), estimate, target, sizing, where);
    if (anisotropic) {
      limit_metric_gradation(grid, metric, limits.gradation);
      h.resize(metric.size());
      for (std::size_t i = 0; i < metric.size(); ++i) {
        h[i] = shortest_spacing(metric[i]);
        result.max_anisotropy_reached = std::max(result.max_anisotropy_reached, longest_spacing(metric[i]) / h[i]);
      }
    } else {
      for (const Metric& m : metric) h.push_back(1 / std::sqrt(m.m11));
      metric.clear();
    }
  } else {
    ZzTarget target;
    target.relative_error = options.target_error;
    target.nodes = options.target_nodes;
    if (!target.relative_error && !target.nodes) target.nodes = static_cast<long>(grid.nodes.size());
    require(!(target.relative_error && target.nodes), where + ": give only one of --target-nodes and --target-error");
    h = zz_size(grid, estimate, target, limits);
  }
  if (!anisotropic) limit_gradation(grid.nodes, grid.triangles, h, limits.gradation);  // the one grading of the density

  // 4. Convergence against the previous density, interpolated onto this grid. A metric compares
  // both of its spacings, the shortest and the longest, each as a scalar size; the change is the
  // larger of the two (an isotropic previous density has both equal to its h).
  std::optional<std::vector<double>> h_previous;
  if (previous) h_previous = transfer_density(*previous, grid.nodes);
  const auto node_areas = lumped_node_areas(grid, areas);
  auto decision = decide_convergence(h, h_previous, node_areas, options.norm, options.tolerance);
  if (anisotropic) {
    std::vector<double> h_long(metric.size());
    for (std::size_t i = 0; i < metric.size(); ++i) h_long[i] = longest_spacing(metric[i]);
    std::optional<std::vector<double>> long_previous;
    if (previous) {
      DensityField longest = *previous;
      for (std::size_t i = 0; i < longest.metric.size(); ++i) longest.h[i] = longest_spacing(longest.metric[i]);
      long_previous = transfer_density(longest, grid.nodes);
    }
    const auto long_decision = decide_convergence(h_long, long_previous, node_areas, options.norm, options.tolerance);
    decision.converged = decision.converged && long_decision.converged;
    if (decision.size_change && long_decision.size_change)
      decision.size_change = std::max(*decision.size_change, *long_decision.size_change);
  }
  result.converged = decision.converged;
  if (options.criterion != Criterion::gradient && options.target_error)
    result.converged = result.converged && error_target_met(result.error_estimate, *options.target_error);
  result.size_change = decision.size_change;

  // 5. Figures of the current mesh.
  result.dT = value_change_statistics(element_value_change(grid, step.T));
  if (system.exact && !system.exact->empty()) {
    const ExactError e = exact_energy_error(grid, step.T, *system.exact, step.time, where + ": system exact");
    result.exact_error = e.exact_energy > 0 ? e.energy / e.exact_energy : e.energy;
  }
  result.contour_interval = options.contour_interval.value_or(
      result.target_change > 0 ? result.target_change : range > 0 ? range / default_isolines_per_range : 1.0);
  require(result.contour_interval > 0, where + ": the contour interval must be > 0");
  const auto [h_lo, h_hi] = std::minmax_element(h.begin(), h.end());
  result.h_min = *h_lo;
  result.h_max = *h_hi;

  result.density.nodes = grid.nodes;
  result.density.triangles = grid.triangles;
  result.density.h = std::move(h);
  result.density.metric = std::move(metric);
  return result;
}

std::string result_json_line(const AssessResult& result) {
  Json line = {
      {"converged", result.converged},
      {"size_change", result.size_change ? Json(*result.size_change) : Json(nullptr)},
      {"norm", change_norm_name(result.norm)},
      {"dT_max", result.dT.max},
      {"dT_mean", result.dT.mean},
      {"dT_p95", result.dT.p95},
      {"dT_cv", result.dT.cv},
      {"dT_target", result.target_change},
      {"nodes", result.nodes},
      {"triangles", result.triangles},
      {"h_min", result.h_min},
      {"h_max", result.h_max},
      {"criterion", criterion_name(result.criterion)},
      {"error_estimate", result.error_estimate},
  };
  if (result.exact_error) line["exact_error"] = *result.exact_error;
  if (result.metric == MetricForm::anisotropic) {
    line["metric"] = "anisotropic";
    line["anisotropy_max"] = result.max_anisotropy_reached;
  }
  return line.dump();
}

AssessResult run_assess(const AssessPaths& paths, const AssessOptions& options) {
  Grid grid;
  Solution solution;
  SystemFile system;
  std::optional<DensityField> previous;
  {
    PhaseTimer timer("read");
    grid = read_grid_file(paths.grid);
    solution = read_solution_file(paths.solution);
    system = read_system_file(paths.system);
    if (paths.previous) previous = read_density_file(*paths.previous);
    // The system's materials and groups are the grid's (the solution was solved with them).
    std::vector<NamedId> system_materials;
    for (const MaterialProps& m : system.materials) system_materials.push_back({m.id, m.name});
    const std::string remedy = "the grid and the system file come from different data_input runs; pass the "
                               "system.json written with the grid's geometry, or remake the grid and the solution";
    check_names_agree("material", paths.grid, named_ids(grid.materials), paths.system, system_materials, remedy);
    check_names_agree("boundary group", paths.grid, named_ids(grid.groups), paths.system, named_ids(system.groups), remedy);
  }
  AssessResult result;
  {
    PhaseTimer timer("estimate");
    result = assess_solution(grid, solution, system, previous, options, paths.solution);
  }
  {
    // The outputs are independent: density.json and the two pictures are written on up to three
    // threads at once (the second core draws while the first writes) and published together
    // (libcommon/output_tasks.hpp). Pictures not asked for must not survive from an earlier run.
    PhaseTimer timer("write");
    std::filesystem::create_directories(paths.output_dir);
    const std::filesystem::path dir(paths.output_dir);
    const std::string contours = (dir / "contours.png").string(), density_png = (dir / "density.png").string(),
                      density = (dir / "density.json").string();
    const std::vector<double>& T = solution.steps.back().T;
    std::vector<OutputTask> tasks;
    if (paths.write_pictures) {
      tasks.push_back({"draw contours.png", {contours}, [&] {
                         draw_contours_png(contours, grid, T, result.contour_interval,
                                           "temperature, isolines every " + number_text(result.contour_interval, 3));
                       }});
      tasks.push_back({"draw density.png", {density_png}, [&] {
                         draw_density_png(density_png, grid, result.density.h,
                                          "log10 of the target edge length (" + criterion_name(options.criterion) +
                                              "), h from " + number_text(result.h_min, 3) + " to " + number_text(result.h_max, 3));
                       }});
    } else {
      for (const std::string& stale : {contours, density_png}) {
        std::error_code ec;
        std::filesystem::remove(stale, ec);
        if (ec) throw InputError(stale + ": cannot remove an earlier run's picture: " + ec.message());
      }
    }
    tasks.push_back({"write density.json", {density}, [&] { write_density_file(density, result.density); }});
    run_output_tasks(tasks, output_threads(3));
  }
  log_verbose("nodes " + std::to_string(result.nodes) + ", dT mean " + number_text(result.dT.mean, 3) + ", p95 " +
              number_text(result.dT.p95, 3) + ", h " + number_text(result.h_min, 3) + " .. " + number_text(result.h_max, 3));
  return result;
}

}  // namespace offsetmesh::assess
