// End to end: every external case (../shared/cases: 7 Triangle .poly files and 28 archive polygons,
// at boundary resolutions 50 and 85) and every example in data/ goes through scripts/adapt, and the
// final mesh is checked as a user would: every input segment (the file's own, and every segment
// of the region boundary files pre_process wrote) an edge or a chain of edges, no
// triangle crossing a boundary or interface, all triangles positive, no duplicate nodes, holes
// empty (mesh area equals the domain area to 1e-9 relative), and gmsh reloads mesh.msh with the
// same node and element counts. Quality per case (mean radius ratio 2r/R, minimum angle excluding
// triangles at input corners sharper than 40 degrees, a corner being each sector between neighbouring
// boundary or interface pieces at a node: tests/support/corner_quality) goes into the test log and into the table
// <build>/pipeline-quality.tsv, and every case is held to the targets: mean >= 0.95, min >= 25 deg.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "formats/boundary_file.hpp"
#include "formats/grid_file.hpp"
#include "libcommon/atomic_file.hpp"
#include "libcommon/json_file.hpp"
#include "tests/support/corner_quality.hpp"
#include "tests/support/mesh_conformity.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/post_process/gmsh_reload.hpp"

using namespace offsetmesh;
namespace fs = std::filesystem;

namespace {

constexpr double area_tolerance = 1e-9;        // relative: holes empty, nothing missing
constexpr double sharp_corner_deg = 40.0;      // triangles at input corners sharper than this are excluded from min angle
constexpr double target_mean_radius_ratio = 0.95;  // the quality targets (docs/decisions.md#quality-targets)
constexpr double target_min_angle_deg = 25.0;
constexpr int data_max_iterations = 2;          // data/ examples with physics: two iterations keep the test short
// A case taking longer than this is a failure (a runaway mesh), not a reason to hold up the suite.
constexpr int case_timeout_s = 180;

struct PipelineCase {
  std::string name;        // test name: letters, digits, underscores
  std::string input;
  int boundary_resolution = 0;  // 0: the input's own
};

// gtest prints a parameter in failure messages and test listings: the input path, not bytes.
void PrintTo(const PipelineCase& c, std::ostream* os) { *os << c.input; }

std::string test_name(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

std::vector<PipelineCase> all_cases() {
  std::vector<PipelineCase> cases;
  const fs::path shared = fs::path(test::source_dir()).parent_path() / "shared" / "cases";
  if (!fs::is_directory(shared)) {
    cases.push_back({"shared_cases_missing", "", 0});  // fails: tests never skip
  } else {
    std::vector<fs::path> inputs;
    for (const char* sub : {"triangle-poly", "polygon-archive"})
      if (fs::is_directory(shared / sub))
        for (const auto& e : fs::directory_iterator(shared / sub))
          if (e.path().extension() == ".poly" || e.path().extension() == ".json") inputs.push_back(e.path());
    std::sort(inputs.begin(), inputs.end());
    for (const auto& p : inputs)
      for (int resolution : {50, 85})
        cases.push_back({test_name(p.stem().string()) + "_r" + std::to_string(resolution), p.string(), resolution});
  }
  const fs::path data = fs::path(test::source_dir()) / "data";
  std::vector<fs::path> problems;
  if (fs::is_directory(data))
    for (const auto& e : fs::directory_iterator(data))
      if (fs::is_regular_file(e.path() / "problem.json")) problems.push_back(e.path() / "problem.json");
  std::sort(problems.begin(), problems.end());
  for (const auto& p : problems) cases.push_back({"data_" + test_name(p.parent_path().filename().string()), p.string(), 0});
  return cases;
}

// The segments every mesh must honour: the loops and slits of every region's boundary file
// (interfaces appear in both regions' files; checking them twice is harmless).
std::vector<test::InputSegment> boundary_segments(const std::string& regions_dir, const Json& index) {
  std::vector<test::InputSegment> segments;
  for (const auto& r : index.at("regions")) {
    const BoundaryFile b = read_boundary_file(regions_dir + "/" + r.at("boundary").get<std::string>());
    for (const auto& loop : b.loops)
      for (std::size_t i = 0; i < loop.points.size(); ++i)
        segments.push_back({loop.points[i], loop.points[(i + 1) % loop.points.size()]});
    for (const auto& slit : b.slits)
      for (std::size_t i = 0; i + 1 < slit.points.size(); ++i) segments.push_back({slit.points[i], slit.points[i + 1]});
  }
  return segments;
}

// The input's own segments, in the coordinates data_input gives them: contours JSON (y pointing
// down in the file, up in the geometry) and Triangle .poly (vertex and segment sections; a .poly
// without inline vertices gives none). Zero-length segments (repeated vertices) are skipped.
std::vector<test::InputSegment> input_segments(const std::string& path) {
  std::vector<test::InputSegment> segments;
  auto add = [&](Vec2 a, Vec2 b) {
    if (!(a == b)) segments.push_back({a, b});
  };
  if (fs::path(path).extension() == ".json") {
    const Json doc = read_json_file(path);
    if (!doc.is_array()) return segments;  // a native problem: its entities are curves, checked via the boundary files
    for (const auto& contour : doc) {
      std::vector<Vec2> p;
      for (const auto& xy : contour) p.push_back({xy.at(0).get<double>(), -xy.at(1).get<double>()});
      for (std::size_t i = 0; i < p.size(); ++i) add(p[i], p[(i + 1) % p.size()]);
    }
  } else if (fs::path(path).extension() == ".poly") {
    std::istringstream text(read_file_text(path));
    std::vector<std::vector<double>> rows;  // non-empty lines without comments, as numbers
    std::string line;
    while (std::getline(text, line)) {
      line = line.substr(0, line.find('#'));
      std::istringstream fields(line);
      std::vector<double> row;
      double v;
      while (fields >> v) row.push_back(v);
      if (!row.empty()) rows.push_back(row);
    }
    if (rows.empty() || rows[0][0] <= 0) return segments;
    const auto vertex_count = std::size_t(rows[0][0]);
    std::map<long, Vec2> vertex;
    for (std::size_t i = 1; i <= vertex_count && i < rows.size(); ++i) vertex[long(rows[i][0])] = {rows[i][1], rows[i][2]};
    const std::size_t header = vertex_count + 1;
    if (header >= rows.size()) return segments;
    const auto segment_count = std::size_t(rows[header][0]);
    for (std::size_t i = header + 1; i <= header + segment_count && i < rows.size(); ++i)
      add(vertex.at(long(rows[i][1])), vertex.at(long(rows[i][2])));
  }
  return segments;
}

// Mean radius ratio over all triangles; minimum angle over those outside input corners (sectors
// between neighbouring boundary or interface pieces) sharper than sharp_corner_deg.
using Quality = test::CornerQuality;
Quality mesh_quality(const Grid& g) { return test::quality_outside_sharp_corners(g, sharp_corner_deg); }

// One row per case in <build>/pipeline-quality/<case>.tsv; the table is rebuilt from all rows
// after each case, so parallel test processes never lose a row.
void record_quality(const std::string& row_name, const std::string& row) {
  const fs::path dir = fs::path(OFFSETMESH_BINARY_DIR) / "pipeline-quality";
  fs::create_directories(dir);
  write_file_atomic((dir / (row_name + ".tsv")).string(), row + "\n");
  std::vector<fs::path> rows;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".tsv") rows.push_back(e.path());
  std::sort(rows.begin(), rows.end());
  std::string table = "case\tnodes\ttriangles\tmean_radius_ratio\tmin_angle_deg\texcluded_sharp_corner_triangles\tseconds\tmeets_targets\n";
  for (const auto& r : rows) {
    std::ifstream in(r);
    std::string line;
    if (std::getline(in, line)) table += line + "\n";
  }
  write_file_atomic((fs::path(OFFSETMESH_BINARY_DIR) / "pipeline-quality.tsv").string(), table);
}

class Pipeline : public ::testing::TestWithParam<PipelineCase> {};

}  // namespace

