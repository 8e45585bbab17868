// mesh2d at 10k, 100k and 1M triangles: the unit square with a square hole [0.4, 0.6]^2 at uniform
// size, meshed in memory (size field + node deployment + CDT; no file I/O). Counters:
//   triangles, tri_per_s (whole mesh_region, per CPU second: the machine may be shared),
//   size_cpu_s / deploy_cpu_s / cdt_cpu_s (CPU seconds per phase, last iteration), cdt_tri_per_s
//   (triangulation phase alone), peak_rss_MB and B_per_tri (getrusage ru_maxrss: the process's peak so far, so run
//   the sizes in increasing order, as registered), mean_rr / min_angle (quality).
// Run:  build/bin/mesh2d_bench --benchmark_counters_tabular=true
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <list>
#include <map>

#include "tests/tools/mesh2d/test_regions.hpp"
#include "tools/mesh2d/mesh2d_run.hpp"

namespace {

using namespace offsetmesh;
using namespace offsetmesh::mesh2d;

double peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux: kilobytes
}

// Uniform h giving about `triangles` equilateral triangles on the square with a hole (area 0.96).
double size_for(double triangles) { return std::sqrt(0.96 / (std::sqrt(3.0) / 4 * triangles)); }

void mesh_square_with_hole(benchmark::State& state, Placement placement, bool quality_pass = true, int sweeps = default_quality_sweeps) {
  const double h = size_for(static_cast<double>(state.range(0)));
  const BoundaryFile boundary = test::square_with_hole_region(h);
  Mesh2dOptions options;
  options.deployment.placement = placement;
  options.quality.improve = quality_pass;
  options.quality.global_sweeps = sweeps;
  options.compute_quality = false;  // as mesh2d runs without -v; quality computed once below
  Mesh2dResult last;
  for (auto _ : state) {
    Mesh2dResult r = mesh_region(boundary, options);
    benchmark::DoNotOptimize(r.mesh.triangles.data());
    last = std::move(r);
  }
  const double tris = static_cast<double>(last.mesh.triangles.size());
  last.quality = compute_mesh_quality(last.mesh.nodes, last.mesh.triangles);
  state.counters["triangles"] = tris;
  state.counters["tri_per_s"] = benchmark::Counter(tris, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["size_cpu_s"] = last.times.size_field_cpu_s;
  state.counters["deploy_cpu_s"] = last.times.deploy_cpu_s;
  state.counters["cdt_cpu_s"] = last.times.triangulate_cpu_s;
  state.counters["cdt_tri_per_s"] = tris / std::max(last.times.triangulate_cpu_s, 1e-9);
  state.counters["q_inserted"] = static_cast<double>(last.triangulation.quality_inserted);
  state.counters["q_moves"] = static_cast<double>(last.triangulation.quality_moved);
  state.counters["peak_rss_MB"] = peak_rss_bytes() / 1e6;
  state.counters["B_per_tri"] = peak_rss_bytes() / tris;
  state.counters["mean_rr"] = last.quality.mean_radius_ratio;
  state.counters["min_angle"] = last.quality.min_angle_deg;
}

// Reference in the same run: CGAL 5.5 Mesh_2 (Delaunay refinement, Ruppert/Shewchuk) on the same
// boundary, shape bound 0.125 (min angle about 20.7 deg), edge bound sqrt(3)/2 * 1.6 h chosen so that
// its triangle count is close to ours. Counters as above (quality from the same function).
void BM_cgal_mesh2(benchmark::State& state) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_2<K>;
  using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
  using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
  const double h = size_for(static_cast<double>(state.range(0)));
  const BoundaryFile boundary = test::square_with_hole_region(h);
  std::vector<Vec2> nodes;
  std::vector<Triangle> triangles;
  for (auto _ : state) {
    Cdt cdt;
    for (const BoundaryLoop& loop : boundary.loops) {
      std::vector<Cdt::Vertex_handle> v;
      for (Vec2 p : loop.points) v.push_back(cdt.insert(K::Point_2(p.x, p.y)));
      for (std::size_t i = 0; i < v.size(); ++i) cdt.insert_constraint(v[i], v[(i + 1) % v.size()]);
    }
    std::list<K::Point_2> seeds{K::Point_2(0.5, 0.5)};  // inside the hole
    CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(0.125, std::sqrt(3.0) / 2 * 1.6 * h));
    state.PauseTiming();
    nodes.clear();
    triangles.clear();
    std::map<Cdt::Vertex_handle, int> index;
    for (auto v : cdt.finite_vertex_handles()) {
      index[v] = static_cast<int>(nodes.size());
      nodes.push_back({v->point().x(), v->point().y()});
    }
    for (auto f : cdt.finite_face_handles())
      if (f->is_in_domain()) triangles.push_back({index[f->vertex(0)], index[f->vertex(1)], index[f->vertex(2)]});
    state.ResumeTiming();
  }
  const double tris = static_cast<double>(triangles.size());
  const MeshQuality q = compute_mesh_quality(nodes, triangles);
  state.counters["triangles"] = tris;
  state.counters["tri_per_s"] = benchmark::Counter(tris, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_rss_MB"] = peak_rss_bytes() / 1e6;
  state.counters["mean_rr"] = q.mean_radius_ratio;
  state.counters["min_angle"] = q.min_angle_deg;
}

