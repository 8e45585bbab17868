// assess: the contour display and mesh assessment stage (Sullivan & Zhang 1997, Module 6).
//
// Purpose: decide from a solution where the mesh is too coarse or too fine, write the target edge
//   length for the next mesh (the current grid becomes the next background mesh), say whether the
//   adaptive loop has converged, and draw the temperature contours.
//   Criteria: `gradient` (default, the paper's: dT* = (max T - min T) / R per element,
//   hp = dT* / |grad T|), `zz` (Zienkiewicz-Zhu error equidistribution for a target node count
//   or error) or `hessian` (the H1-optimal size h^2 = 1 / (c tr|H|) from the Hessian recovered by
//   quadratic least squares, c from the target node count or error). --metric anisotropic writes a
//   metric tensor per node instead, M = c (l1 / l2)^(1/4) |H| (the H1-optimal metric; l1 >= l2 the
//   eigenvalues of |H|), its ratio of spacings at most --max-anisotropy (default 100). Sizes
//   (spacings) are clamped to [--min-size, --max-size] (defaults extent/1000, extent/4) and
//   gradation-limited (--gradation, default 0.2: h_j <= h_i + 0.2 |x_i - x_j|, the one grading of
//   the density: mesh2d uses it as given, libcommon/size_field.hpp; for a metric, each spacing of
//   M_i grows by 0.2 |x_i - x_j| towards x_j and M_j is intersected with it).
//   Converged when the new size differs from --previous (interpolated onto this grid) by less than
//   --tolerance (default 0.1) in --norm (default l2, area-weighted, relative; linf; nodes:
//   weighted by the node count, for zz at a singularity); with --target-error E, also only once
//   the estimated error is within 15% of E. A metric compares both spacings (shortest and longest)
//   and takes the larger change.
// Reads: W/grid.json (Grid), W/solution.json (Solution, the last time step), W/system.json
//   (SystemFile: physics_resolution, exact), optionally PREV/density.json (DensityField).
// Writes: W/density.json (DensityField: h at the current grid's nodes, or with --metric anisotropic
//   the tensor form: a metric [m11, m12, m22] per node), W/contours.png (mesh,
//   materials shaded, isolines every --contour-interval, default dT*), W/density.png (h filled);
//   --no-pictures: density.json only (a loop's intermediate iterations need nothing else);
//   one JSON line on stdout: {"converged", "size_change", "norm", "dT_max", "dT_mean", "dT_p95",
//   "dT_cv", "dT_target", "nodes", "triangles", "h_min", "h_max", "criterion", "error_estimate",
//   ["exact_error"], ["metric", "anisotropy_max"] (anisotropic only)}, where dT is the
//   per-element temperature change (max - min nodal T).
// Exit status: 0 it ran (converged or not: the verdict is "converged" in the JSON line and the
//   loop's driver reads it there, so a `set -e` script can run one iteration by hand), 1 bad
//   input or failed computation, 2 usage.
// Sample runs:
//   assess W/grid.json W/solution.json W/system.json -o W
//   assess W2/grid.json W2/solution.json W2/system.json -o W2 --previous W/density.json
//   assess W/grid.json W/solution.json W/system.json -o W --criterion zz --target-nodes 20000
//   assess W/grid.json W/solution.json W/system.json -o W --metric anisotropic --target-error 0.05
#include <iostream>
#include <optional>
#include <string>

#include "libcommon/cli.hpp"
#include "libcommon/error.hpp"
#include "tools/assess/assessment.hpp"

