// Degenerate geometry: each case gets either a valid mesh (conformity, holes empty, area exact to
// 1e-9) or a clear error (exit 1, the message naming the file and the entity), never a crash or a
// silently wrong mesh. Boundary resolution 20 on a 10 x 10 square: target size h0 = 0.5.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <numbers>

#include "formats/geometry_file.hpp"
#include "formats/grid_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/stress/stress_check.hpp"
#include "tests/support/mesh_conformity.hpp"
#include "tests/support/test_paths.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

constexpr double k_area_tol = 1e-9;  // relative

Json points_json(const std::vector<Vec2>& pts) {
  Json a = Json::array();
  for (const Vec2& p : pts) a.push_back({p.x, p.y});
  return a;
}
Json polyline(const std::string& name, const std::vector<Vec2>& pts) {
  return {{"name", name}, {"type", "polyline"}, {"closed", true}, {"points", points_json(pts)}};
}
std::vector<Vec2> rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
Json problem(Json entities, Json holes = Json::array(), int resolution = 20) {
  return {{"format", "offsetmesh-problem"}, {"version", 1}, {"boundary_resolution", resolution},
          {"entities", entities},           {"holes", holes}};
}

struct Outcome {
  stress::StageRun run;
  std::string work;
};

Outcome mesh(const std::string& name, const Json& doc) {
  Outcome o;
  o.work = test::scratch_dir("StressDegenerate." + name);
  write_file_atomic(o.work + "/problem.json", doc.dump() + "\n");
  o.run = stress::run_stages(o.work + "/problem.json", o.work, test::bin_dir());
  return o;
}

Outcome mesh_file(const std::string& name, const std::string& problem_path, const std::string& mesh2d_options = "") {
  Outcome o;
  o.work = test::scratch_dir("StressDegenerate." + name);
  o.run = stress::run_stages(problem_path, o.work, test::bin_dir(), mesh2d_options);
  return o;
}

// The grid is valid and covers `area`.
void expect_valid(const Outcome& o, double area) {
  ASSERT_TRUE(o.run.ok) << o.run.failed_stage << " exit " << o.run.exit_status << ": " << o.run.message;
  const GeometryFile g = read_geometry_file(o.work + "/geometry.json");
  const Grid grid = read_grid_file(o.work + "/grid.json");
  const auto r = test::check_conformity(grid.nodes, grid.triangles, test::segments_of(g));
  EXPECT_TRUE(r.ok()) << test::summary(r);
  EXPECT_NEAR(r.mesh_area, area, k_area_tol * area) << test::summary(r);
  EXPECT_GT(r.min_angle_deg, 0);
}

void expect_clear_error(const Outcome& o, const std::string& stage, const std::vector<std::string>& words) {
  ASSERT_FALSE(o.run.ok) << "expected " << stage << " to refuse the input";
  EXPECT_EQ(o.run.failed_stage, stage) << o.run.message;
  EXPECT_EQ(o.run.exit_status, 1) << o.run.message;
  for (const auto& w : words) EXPECT_NE(o.run.message.find(w), std::string::npos) << "'" << w << "' not in: " << o.run.message;
  EXPECT_FALSE(fs::exists(o.work + "/grid.json"));
}

Grid grid_of(const Outcome& o) { return read_grid_file(o.work + "/grid.json"); }

}  // namespace

TEST(StressDegenerate, CollinearVerticesAreMeshed) {
  const auto o = mesh("Collinear", problem({polyline("outer", {{0, 0}, {2, 0}, {5, 0}, {7, 0}, {10, 0}, {10, 10}, {5, 10}, {0, 10}, {0, 5}})}));
  expect_valid(o, 100);
}

TEST(StressDegenerate, DuplicatedVertexIsAClearError) {
  const auto o = mesh("Duplicated", problem({polyline("outer", {{0, 0}, {10, 0}, {10, 10}, {10, 10}, {0, 10}})}));
  expect_clear_error(o, "data_input", {"problem.json", "polyline 'outer'", "zero-length"});
}