TEST_P(Pipeline, MeshIsConformingAndReloads) {
  const PipelineCase& c = GetParam();
  if (c.input.empty()) {
    test::shared_cases_dir();  // throws with the message saying where the cases were looked for
    FAIL() << "../shared/cases is missing";
  }
  const std::string out = test::scratch_dir("pipeline/" + c.name);
  const std::string log = out + ".log";
  std::string command = "OFFSETMESH_BIN='" + test::bin_dir() + "' timeout " + std::to_string(case_timeout_s) + " python3 '" + test::source_dir() + "/scripts/adapt' '" +
                        c.input + "' -o '" + out + "' -q";
  if (c.boundary_resolution > 0) command += " --boundary-resolution " + std::to_string(c.boundary_resolution);
  else command += " --max-iterations " + std::to_string(data_max_iterations);
  const auto start = std::chrono::steady_clock::now();
  const int status = test::run_command(command, log);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_NE(status, 124) << c.name << ": scripts/adapt took longer than " << case_timeout_s << " s\n" << read_file_text(log);
  ASSERT_EQ(status, 0) << command << "\n" << read_file_text(log);

  // The final mesh and the geometry it must honour.
  ASSERT_TRUE(fs::exists(out + "/mesh.msh"));
  ASSERT_TRUE(fs::exists(out + "/mesh.vtu"));  // the default exports: msh, vtu
  const Json report = read_json_file(out + "/report.json");
  ASSERT_FALSE(report.at("iterations").empty());
  const Grid g = read_grid_file(out + "/grid.json");
  // The final iteration's regions: with scripts/adapt's default --boundary adaptive each iteration
  // re-discretises the geometry, so the final mesh honours its own iteration's boundary files.
  const std::string final_folder = report.at("iterations").back().at("folder").get<std::string>();
  const std::string regions_dir = out + "/" + final_folder + "/regions";
  const Json index = read_json_file(regions_dir + "/index.json");
  const double domain_area = index.at("domain_area").get<double>();
  auto segments = boundary_segments(regions_dir, index);
  const auto original = input_segments(c.input);
  if (c.boundary_resolution > 0) {
    EXPECT_FALSE(original.empty()) << "could not read the segments of " << c.input;
  }
  segments.insert(segments.end(), original.begin(), original.end());

  const test::ConformityReport r = test::check_conformity(g.nodes, g.triangles, segments);
  std::string problems;
  for (const auto& p : r.problems) problems += "\n  " + p;
  EXPECT_TRUE(r.ok()) << c.name << ": " << r.inverted_triangles << " inverted, " << r.missing_segments << " missing segments, "
                      << r.crossing_triangles << " crossing triangles, " << r.duplicate_nodes << " duplicate nodes" << problems;
  EXPECT_EQ(r.inverted_triangles, 0u);
  EXPECT_EQ(r.missing_segments, 0u);
  EXPECT_EQ(r.crossing_triangles, 0u);
  EXPECT_EQ(r.duplicate_nodes, 0u);
  double area = 0;
  for (const auto& t : g.triangles) area += 0.5 * orient2d(g.nodes[t[0]], g.nodes[t[1]], g.nodes[t[2]]);
  ASSERT_GT(domain_area, 0);
  EXPECT_LE(std::abs(area - domain_area) / domain_area, area_tolerance)
      << "mesh area " << area << " vs domain area " << domain_area << ": a hole is meshed or part of the domain is missing";

  // Gmsh reads the same mesh back.
  const test::GmshCounts counts = test::gmsh_reload(out + "/mesh.msh", out);
  ASSERT_TRUE(counts.ok) << counts.log;
  EXPECT_EQ(counts.nodes, g.nodes.size());
  EXPECT_EQ(counts.triangles, g.triangles.size());
  EXPECT_EQ(counts.lines, g.boundary_edges.size());

  // Quality: reported for every case, held to the quality targets.
  const Quality q = mesh_quality(g);
  char row[512];
  const bool meets = q.mean_radius_ratio >= target_mean_radius_ratio && q.min_angle_deg >= target_min_angle_deg;
  std::snprintf(row, sizeof row, "%s\t%zu\t%zu\t%.4f\t%.2f\t%zu\t%.2f\t%s", c.name.c_str(), g.nodes.size(), g.triangles.size(),
                q.mean_radius_ratio, q.min_angle_deg, q.excluded_triangles, seconds, meets ? "yes" : "no");
  std::cout << "[quality] " << row << std::endl;
  record_quality(c.name, row);
  // Every case is held to the quality targets (all 74 meet them).
  EXPECT_GE(q.mean_radius_ratio, target_mean_radius_ratio) << c.name << ": mean radius ratio below " << target_mean_radius_ratio;
  EXPECT_GE(q.min_angle_deg, target_min_angle_deg) << c.name << ": minimum angle (sharp input corners excluded) below " << target_min_angle_deg;
}

INSTANTIATE_TEST_SUITE_P(Cases, Pipeline, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<PipelineCase>& info) { return info.param.name; });