int main(int argc, char** argv) {
  using namespace offsetmesh;
  assess::AssessPaths paths;
  assess::AssessOptions options;
  std::string previous, criterion = "gradient", norm = "l2", metric = "isotropic";
  int physics_resolution = 0;
  double min_size = 0, max_size = 0, gradation = 0, target_error = 0, contour_interval = 0, max_anisotropy = 0;
  long target_nodes = 0;
  CLI::Option *previous_opt = nullptr, *resolution_opt = nullptr, *min_opt = nullptr, *max_opt = nullptr,
              *gradation_opt = nullptr, *nodes_opt = nullptr, *error_opt = nullptr, *interval_opt = nullptr,
              *criterion_opt = nullptr, *anisotropy_opt = nullptr;

  const int status = run_tool(
      argc, argv, "assess", "Mesh assessment: the physics size field for the next mesh, convergence, contours",
      offsetmesh::OutputKind::folder,
      [&](CLI::App& app) {
        app.footer("Exit status: 0 ran (converged or not: see \"converged\" in the JSON line; the first "
                   "iteration, without --previous, is never converged), 1 bad input, 2 usage. stdout: one JSON line "
                   "(converged, size_change, dT_mean, dT_p95, ...).");
        app.add_option("grid", paths.grid, "grid file (W/grid.json)")->required();
        app.add_option("solution", paths.solution, "solution file (W/solution.json)")->required();
        app.add_option("system", paths.system, "system file (W/system.json)")->required();
        previous_opt = app.add_option("--previous", previous, "the previous iteration's density.json");
        criterion_opt = app.add_option("--criterion", criterion, "gradient (the paper's), zz or hessian (the H1-optimal size from the recovered Hessian)")
                            ->check(CLI::IsMember({"gradient", "zz", "hessian"}));
        app.add_option("--metric", metric, "isotropic (a size per node) or anisotropic (a metric tensor per node from the "
                                           "recovered Hessian; implies --criterion hessian)")
            ->check(CLI::IsMember({"isotropic", "anisotropic"}));
        resolution_opt = app.add_option("--physics-resolution", physics_resolution,
                                        "elements along the solution range (overrides the system file)")
                             ->check(CLI::PositiveNumber);
        min_opt = app.add_option("--min-size", min_size, "smallest target edge length (default extent/1000)")
                      ->check(CLI::PositiveNumber)
                      ->group("Size field");
        max_opt = app.add_option("--max-size", max_size, "largest target edge length (default extent/4)")
                      ->check(CLI::PositiveNumber)
                      ->group("Size field");
        gradation_opt = app.add_option("--gradation", gradation, "gradation slope s: h_j <= h_i + s |x_i - x_j| on the grid's edges (default 0.2; 0: off)")
                            ->check(CLI::NonNegativeNumber)
                            ->group("Size field");
        app.add_option("--tolerance", options.tolerance, "relative size change below which the loop has converged")
            ->check(CLI::PositiveNumber);
        app.add_option("--norm", norm, "norm of the relative size change: l2 (area-weighted), linf, or nodes "
                                       "(weighted by the node count; notices refinement at a singular corner)")
            ->check(CLI::IsMember({"l2", "linf", "nodes"}))
            ->group("Convergence");
        nodes_opt = app.add_option("--target-nodes", target_nodes, "zz, hessian: node count of the next mesh")
                        ->check(CLI::PositiveNumber)
                        ->group("Targets (--criterion zz or hessian)");
        error_opt = app.add_option("--target-error", target_error, "zz, hessian: relative energy error of the next mesh")
                        ->check(CLI::PositiveNumber)
                        ->group("Targets (--criterion zz or hessian)");
        anisotropy_opt = app.add_option("--max-anisotropy", max_anisotropy,
                                        "--metric anisotropic: largest ratio of a metric's longest to shortest spacing (default 100)")
                             ->check(CLI::Range(1.0, 1e6))
                             ->group("Size field");
        nodes_opt->excludes(error_opt);
        app.add_flag("!--no-pictures", paths.write_pictures,
                     "write density.json only: no contours.png, no density.png (an earlier run's are removed)");
        interval_opt = app.add_option("--contour-interval", contour_interval,
                                      "temperature step between isolines (default dT*)")
                           ->check(CLI::PositiveNumber)
                           ->group("Pictures");
      },
      [&](const CommonOptions& common) {
        paths.output_dir = common.output;
        if (previous_opt->count()) paths.previous = previous;
        options.metric = metric == "anisotropic" ? assess::MetricForm::anisotropic : assess::MetricForm::isotropic;
        if (options.metric == assess::MetricForm::anisotropic && !criterion_opt->count()) criterion = "hessian";
        if (anisotropy_opt->count()) {
          if (options.metric != assess::MetricForm::anisotropic)
            throw UsageError("--max-anisotropy needs --metric anisotropic");
          options.max_anisotropy = max_anisotropy;
        }
        options.criterion = assess::parse_criterion(criterion);
        if (options.metric == assess::MetricForm::anisotropic && options.criterion != assess::Criterion::hessian)
          throw UsageError("--metric anisotropic derives the metric from the recovered Hessian: use it with --criterion "
                           "hessian (or no --criterion), not " + criterion);
        options.norm = assess::parse_change_norm(norm);
        if (resolution_opt->count()) options.physics_resolution = physics_resolution;
        if (min_opt->count()) options.min_size = min_size;
        if (max_opt->count()) options.max_size = max_size;
        if (gradation_opt->count()) options.gradation = gradation;
        if (nodes_opt->count()) options.target_nodes = target_nodes;
        if (error_opt->count()) options.target_error = target_error;
        if (interval_opt->count()) options.contour_interval = contour_interval;
        const assess::AssessResult result = assess::run_assess(paths, options);
        std::cout << assess::result_json_line(result) << std::endl;
      });
  return status;
}