// The plate with two holes under a 20x-graded analytic size field h = a (1 + 9.5 x) (--size-expr),
// a chosen for about N triangles: exercises the P1 geometric field's location and the expression.
void graded_plate(benchmark::State& state, bool quality_pass) {
  const double a = 0.004 * std::sqrt(14000.0 / static_cast<double>(state.range(0)));
  const BoundaryFile boundary = test::plate_region([a](Vec2 p) { return a * (1 + 9.5 * p.x); });
  Mesh2dOptions options;
  options.size_expression = std::to_string(a) + " * (1 + 9.5 * x)";
  options.compute_quality = false;
  options.quality.improve = quality_pass;
  Mesh2dResult last;
  for (auto _ : state) {
    Mesh2dResult r = mesh_region(boundary, options);
    benchmark::DoNotOptimize(r.mesh.triangles.data());
    last = std::move(r);
  }
  const auto field = make_expression_size_field(options.size_expression);
  last.quality = compute_mesh_quality(last.mesh.nodes, last.mesh.triangles, [&](Vec2 p) { return field->size_at(p); });
  const double tris = static_cast<double>(last.mesh.triangles.size());
  state.counters["triangles"] = tris;
  state.counters["tri_per_s"] = benchmark::Counter(tris, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["size_cpu_s"] = last.times.size_field_cpu_s;
  state.counters["deploy_cpu_s"] = last.times.deploy_cpu_s;
  state.counters["cdt_cpu_s"] = last.times.triangulate_cpu_s;
  state.counters["mean_rr"] = last.quality.mean_radius_ratio;
  state.counters["min_angle"] = last.quality.min_angle_deg;
  state.counters["edges_in_band"] = last.quality.edge_share_in_band;
}

void BM_mesh2d_graded_plate(benchmark::State& state) { graded_plate(state, true); }
// --quality paper: the CDT alone, no quality pass (the pass's cost is the difference).
void BM_mesh2d_graded_plate_cdt_only(benchmark::State& state) { graded_plate(state, false); }
void BM_mesh2d_staggered(benchmark::State& state) { mesh_square_with_hole(state, Placement::staggered); }
void BM_mesh2d_staggered_cdt_only(benchmark::State& state) { mesh_square_with_hole(state, Placement::staggered, false); }
// The quality pass without the global sweeps (--quality-sweeps 0): bad triangles only.
void BM_mesh2d_staggered_no_sweeps(benchmark::State& state) { mesh_square_with_hole(state, Placement::staggered, true, 0); }
void BM_mesh2d_paper(benchmark::State& state) { mesh_square_with_hole(state, Placement::paper); }

BENCHMARK(BM_mesh2d_staggered)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh2d_paper)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh2d_staggered_cdt_only)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh2d_staggered_no_sweeps)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh2d_graded_plate)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_mesh2d_graded_plate_cdt_only)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
// Registered last: its peak RSS does not disturb ours.
BENCHMARK(BM_cgal_mesh2)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
