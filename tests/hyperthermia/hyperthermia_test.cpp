// The hyperthermia workflow end to end: scripts/hyperthermia on data/hyperthermia/problem.json at a
// low boundary resolution, checked as a planner would check it:
//   - every tissue interface (and the skin) of the input geometry is a chain of mesh edges, each
//     input segment exactly one mesh edge (the boundary resolution never changes);
//   - no triangle has vertices in the interiors of two different tissues, and every triangle's
//     material is that of the face (innermost input loop) holding it;
//   - at the reported factor the final field meets both limits: tumor min >= 0.75 over the nodes
//     of tumor triangles, healthy max <= 1.0 over the nodes of healthy triangles (recomputed here
//     from grid.json and solution.json, not taken from the report);
//   - fem2d's energy balance at the factor: sources = outflow + perfusion, and the deposited power
//     is factor x the two antenna discs' area;
//   - mesh.msh names its 2D physical groups after the tissues; the heating run reaches the band
//     with healthy tissue never above 1.0;
//   - an empty range (one antenna counted as healthy tissue) exits 1 with the safe compromise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "formats/geometry_file.hpp"
#include "formats/grid_file.hpp"
#include "formats/solution_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/mesh_conformity.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

constexpr int boundary_resolution = 50;   // h0 = 0.02: 4 segments per antenna, a few hundred nodes
constexpr int max_iterations = 3;
constexpr double tumor_target = 0.75;
constexpr double healthy_limit = 1.0;
constexpr double balance_tolerance = 1e-9;   // relative imbalance: exact up to round-off
constexpr double disc_power_tolerance = 1e-3;  // fem2d integrates triangle x disc to this accuracy
constexpr double antenna_radius = 0.01;       // data/hyperthermia/pelvis_section.py
constexpr int antennas = 2;

std::string quote(const std::string& s) { return "'" + s + "'"; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string hyperthermia_command(const std::string& out, const std::string& extra) {
  const std::string root = test::source_dir();
  return "OFFSETMESH_BIN=" + quote(test::bin_dir()) + " python3 " + quote(root + "/scripts/hyperthermia") + " " +
         quote(root + "/data/hyperthermia/problem.json") + " -o " + quote(out) + " --boundary-resolution " +
         std::to_string(boundary_resolution) + " " + extra;
}

bool is_tumor_material(const std::string& name) { return name == "tumor" || name.rfind("antenna", 0) == 0; }

// Even-odd test against one closed loop given by its segments (any order, any orientation).
bool inside_loop(Vec2 p, const std::vector<std::pair<Vec2, Vec2>>& loop) {
  bool inside = false;
  for (const auto& [a, b] : loop)
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x)) inside = !inside;
  return inside;
}

// The input's closed loops (one per entity here: every entity of the problem is a closed curve),
// with the material of the face directly inside each and its area.
struct Loop {
  std::vector<std::pair<Vec2, Vec2>> segments;
  double area = 0, xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  std::string material;
};

std::vector<Loop> loops_of(const GeometryFile& g) {
  std::vector<Loop> loops(g.entities.size());
  for (const auto& s : g.segments) {
    Loop& l = loops[std::size_t(s.entity)];
    const Vec2 a = g.points[std::size_t(s.a)], b = g.points[std::size_t(s.b)];
    l.segments.push_back({a, b});
    l.area += 0.5 * (a.x * b.y - b.x * a.y);
    l.xmin = std::min({l.xmin, a.x, b.x}), l.xmax = std::max({l.xmax, a.x, b.x});
    l.ymin = std::min({l.ymin, a.y, b.y}), l.ymax = std::max({l.ymax, a.y, b.y});
  }
  for (auto& l : loops) l.area = std::abs(l.area);
  for (const auto& r : g.regions)
    if (r.loop_entity) loops[std::size_t(*r.loop_entity)].material = r.material;
  return loops;
}

// Index of the innermost loop containing p (the face it lies in), -1 outside all.
int face_of(Vec2 p, const std::vector<Loop>& loops) {
  int best = -1;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const Loop& l = loops[i];
    if (p.x < l.xmin || p.x > l.xmax || p.y < l.ymin || p.y > l.ymax) continue;
    if ((best < 0 || l.area < loops[std::size_t(best)].area) && inside_loop(p, l.segments)) best = int(i);
  }
  return best;
}

