// fem2d benchmark: assemble + factor + solve a steady two-material problem (Dirichlet, Robin,
// Neumann, area sources) on a structured unit-square grid of (N+1)^2 nodes, one size per process
// so that the peak memory (getrusage) belongs to that size. Prints one JSON line.
//   fem2d_bench --cells N [--solver direct|amg] [--write DIR] [--ordering auto|amd|metis]
//               [--amg-tolerance T] [--amg-aggressive-levels L] [--amg-strong-threshold S]
//               [--amg-coarsen-type C] [--amg-interp-type I] [--amg-pmax P] [--amg-relax-type R]
//               [--threads K (assembly threads; 1 = serial)] [--compare-direct 1]
//               [--grid grid.json --system system.json (a pipeline's problem instead of the square)]
//               [--amg-relax-down R --amg-relax-up R --amg-relax-order O --amg-sweeps S
//                --amg-agg-interp-type I --amg-agg-pmax P --amg-num-paths N --amg-trunc-factor F
//                --amg-keep-transpose 0|1 --amg-rap2 0|1 --amg-cycle-type C --amg-cheby-order D
//                --amg-max-coarse-size M --amg-print-level L]  (SolverSettings in linear_solver.hpp)
// Prints wall and CPU seconds per phase (model, assemble, factor, solve), the peak RSS, the
// relative residual, the PCG iterations, with --compare-direct the max relative difference to the
// CHOLMOD solution, and a hash of the assembled matrix (equal across --threads: bitwise equal).
// --write also writes DIR/mesh.mesh (medit) and DIR/system.json for the FreeFem++ comparison in
// bench/fem2d_vs_freefem.sh. Not a Google Benchmark: one cold run is what a pipeline stage costs.
#include <sys/resource.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "formats/grid_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/log.hpp"
#include "tools/fem2d/boundary_conditions.hpp"
#include "tools/fem2d/heat_model.hpp"
#include "tools/fem2d/linear_solver.hpp"
#include "tools/fem2d/sources.hpp"

using namespace offsetmesh;
using namespace offsetmesh::fem2d;

namespace {

Grid square(int n) {
  Grid g;
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) g.nodes.push_back({double(i) / n, double(j) / n});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int m = (i + 0.5) / n < 0.5 ? 1 : 2;
      g.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      g.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      g.triangle_material.push_back(m);
      g.triangle_material.push_back(m);
    }
  g.triangle_region = g.triangle_material;
  g.materials = g.regions = {{1, "a"}, {2, "b"}};
  g.groups = {{1, "bottom"}, {2, "right"}, {3, "top"}, {4, "left"}};
  for (int k = 0; k < n; ++k) {
    g.boundary_edges.push_back({id(k, 0), id(k + 1, 0), 1});
    g.boundary_edges.push_back({id(n, k), id(n, k + 1), 2});
    g.boundary_edges.push_back({id(k, n), id(k + 1, n), 3});
    g.boundary_edges.push_back({id(0, k), id(0, k + 1), 4});
  }
  return g;
}

ScalarExpr num(double v) {
  ScalarExpr e;
  e.constant = v;
  e.expr = std::to_string(v);
  return e;
}

SystemFile problem() {
  SystemFile s;
  MaterialProps a, b;
  a.id = 1; a.name = "a"; a.k[0] = a.k[3] = 1; a.k[1] = a.k[2] = 0;
  b.id = 2; b.name = "b"; b.k[0] = b.k[3] = 10; b.k[1] = b.k[2] = 0; b.omega = 0.5; b.Ta = 37;
  s.materials = {a, b};
  s.groups = {{1, "bottom"}, {2, "right"}, {3, "top"}, {4, "left"}};
  BoundaryCondition left, right, top, bottom;
  left.group = 4; left.type = BcType::dirichlet; left.value = num(20);
  right.group = 2; right.type = BcType::robin; right.h = num(5); right.Tamb = num(25);
  top.group = 3; top.type = BcType::neumann; top.value = num(0.5);
  bottom.group = 1; bottom.type = BcType::neumann; bottom.value = num(0);
  s.boundary_conditions = {bottom, right, top, left};
  Source sa, sb;
  sa.material = "a"; sa.strength = num(100);
  sb.material = "b"; sb.strength = num(-10);
  s.sources = {sa, sb};
  s.physics_resolution = 1;
  return s;
}