TEST(StressDegenerate, HolesCloserToEachOtherThanTheTargetSize) {
  // gap 0.05 = h0 / 10 between the two holes
  const auto o = mesh("CloseHoles", problem({polyline("outer", rect(0, 0, 10, 10)), polyline("h1", rect(2, 2, 4.975, 8)),
                                             polyline("h2", rect(5.025, 2, 8, 8))},
                                            {"h1", "h2"}));
  expect_valid(o, 100 - 2 * 2.975 * 6);
}

TEST(StressDegenerate, HoleCloserToTheOuterBoundaryThanTheTargetSize) {
  const auto o = mesh("HoleNearOuter", problem({polyline("outer", rect(0, 0, 10, 10)), polyline("h", rect(4, 0.04, 6, 2))}, {"h"}));
  expect_valid(o, 100 - 2 * 1.96);
}

TEST(StressDegenerate, InputAnglesOfOneToFiveDegrees) {
  for (const double deg : {1.0, 2.0, 3.0, 5.0}) {
    SCOPED_TRACE(deg);
    const double half = std::tan(deg / 2 * std::numbers::pi / 180) * 8;
    const std::vector<Vec2> pts{{0, 0}, {10, 0}, {10, 5 - half}, {18, 5}, {10, 5 + half}, {10, 10}, {0, 10}};
    const auto o = mesh("Angle" + std::to_string(int(deg)), problem({polyline("outer", pts)}));
    expect_valid(o, signed_area(pts));
  }
}

TEST(StressDegenerate, FeaturesSmallerThanTheSizeField) {
  // a hole of side h0/100 and a notch h0/50 wide and deep
  const auto o = mesh("TinyFeatures",
                      problem({polyline("outer", {{0, 0}, {10, 0}, {10, 10}, {5.01, 10}, {5.01, 9.99}, {5, 9.99}, {5, 10}, {0, 10}}),
                               polyline("h1", rect(3, 3, 3.005, 3.005))},
                              {"h1"}));
  expect_valid(o, 100 - 0.01 * 0.01 - 0.005 * 0.005);
}

TEST(StressDegenerate, SlenderChannelOneElementWide) {
  // extent 22 at resolution 20: h0 = 1.1 = the channel's width
  const auto o = mesh("Channel", problem({polyline("outer", {{0, 0}, {6, 0}, {6, 2.45}, {16, 2.45}, {16, 0}, {22, 0}, {22, 6},
                                                              {16, 6}, {16, 3.55}, {6, 3.55}, {6, 6}, {0, 6}})}));
  expect_valid(o, 2 * 36 + 10 * 1.1);
  // The channel is meshed across: triangles with centroids inside it.
  const Grid g = grid_of(o);
  int in_channel = 0;
  for (const auto& t : g.triangles) {
    const Vec2 c = (g.nodes[t[0]] + g.nodes[t[1]] + g.nodes[t[2]]) * (1.0 / 3);
    in_channel += c.x > 7 && c.x < 15 && c.y > 2.45 && c.y < 3.55;
  }
  EXPECT_GE(in_channel, 8);
}

TEST(StressDegenerate, AllHoleDomainIsAClearErrorNamingTheHole) {
  Json doc = problem({polyline("outer", rect(0, 0, 10, 10))}, Json::array({Json{{"seed", {5, 5}}}}));
  const auto o = mesh("AllHole", doc);
  expect_clear_error(o, "pre_process",
                     {"geometry.json", "every face is a hole", "hole point 1 of 1 at (5, 5)", "polyline 'outer'", "problem.json"});
}

// A hole point outside every loop: a typo in a native problem, refused; Triangle's convention
// (ignored) for a .poly, with a warning (docs/imports.md).
TEST(StressDegenerate, HolePointOutsideTheDomainIsAClearError) {
  const Json doc = problem({polyline("outer", rect(0, 0, 10, 10))}, Json::array({Json{{"seed", {50, 5}}}}));
  const auto o = mesh("HoleOutside", doc);
  expect_clear_error(o, "pre_process", {"geometry.json", "hole point 1 of 1 at (50, 5)", "outside every loop", "problem.json"});
}