// One run of the workflow, checked by the functions below (one test: ctest runs every test in its
// own process, and a fixture shared between tests would run the workflow once per test).
struct WorkflowRun {
  std::string scratch, out;
  Json report() const { return read_json_file(out + "/report.json"); }
};

void check_interfaces(const WorkflowRun& run) {
  const GeometryFile geometry = read_geometry_file(run.out + "/iter-1/geometry.json");
  const Grid grid = read_grid_file(run.out + "/grid.json");
  // Boundary nodes keep the geometry's coordinates exactly (post_process coalesces by point id).
  std::map<std::pair<double, double>, int> node_at;
  for (std::size_t i = 0; i < grid.nodes.size(); ++i) node_at[{grid.nodes[i].x, grid.nodes[i].y}] = int(i);
  std::set<std::pair<int, int>> edges;
  for (const auto& t : grid.triangles)
    for (int e = 0; e < 3; ++e) edges.insert(std::minmax(t[std::size_t(e)], t[std::size_t((e + 1) % 3)]));
  std::size_t missing = 0;
  for (const auto& s : geometry.segments) {
    const Vec2 a = geometry.points[std::size_t(s.a)], b = geometry.points[std::size_t(s.b)];
    const auto ia = node_at.find({a.x, a.y}), ib = node_at.find({b.x, b.y});
    if (ia == node_at.end() || ib == node_at.end() || !edges.count(std::minmax(ia->second, ib->second))) {
      if (++missing <= 5) ADD_FAILURE() << "segment of " << geometry.entities[std::size_t(s.entity)] << " from ("
                                        << a.x << ", " << a.y << ") to (" << b.x << ", " << b.y
                                        << ") is not a mesh edge";
    }
  }
  EXPECT_EQ(missing, 0u) << "of " << geometry.segments.size() << " input segments";
  const test::ConformityReport r = test::check_conformity(grid.nodes, grid.triangles, test::segments_of(geometry));
  EXPECT_TRUE(r.ok()) << test::summary(r);
}

void check_no_spanning_triangle(const WorkflowRun& run) {
  const GeometryFile geometry = read_geometry_file(run.out + "/iter-1/geometry.json");
  const Grid grid = read_grid_file(run.out + "/grid.json");
  const std::vector<Loop> loops = loops_of(geometry);
  for (const auto& l : loops) ASSERT_FALSE(l.material.empty()) << "every loop of the problem bounds a region";
  std::set<std::pair<double, double>> on_boundary;
  for (const auto& p : geometry.points) on_boundary.insert({p.x, p.y});
  std::map<int, std::string> material_name;
  for (const auto& m : grid.materials) material_name[m.id] = m.name;
  std::vector<int> face(grid.nodes.size(), -2);  // -2: on an input segment (belongs to both sides)
  for (std::size_t i = 0; i < grid.nodes.size(); ++i)
    if (!on_boundary.count({grid.nodes[i].x, grid.nodes[i].y})) face[i] = face_of(grid.nodes[i], loops);
  // Not vacuous: the big tissues have interior nodes (an antenna disc of 4 segments may have none).
  std::map<std::string, std::size_t> interior_nodes;
  for (int f : face)
    if (f >= 0) ++interior_nodes[loops[std::size_t(f)].material];
  for (const char* tissue : {"muscle", "bladder", "bone", "tumor"})
    EXPECT_GT(interior_nodes[tissue], 0u) << "no node inside the " << tissue;
  std::size_t spanning = 0, mislabelled = 0;
  for (std::size_t t = 0; t < grid.triangles.size(); ++t) {
    const auto& tri = grid.triangles[t];
    std::set<int> interiors;
    for (int v : tri)
      if (face[std::size_t(v)] != -2) interiors.insert(face[std::size_t(v)]);
    if (interiors.size() > 1 && ++spanning <= 5) ADD_FAILURE() << "triangle " << t << " has vertices inside two tissues";
    const Vec2 c = (grid.nodes[std::size_t(tri[0])] + grid.nodes[std::size_t(tri[1])] + grid.nodes[std::size_t(tri[2])]) * (1.0 / 3);
    const int f = face_of(c, loops);
    const std::string expected = f >= 0 ? loops[std::size_t(f)].material : "(outside the body)";
    if (material_name[grid.triangle_material[t]] != expected && ++mislabelled <= 5)
      ADD_FAILURE() << "triangle " << t << " is " << material_name[grid.triangle_material[t]] << " but lies in "
                    << expected;
  }
  EXPECT_EQ(spanning, 0u);
  EXPECT_EQ(mislabelled, 0u);
}

