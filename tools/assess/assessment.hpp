// The assess stage as its phases: read the grid, solution and system; estimate the size the
// physics asks for (the paper's gradient rule or Zienkiewicz-Zhu); limit it; compare it with the
// previous iteration's density for convergence; write density.json and the two pictures; report
// one JSON line.
#pragma once

#include <optional>
#include <string>

#include "formats/density_file.hpp"
#include "formats/grid_file.hpp"
#include "formats/solution_file.hpp"
#include "formats/system_file.hpp"
#include "tools/assess/convergence.hpp"
#include "tools/assess/gradient_size.hpp"

namespace offsetmesh::assess {

enum class Criterion {
  gradient,  // the paper's: hp = dT* / |grad T|
  zz,        // Zienkiewicz-Zhu error equidistribution
  hessian,   // the H1-optimal size from the recovered Hessian (hessian_size.hpp)
};

// The form of the density written: a scalar size (the paper's) or a metric tensor per node.
enum class MetricForm {
  isotropic,
  anisotropic,  // from the recovered Hessian; implies the hessian criterion
};

// "gradient", "zz" or "hessian"; throws UsageError otherwise.
Criterion parse_criterion(const std::string& name);
std::string criterion_name(Criterion criterion);

// Isolines per solution range in contours.png when no interval is given and the run has no
// physics resolution to take dT* from.
inline constexpr int default_isolines_per_range = 20;

struct AssessOptions {
  Criterion criterion = Criterion::gradient;
  std::optional<int> physics_resolution;  // overrides the system file's
  std::optional<double> min_size, max_size, gradation;  // defaults: size_gradation.hpp
  double tolerance = default_convergence_tolerance;
  ChangeNorm norm = ChangeNorm::l2;
  MetricForm metric = MetricForm::isotropic;
  std::optional<double> max_anisotropy;   // --metric anisotropic: default hessian_size.hpp
  // zz and hessian only, at most one; with neither, the next mesh keeps the current node count.
  std::optional<long> target_nodes;
  std::optional<double> target_error;
  std::optional<double> contour_interval;  // default: dT* (one isoline per target change per element)
};

struct AssessResult {
  DensityField density;                   // the next background mesh: the current grid with h
  bool converged = false;
  std::optional<double> size_change;      // none without a previous density
  ChangeNorm norm = ChangeNorm::l2;
  Criterion criterion = Criterion::gradient;
  MetricForm metric = MetricForm::isotropic;
  double max_anisotropy_reached = 1;      // anisotropic: largest longest / shortest spacing
  ValueChangeStatistics dT;               // per-element temperature change on the current grid
  double target_change = 0;               // dT*, 0 when the run has no physics resolution
  double contour_interval = 0;
  double error_estimate = 0;              // ZZ estimate relative to || grad T_h || (both criteria)
  std::optional<double> exact_error;      // relative energy error against system.exact
  std::size_t nodes = 0, triangles = 0;
  double h_min = 0, h_max = 0;
};

// The computation, no files: checks that the three inputs agree (node counts), uses the last time
// step of the solution. `where` names the inputs in messages. Throws InputError.
AssessResult assess_solution(const Grid& grid, const Solution& solution, const SystemFile& system,
                             const std::optional<DensityField>& previous, const AssessOptions& options,
                             const std::string& where = "assess");

// The stdout line: {"converged":..,"size_change":..,"norm":..,"dT_max":..,...}.
std::string result_json_line(const AssessResult& result);

struct AssessPaths {
  std::string grid, solution, system, output_dir;
  std::optional<std::string> previous;
  bool write_pictures = true;  // contours.png and density.png (--no-pictures: only density.json)
};

// Reads the inputs, runs assess_solution, writes output_dir/density.json, contours.png and
// density.png (creating output_dir; the pictures only with write_pictures, else an earlier run's
// are removed), logs per-phase timings with -v.
AssessResult run_assess(const AssessPaths& paths, const AssessOptions& options);

}  // namespace offsetmesh::assess