TEST(StressDegenerate, HolePointOutsideAPolyDomainIsIgnoredWithAWarning) {
  const std::string w = test::scratch_dir("StressDegenerate.HoleOutsidePoly");
  write_file_atomic(w + "/square.poly",
                    "4 2 0 0\n1 0 0\n2 10 0\n3 10 10\n4 0 10\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n1\n1 50 5\n");
  Outcome o;
  o.work = w;
  o.run = stress::run_stages(w + "/square.poly", w, test::bin_dir());
  expect_valid(o, 100);
  ASSERT_EQ(test::run_command("'" + test::tool("pre_process") + "' '" + w + "/geometry.json' -o '" + w + "/regions2'", w + "/warn.log"), 0);
  const std::string log = read_file_text(w + "/warn.log");
  EXPECT_NE(log.find("hole point 1 of 1 at (50, 5) lies outside every loop"), std::string::npos) << log;
}

// Resource guard: a boundary resolution of 10^8 on a circle of radius 1 (h0 = 2e-8) would make 3.1e8 boundary
// points; data_input refuses before making any, with the estimate and the option that raises the
// limit; raising it lets a resolution through.
TEST(StressDegenerate, HugeBoundaryResolutionIsRefusedWithTheEstimate) {
  const std::string w = test::scratch_dir("StressDegenerate.HugeResolution");
  const Json doc = {{"format", "offsetmesh-problem"},
                    {"version", 1},
                    {"boundary_resolution", 100'000'000},
                    {"entities", {{{"name", "disc"}, {"type", "circle"}, {"center", {0, 0}}, {"radius", 1}}}}};
  write_file_atomic(w + "/problem.json", doc.dump());
  const auto start = std::chrono::steady_clock::now();
  const int rc = test::run_command("'" + test::tool("data_input") + "' '" + w + "/problem.json' -o '" + w + "/out'", w + "/1.log");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string log = read_file_text(w + "/1.log");
  EXPECT_EQ(rc, 1) << log;
  for (const char* word : {"problem.json", "boundary resolution 100000000", "about 314159", "boundary points",
                           "limit of 10000000", "--max-boundary-nodes"})
    EXPECT_NE(log.find(word), std::string::npos) << "'" << word << "' not in: " << log;
  EXPECT_LT(seconds, 10) << "the guard must refuse before discretising";
  EXPECT_FALSE(fs::exists(w + "/out/geometry.json"));
  // At resolution 1000 (h0 = 2/1000) the circle gets about 3142 points: under a limit of 5000, over one of 1000.
  const std::string base = "'" + test::tool("data_input") + "' '" + w + "/problem.json' -o '" + w + "/out' --boundary-resolution 1000";
  EXPECT_EQ(test::run_command(base + " --max-boundary-nodes 1000", w + "/2.log"), 1) << read_file_text(w + "/2.log");
  EXPECT_NE(read_file_text(w + "/2.log").find("limit of 1000;"), std::string::npos) << read_file_text(w + "/2.log");
  ASSERT_EQ(test::run_command(base + " --max-boundary-nodes 5000", w + "/3.log"), 0) << read_file_text(w + "/3.log");
  const GeometryFile g = read_geometry_file(w + "/out/geometry.json");
  EXPECT_GT(g.points.size(), 3000u);
  EXPECT_LT(g.points.size(), 3300u);
}