void check_limits(const WorkflowRun& run) {
  const Json r = run.report();
  ASSERT_TRUE(r.at("feasible").get<bool>());
  const double factor = r.at("factor").get<double>(), s_low = r.at("s_low").get<double>(),
               s_high = r.at("s_high").get<double>();
  EXPECT_LT(s_low, factor);
  EXPECT_LT(factor, s_high);
  EXPECT_NEAR(factor, std::sqrt(s_low * s_high), 1e-9 * factor) << "equal relative margins";

  const Grid grid = read_grid_file(run.out + "/grid.json");
  const Solution solution = read_solution_file(run.out + "/solution.json");  // solved at the factor
  ASSERT_EQ(solution.node_count, grid.nodes.size());
  const std::vector<double>& T = solution.steps.back().T;
  std::map<int, bool> tumor;
  for (const auto& m : grid.materials) tumor[m.id] = is_tumor_material(m.name);
  double tumor_min = 1e300, healthy_max = -1e300;
  for (std::size_t t = 0; t < grid.triangles.size(); ++t)
    for (int v : grid.triangles[t]) {
      if (tumor[grid.triangle_material[t]]) tumor_min = std::min(tumor_min, T[std::size_t(v)]);
      else healthy_max = std::max(healthy_max, T[std::size_t(v)]);
    }
  EXPECT_GE(tumor_min, tumor_target);
  EXPECT_LE(healthy_max, healthy_limit);
  EXPECT_NEAR(tumor_min, r.at("tumor_min_T").get<double>(), 1e-6);
  EXPECT_NEAR(healthy_max, r.at("healthy_max_T").get<double>(), 1e-6);
  EXPECT_DOUBLE_EQ(r.at("tumor_fraction_at_least_target").get<double>(), 1.0);
  const int iterations = int(r.at("iterations").size());
  EXPECT_GE(iterations, 2) << "at least one mesh adapted to the heated field";
  EXPECT_LE(iterations, max_iterations);
}

void check_energy_balance(const WorkflowRun& run) {
  const Json r = run.report();
  const double factor = r.at("factor").get<double>();
  const std::string summary_path = run.scratch + "/fem2d-summary.json";
  char scale[64];
  std::snprintf(scale, sizeof scale, "%.17g", factor);
  const int status = test::run_command(quote(test::tool("fem2d")) + " " + quote(run.out + "/grid.json") + " " +
                                       quote(run.out + "/iter-1/system.json") + " -o " +
                                       quote(run.scratch + "/check.json") + " --source-scale " + scale +
                                       " --json -q > " + quote(summary_path));
  ASSERT_EQ(status, 0);
  const Json balance = read_json_file(summary_path).at("energy_balance");
  const double sources = balance.at("sources").get<double>();
  EXPECT_LT(std::abs(balance.at("relative_imbalance").get<double>()), balance_tolerance);
  EXPECT_NEAR(sources, balance.at("boundary_outflow").get<double>() + balance.at("perfusion").get<double>(),
              balance_tolerance * sources);
  const double disc_power = factor * antennas * M_PI * antenna_radius * antenna_radius;
  EXPECT_NEAR(sources, disc_power, disc_power_tolerance * disc_power);
  EXPECT_GT(balance.at("perfusion").get<double>(), 0.9 * sources) << "perfusion carries nearly all the heat away";
}