void write_medit(const std::string& path, const Grid& g) {
  std::ofstream out(path);
  out.precision(17);
  out << "MeshVersionFormatted 2\nDimension 2\nVertices\n" << g.nodes.size() << "\n";
  for (const Vec2& p : g.nodes) out << p.x << " " << p.y << " 0\n";
  out << "Triangles\n" << g.triangles.size() << "\n";
  for (std::size_t e = 0; e < g.triangles.size(); ++e)
    out << g.triangles[e][0] + 1 << " " << g.triangles[e][1] + 1 << " " << g.triangles[e][2] + 1 << " " << g.triangle_material[e] << "\n";
  out << "Edges\n" << g.boundary_edges.size() << "\n";
  for (const GroupedEdge& e : g.boundary_edges) out << e.a + 1 << " " << e.b + 1 << " " << e.group << "\n";
  out << "End\n";
}

// Process CPU seconds (all threads): the machine is shared, so phases are compared on CPU time.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  int cells = 99;
  std::string solver = "direct", write_dir, ordering = "auto", grid_path, system_path;
  double amg_tolerance = SolverSettings{}.amg_relative_tolerance;
  int amg_aggressive = SolverSettings{}.amg_aggressive_levels;
  SolverSettings amg;  // the BoomerAMG knobs given on the command line
  bool compare_direct = false;
  set_verbosity(Verbosity::verbose);  // phase timings on stderr
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--cells")) cells = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--solver")) solver = argv[i + 1];
    else if (!std::strcmp(argv[i], "--write")) write_dir = argv[i + 1];
    else if (!std::strcmp(argv[i], "--grid")) grid_path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--system")) system_path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--ordering")) ordering = argv[i + 1];
    else if (!std::strcmp(argv[i], "--amg-tolerance")) amg_tolerance = std::stod(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-aggressive-levels")) amg_aggressive = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-strong-threshold")) amg.amg_strong_threshold = std::stod(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-coarsen-type")) amg.amg_coarsen_type = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-interp-type")) amg.amg_interp_type = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-pmax")) amg.amg_max_interp_elements = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) set_assembly_thread_limit(std::stoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--compare-direct")) compare_direct = std::stoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--amg-relax-type")) amg.amg_relax_type = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-relax-down")) amg.amg_relax_down = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-relax-up")) amg.amg_relax_up = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-relax-order")) amg.amg_relax_order = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-sweeps")) amg.amg_num_sweeps = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-agg-interp-type")) amg.amg_agg_interp_type = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-agg-pmax")) amg.amg_agg_max_interp_elements = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-num-paths")) amg.amg_num_paths = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-trunc-factor")) amg.amg_trunc_factor = std::stod(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-keep-transpose")) amg.amg_keep_transpose = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-rap2")) amg.amg_rap2 = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-cycle-type")) amg.amg_cycle_type = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-cheby-order")) amg.amg_cheby_order = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-print-level")) amg.amg_print_level = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--amg-max-coarse-size")) amg.amg_max_coarse_size = std::stoi(argv[i + 1]);
  }
  const Grid grid = grid_path.empty() ? square(cells) : read_grid_file(grid_path);
  const SystemFile system = system_path.empty() ? problem() : read_system_file(system_path);
  if (!write_dir.empty()) {
    write_medit(write_dir + "/mesh.mesh", grid);
    write_system_file(write_dir + "/system.json", system);
  }
  double c = cpu_now();
  const HeatModel model = build_heat_model(grid, system, ModelOptions{});
  const double model_cpu_s = cpu_now() - c;

  c = cpu_now();
  auto t = std::chrono::steady_clock::now();
  const SparsityPattern pattern = build_sparsity_pattern(grid);
  const double pattern_s = since(t), pattern_cpu_s = cpu_now() - c;
  const SparseMatrix A = with_robin(model, assemble_interior_operator(model, pattern), 0);
  const Vector F = assemble_source_load(model, 0) + assemble_boundary_load(model, 0) + assemble_perfusion_load(model);
  const double operator_s = since(t) - pattern_s;
  const DirichletNodes d = find_dirichlet_nodes(model);
  Vector T = Vector::Zero(F.size());
  apply_dirichlet_values(model, d, 0, T);
  const Vector b = reduced_rhs(A, F, T, d);
  const double assemble_s = since(t), assemble_cpu_s = cpu_now() - c;

  SolverSettings settings = amg;
  settings.kind = parse_solver_kind(solver);
  settings.direct_ordering = ordering;
  settings.amg_relative_tolerance = amg_tolerance;
  settings.amg_aggressive_levels = amg_aggressive;
  auto linear = make_linear_solver(settings, b.size());
  t = std::chrono::steady_clock::now();
  c = cpu_now();
  linear->factor_free(A, d);  // as fem2d does: amg fills hypre's matrix from A directly
  const double factor_s = since(t), factor_cpu_s = cpu_now() - c;
  t = std::chrono::steady_clock::now();
  c = cpu_now();
  const Vector x = linear->solve(b);
  const double solve_s = since(t), solve_cpu_s = cpu_now() - c;
  scatter_free(x, d, T);
  // CPU and peak memory of the run itself, before the checks below build A_ff (and CHOLMOD).
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const SparseMatrix A_ff = eliminate_dirichlet(A, d);
  const double residual = (A_ff * x - b).norm() / b.norm();
  // FNV-1a of the reduced matrix's value bits: equal across --threads means a bitwise-equal assembly.
  std::uint64_t matrix_hash = 1469598103934665603ull;
  for (Eigen::Index k = 0; k < A_ff.nonZeros(); ++k) {
    std::uint64_t bits;
    std::memcpy(&bits, A_ff.valuePtr() + k, sizeof bits);
    matrix_hash = (matrix_hash ^ bits) * 1099511628211ull;
  }
  // --compare-direct 1: the CHOLMOD solution of the same system, max |x - x_direct| / max |x_direct|.
  double difference_to_direct = -1;
  if (compare_direct) {
    SolverSettings direct = settings;
    direct.kind = SolverKind::direct;
    auto cholmod = make_linear_solver(direct, A_ff.rows());
    cholmod->factor(A_ff);
    const Vector xd = cholmod->solve(b);
    difference_to_direct = (x - xd).lpNorm<Eigen::Infinity>() / xd.lpNorm<Eigen::Infinity>();
  }

  std::printf("{\"nodes\": %zu, \"solver\": \"%s\", \"assemble_s\": %.3f, \"factor_s\": %.3f, \"solve_s\": %.3f, "
              "\"total_s\": %.3f, \"cpu_s\": %.3f, \"model_cpu_s\": %.3f, \"assemble_cpu_s\": %.3f, \"factor_cpu_s\": %.3f, "
              "\"solve_cpu_s\": %.3f, \"pattern_s\": %.3f, \"pattern_cpu_s\": %.3f, \"operator_and_load_s\": %.3f, \"peak_rss_mb\": %.1f, "
              "\"relative_residual\": %.2e, \"iterations\": %d, \"difference_to_direct\": %.2e, \"matrix_hash\": \"%016llx\", \"assembly_threads\": %d, \"T_max\": %.10g}\n",
              grid.nodes.size(), linear->name().c_str(), assemble_s, factor_s, solve_s, assemble_s + factor_s + solve_s,
              usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec),
              model_cpu_s, assemble_cpu_s, factor_cpu_s, solve_cpu_s, pattern_s, pattern_cpu_s, operator_s, usage.ru_maxrss / 1024.0,
              residual, linear->last_iterations, difference_to_direct, static_cast<unsigned long long>(matrix_hash),
              assembly_threads(grid.triangles.size()), T.maxCoeff());
  return 0;
}