// Scale and translation invariance: the unit square with a square hole, scaled by 1e-9 and
// translated by 1e9, gives the same mesh: the same counts and the same triangles (up to flips of
// cocircular quads) once the nodes are matched by position (mapped into the unit frame, rounded to k_match_rel of the extent, sorted).
namespace {
constexpr double k_match_rel = 1e-6;
constexpr double k_max_flipped_fraction = 0.02;  // triangles differing by cocircular flips

// Triangles as sorted triples of node ranks in (x, y) order, nodes mapped into [0, 1]^2 by the box.
std::vector<std::array<long, 3>> canonical_triangles(const Grid& g) {
  const BoundingBox box = bounding_box(g.nodes);
  const double extent = std::max(box.max.x - box.min.x, box.max.y - box.min.y);
  std::vector<std::pair<std::pair<long long, long long>, int>> keys(g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
    keys[i] = {{std::llround((g.nodes[i].x - box.min.x) / extent / k_match_rel), std::llround((g.nodes[i].y - box.min.y) / extent / k_match_rel)},
               int(i)};
  std::sort(keys.begin(), keys.end());
  std::vector<long> rank(g.nodes.size());
  for (std::size_t r = 0; r < keys.size(); ++r) rank[keys[r].second] = long(r);
  std::vector<std::array<long, 3>> tris;
  for (const auto& t : g.triangles) {
    std::array<long, 3> c{rank[t[0]], rank[t[1]], rank[t[2]]};
    std::sort(c.begin(), c.end());
    tris.push_back(c);
  }
  std::sort(tris.begin(), tris.end());
  return tris;
}

// The paper's method (mesh2d --quality paper) must give the same triangles at any scale; mesh2d's
// default quality pass smooths and flips from there, so a tie decided the other way at one scale
// sends it down another path: with it, the counts agree to k_max_flipped_fraction and both meshes
// are valid and meet the angle target.
void expect_same_topology(const std::string& name, const std::string& variant) {
  const std::string dir = test::source_dir() + "/tests/stress/regressions/";
  const auto unit = mesh_file(name + "Unit", dir + "square-hole-unit.json", "--quality paper");
  const auto other = mesh_file(name, dir + variant, "--quality paper");
  ASSERT_TRUE(unit.run.ok) << unit.run.message;
  ASSERT_TRUE(other.run.ok) << other.run.message;
  const GeometryFile gu = read_geometry_file(unit.work + "/geometry.json"), go = read_geometry_file(other.work + "/geometry.json");
  EXPECT_EQ(gu.points.size(), go.points.size()) << "boundary discretisation differs";
  const Grid a = grid_of(unit), b = grid_of(other);
  EXPECT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(a.triangles.size(), b.triangles.size());
  // Nodes at the same (relative) places; triangles the same up to the diagonal of cocircular
  // quads (both Delaunay: the tie goes either way once the coordinates are rounded differently).
  const auto ta = canonical_triangles(a), tb = canonical_triangles(b);
  std::vector<std::array<long, 3>> only_a;
  std::set_difference(ta.begin(), ta.end(), tb.begin(), tb.end(), std::back_inserter(only_a));
  EXPECT_LE(double(only_a.size()), k_max_flipped_fraction * double(ta.size()))
      << only_a.size() << " of " << ta.size() << " triangles differ";
  const auto r = test::check_conformity(b.nodes, b.triangles, test::segments_of(go));
  EXPECT_TRUE(r.ok()) << test::summary(r);

  const auto unit_q = mesh_file(name + "UnitQuality", dir + "square-hole-unit.json");
  const auto other_q = mesh_file(name + "Quality", dir + variant);
  ASSERT_TRUE(unit_q.run.ok) << unit_q.run.message;
  ASSERT_TRUE(other_q.run.ok) << other_q.run.message;
  const Grid aq = grid_of(unit_q), bq = grid_of(other_q);
  EXPECT_NEAR(double(bq.nodes.size()), double(aq.nodes.size()), k_max_flipped_fraction * double(aq.nodes.size()));
  for (const auto* o : {&unit_q, &other_q}) {
    const Grid g = grid_of(*o);
    const auto rq = test::check_conformity(g.nodes, g.triangles, test::segments_of(read_geometry_file(o->work + "/geometry.json")));
    EXPECT_TRUE(rq.ok()) << test::summary(rq);
    EXPECT_GE(rq.min_angle_deg, 25.0) << test::summary(rq);
  }
}
}  // namespace

TEST(StressDegenerate, CoordinatesNear1eMinus9GiveTheUnitMesh) { expect_same_topology("Small", "square-hole-1e-9.json"); }

// Regression (open): data_input's boundary discretisation is not translation invariant; at 1e9 the
// square with a hole gets 335 boundary points instead of 107 (tests/stress/README.md).
TEST(StressDegenerate, CoordinatesNear1e9GiveTheUnitMesh) { expect_same_topology("Big", "square-hole-1e9.json"); }

// A 10^4-vertex loop (2 MB of points) takes well under k_loop_rss_limit_mb in data_input (it took
// 290 MB before the gap search became an R-tree over chains; now about 30 MB). Peak RSS of the
// children this test waited for (ctest runs each test alone).
constexpr long k_loop_rss_limit_mb = 150;
TEST(StressDegenerate, LoopOfTenThousandVerticesInBoundedMemory) {
  constexpr int n = 10'000;
  std::vector<Vec2> pts(n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    pts[i] = {50 + 50 * std::cos(t), 50 + 50 * std::sin(t)};
  }
  const std::string w = test::scratch_dir("StressDegenerate.Loop1e4");
  write_file_atomic(w + "/problem.json", problem({polyline("outer", pts)}, Json::array(), 50).dump());
  ASSERT_EQ(test::run_command("'" + test::tool("data_input") + "' '" + w + "/problem.json' -o '" + w + "' -v", w + "/log"), 0)
      << read_file_text(w + "/log");
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  EXPECT_LT(usage.ru_maxrss / 1024, k_loop_rss_limit_mb) << read_file_text(w + "/log");
}

// A circle loop of 10^6 polyline vertices at boundary resolution 50 (h0 = 2, the vertices 3.1e-4
// apart). data_input keeps every vertex (they are the input's corners) and pre_process splits the
// one region, each in a few seconds and under k_million_rss_limit_mb; mesh2d's size field is the
// boundary spacing interpolated inwards (the paper's geometric background), 3.1e-4 everywhere:
// about 9e10 nodes, which its resource guard refuses with the estimate instead of trying.
constexpr long k_million_rss_limit_mb = 1500;
TEST(StressDegenerate, MillionVertexLoop) {
  constexpr int n = 1'000'000;
  const std::string w = test::scratch_dir("StressDegenerate.Million");
  {
    std::string text = R"({"format": "offsetmesh-problem", "version": 1, "boundary_resolution": 50, "holes": [],
      "entities": [{"name": "outer", "type": "polyline", "closed": true, "points": [)";
    char buffer[64];
    for (int i = 0; i < n; ++i) {
      const double t = 2 * std::numbers::pi * i / n;
      std::snprintf(buffer, sizeof buffer, "%s[%.17g,%.17g]", i ? "," : "", 50 + 50 * std::cos(t), 50 + 50 * std::sin(t));
      text += buffer;
    }
    write_file_atomic(w + "/problem.json", text + "]}]}\n");
  }
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(test::run_command("'" + test::tool("data_input") + "' '" + w + "/problem.json' -o '" + w + "' -v", w + "/di.log"), 0)
      << read_file_text(w + "/di.log");
  ASSERT_EQ(test::run_command("'" + test::tool("pre_process") + "' '" + w + "/geometry.json' -o '" + w + "/regions' -v", w + "/pp.log"), 0)
      << read_file_text(w + "/pp.log");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  std::cout << "[stress] 10^6-vertex loop: data_input + pre_process " << seconds << " s wall, "
            << usage.ru_utime.tv_sec + usage.ru_stime.tv_sec << " s CPU, peak RSS " << usage.ru_maxrss / 1024 << " MB\n";
  EXPECT_LT(usage.ru_maxrss / 1024, k_million_rss_limit_mb);
  const GeometryFile g = read_geometry_file(w + "/geometry.json");
  EXPECT_EQ(g.points.size(), std::size_t(n));
  EXPECT_EQ(g.segments.size(), std::size_t(n));
  const Json index = read_json_file(w + "/regions/index.json");
  ASSERT_EQ(index.at("regions").size(), 1u);
  EXPECT_NEAR(index.at("domain_area").get<double>(), 0.5 * n * 50 * 50 * std::sin(2 * std::numbers::pi / n), 1e-6);
  const int rc = test::run_command("'" + test::tool("mesh2d") + "' '" + w + "/regions/region-1.boundary.json' -o '" + w +
                                       "/regions/region-1.mesh.json'",
                                   w + "/m2.log");
  const std::string log = read_file_text(w + "/m2.log");
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("above --max-nodes"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(w + "/regions/region-1.mesh.json"));
}