void check_groups_and_heating(const WorkflowRun& run) {
  const Json r = run.report();
  std::set<std::string> groups;
  for (const auto& g : r.at("physical_groups_2d")) groups.insert(g.get<std::string>());
  for (const char* tissue : {"muscle", "bladder", "bone", "tumor", "antenna-1", "antenna-2"})
    EXPECT_TRUE(groups.count(tissue)) << "mesh.msh has no 2D physical group " << tissue;
  const std::string msh = read_text(run.out + "/mesh.msh");
  EXPECT_NE(msh.find("\"muscle\""), std::string::npos);

  const Json& heating = r.at("transient");
  ASSERT_TRUE(heating.at("reached").get<bool>());
  const double t_band = heating.at("time_to_band").get<double>();
  EXPECT_GT(t_band, 0.1) << "perfused tissue needs a fraction of its time constant c / omega = 0.5";
  EXPECT_LT(t_band, 5.0);
  EXPECT_LE(heating.at("healthy_max_T_max").get<double>(), healthy_limit);
  const std::string png = read_text(run.out + "/heating.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_TRUE(fs::is_regular_file(run.out + "/heating.csv"));
  EXPECT_TRUE(fs::is_regular_file(run.out + "/solution.vtu"));
  EXPECT_TRUE(fs::is_regular_file(run.out + "/iter-1/contours.png"));
}

TEST(Hyperthermia, WorkflowAtLowResolution) {
  WorkflowRun run;
  run.scratch = test::scratch_dir("hyperthermia");
  run.out = run.scratch + "/out";
  const int status = test::run_command(
      hyperthermia_command(run.out, "--max-iterations " + std::to_string(max_iterations) + " --dt 0.02 -q"),
      run.scratch + "/run.log");
  ASSERT_EQ(status, 0) << "scripts/hyperthermia failed:\n" << read_text(run.scratch + "/run.log");
  {
    SCOPED_TRACE("interfaces");
    check_interfaces(run);
  }
  {
    SCOPED_TRACE("tissues");
    check_no_spanning_triangle(run);
  }
  {
    SCOPED_TRACE("limits");
    check_limits(run);
  }
  {
    SCOPED_TRACE("energy balance");
    check_energy_balance(run);
  }
  {
    SCOPED_TRACE("groups and heating");
    check_groups_and_heating(run);
  }
}

TEST(Hyperthermia, EmptyRangeExitsOneWithTheSafeCompromise) {
  // Counting antenna-2 as healthy tissue: healthy max is then the antenna's own peak, far above
  // the tumor's rim, so no strength heats the rim to 0.75 with the "healthy" antenna under 1.0.
  const std::string scratch = test::scratch_dir("hyperthermia_empty");
  const std::string out = scratch + "/out";
  const int status = test::run_command(
      hyperthermia_command(out, "--max-iterations 1 --no-transient --tumor-materials tumor antenna-1 -q"),
      scratch + "/run.log");
  ASSERT_EQ(status, 1) << read_text(scratch + "/run.log");
  EXPECT_NE(read_text(scratch + "/run.log").find("no feasible power"), std::string::npos) << read_text(scratch + "/run.log");
  const Json r = read_json_file(out + "/report.json");
  EXPECT_FALSE(r.at("feasible").get<bool>());
  EXPECT_GT(r.at("s_low").get<double>(), r.at("s_high").get<double>());
  EXPECT_DOUBLE_EQ(r.at("factor").get<double>(), r.at("s_high").get<double>());
  EXPECT_NEAR(r.at("healthy_max_T").get<double>(), healthy_limit, 1e-9);
  EXPECT_LT(r.at("tumor_fraction_at_least_target").get<double>(), 1.0);
}

TEST(Hyperthermia, UsageErrorsExitTwo) {
  const std::string script = quote(test::source_dir() + "/scripts/hyperthermia");
  const std::string log = test::scratch_dir("hyperthermia_usage") + "/log";
  EXPECT_EQ(test::run_command("python3 " + script + " data/hyperthermia/problem.json", log), 2);  // no -o
  EXPECT_EQ(test::run_command("python3 " + script + " data/hyperthermia/problem.json -o x --theta 2", log), 2);
  EXPECT_EQ(test::run_command("python3 " + script + " no-such-problem.json -o " +
                                  quote(test::scratch_dir("hyperthermia_usage") + "/o"),
                              log), 1);
}

}  // namespace
