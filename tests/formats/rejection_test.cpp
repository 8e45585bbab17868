// Readers reject what they cannot read, with a message naming the file and the entity; writers
// refuse invalid data and leave no file behind.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "libcommon/error.hpp"
#include "tests/formats/format_samples.hpp"
#include "tests/support/test_paths.hpp"

namespace offsetmesh::test {
namespace {

struct RejectionCase {
  std::string label;                      // test name and file name
  std::string kind;
  std::function<void(Json&)> break_it;    // turns a valid document into an invalid one
  std::vector<std::string> expected;      // substrings of the message besides the file name
};

std::ostream& operator<<(std::ostream& os, const RejectionCase& c) { return os << c.label; }

const std::vector<RejectionCase>& cases() {
  static const std::vector<RejectionCase> all = {
      // Header.
      {"wrong_format", "grid", [](Json& d) { d["format"] = "offsetmesh-density"; }, {"offsetmesh-density", "expected \"offsetmesh-grid\""}},
      {"missing_format", "density", [](Json& d) { d.erase("format"); }, {"missing \"format\""}},
      {"newer_version", "grid", [](Json& d) { d["version"] = 2; }, {"version 2 is not supported"}},
      {"newer_version_solution", "solution", [](Json& d) { d["version"] = 3; }, {"version 3 is not supported"}},
      // Grid.
      {"grid_index_out_of_range", "grid", [](Json& d) { d["triangles"][1][2] = 912; },
       {"triangles[1]", "node index 912 out of range (6 nodes)"}},
      {"grid_negative_index", "grid", [](Json& d) { d["triangles"][0][0] = -1; }, {"triangles[0]", "node index -1"}},
      {"grid_null_coordinate", "grid", [](Json& d) { d["nodes"][2][0] = nullptr; }, {"nodes[2][0]", "expected a number, got null"}},
      {"grid_string_coordinate", "grid", [](Json& d) { d["nodes"][3][1] = "1.5"; }, {"nodes[3][1]", "got a string"}},
      {"grid_short_point", "grid", [](Json& d) { d["nodes"][1] = Json::array({1.0}); }, {"nodes[1]", "expected a point"}},
      {"grid_float_index", "grid", [](Json& d) { d["triangles"][2][1] = 1.5; }, {"triangles[2][1]", "expected an integer"}},
      {"grid_missing_triangles", "grid", [](Json& d) { d.erase("triangles"); }, {"missing required key \"triangles\""}},
      {"grid_unknown_material", "grid", [](Json& d) { d["triangle_material"][3] = 77; },
       {"triangle_material[3]", "material id 77 is not listed"}},
      {"grid_unknown_region", "grid", [](Json& d) { d["triangle_region"][0] = 9; }, {"triangle_region[0]", "region id 9"}},
      {"grid_unknown_group", "grid", [](Json& d) { d["boundary_edges"][1][2] = 42; }, {"boundary_edges[1]", "boundary group 42"}},
      {"grid_edge_out_of_range", "grid", [](Json& d) { d["boundary_edges"][0][1] = 6; }, {"boundary_edges[0]", "node index 6 out of range"}},
      {"grid_short_materials", "grid", [](Json& d) { d["triangle_material"].erase(0); }, {"triangle_material", "has 3 entries, expected 4"}},
      // Grid topology: what post_process's merge promises.
      {"grid_duplicate_triangle", "grid", [](Json& d) { d["triangles"].push_back(d["triangles"][2]); d["triangle_material"].push_back(7); d["triangle_region"].push_back(2); },
       {"triangles[4]", "repeats triangles[2]"}},
      {"grid_clockwise_triangle", "grid", [](Json& d) { std::swap(d["triangles"][1][0], d["triangles"][1][1]); },
       {"triangles[1]", "is clockwise"}},
      {"grid_no_boundary_edges", "grid", [](Json& d) { d["boundary_edges"] = Json::array(); },
       {"boundary_edges", "border edge", "is not listed"}},
      {"grid_edge_not_on_a_triangle", "grid", [](Json& d) { d["boundary_edges"].push_back(Json::array({0, 2, 1})); },
       {"boundary_edges[5]", "edge (0, 2)", "not an edge of any triangle"}},
      {"grid_edge_listed_twice", "grid", [](Json& d) { d["boundary_edges"].push_back(Json::array({1, 0, 1})); },
       {"boundary_edges[5]", "listed twice"}},
      {"grid_overlapping_triangles", "grid",
       [](Json& d) { d["triangles"].push_back(Json::array({0, 1, 2})); d["triangle_material"].push_back(7); d["triangle_region"].push_back(2); },
       {"triangles[4]", "overlaps triangles[0]"}},
      {"grid_repeated_node", "grid", [](Json& d) { d["triangles"][0] = Json::array({1, 1, 4}); }, {"triangles[0]", "repeats a node"}},
      // Density.
      {"density_negative_h", "density", [](Json& d) { d["h"][1] = -0.5; }, {"h[1]", "-0.5", "must be finite and > 0"}},
      {"density_zero_h", "density", [](Json& d) { d["h"][0] = 0; }, {"h[0]", "> 0"}},
      {"density_null_h", "density", [](Json& d) { d["h"][2] = nullptr; }, {"h[2]", "got null"}},
      {"density_h_length", "density", [](Json& d) { d["h"].erase(3); }, {"h:", "has 3 entries, expected 4"}},
      {"density_neither_h_nor_metric", "density", [](Json& d) { d.erase("h"); }, {"neither \"h\" nor \"metric\""}},
      {"density_metric_not_definite", "density-metric", [](Json& d) { d["metric"][1] = Json::array({1, 2, 1}); },
       {"metric[1]", "[1.0, 2.0, 1.0]", "not symmetric positive definite", "eigenvalues -1.0 and 3.0"}},
      {"density_metric_negative", "density-metric", [](Json& d) { d["metric"][0] = Json::array({-1, 0, -1}); },
       {"metric[0]", "not symmetric positive definite"}},
      {"density_metric_degenerate", "density-metric", [](Json& d) { d["metric"][2] = Json::array({1, 1, 1}); },
       {"metric[2]", "not symmetric positive definite"}},
      {"density_metric_underflowing_spacing", "density-metric", [](Json& d) { d["metric"][3] = Json::array({1e300, 0, 1e-300}); },
       {"metric[3]", "not symmetric positive definite"}},
      {"density_metric_row", "density-metric", [](Json& d) { d["metric"][1] = Json::array({1, 0}); },
       {"metric[1]", "expected a metric [m11, m12, m22], got an array of 2"}},
      {"density_metric_length", "density-metric", [](Json& d) { d["metric"].erase(0); }, {"metric:", "has 3 entries, expected 4"}},
      {"density_metric_and_h", "density-metric", [](Json& d) { d["h"] = Json::array({1, 1, 1, 1}); }, {"both \"h\" and \"metric\""}},
      {"density_triangle_range", "density", [](Json& d) { d["triangles"][1][2] = 4; }, {"triangles[1]", "node index 4 out of range (4 nodes)"}},
      // Solution.
      {"solution_T_length", "solution", [](Json& d) { d["steps"][0]["T"].erase(0); }, {"steps[0].T", "has 2 entries, expected 3"}},
      {"solution_null_T", "solution", [](Json& d) { d["steps"][1]["T"][1] = nullptr; }, {"steps[1].T[1]", "got null"}},
      {"solution_missing_grad", "solution", [](Json& d) { d["steps"][0].erase("grad"); }, {"steps[0]", "missing required key \"grad\""}},
      {"solution_no_steps", "solution", [](Json& d) { d["steps"] = Json::array(); }, {"steps", "at least one step"}},
      {"solution_time_order", "solution", [](Json& d) { d["steps"][1]["time"] = 0.0; }, {"steps[1].time", "times must increase"}},
      // System.
      {"system_negative_k", "system", [](Json& d) { d["materials"][0]["k"] = -1; }, {"materials[0] (material \"tissue\").k", "must be > 0"}},
      {"system_zero_k", "system", [](Json& d) { d["materials"][0]["k"] = 0; }, {"material \"tissue\"", "conductivity"}},
      {"system_k_not_spd", "system", [](Json& d) { d["materials"][1]["k"] = Json::parse("[[1,2],[2,1]]"); },
       {"material \"fibre\"", "positive definite"}},
      {"system_k_not_symmetric", "system", [](Json& d) { d["materials"][1]["k"] = Json::parse("[[1,0.5],[0.4,1]]"); },
       {"material \"fibre\"", "symmetric"}},
      {"system_k_bad_shape", "system", [](Json& d) { d["materials"][1]["k"] = Json::parse("[1,2,3]"); }, {"material \"fibre\"", "2x2"}},
      {"system_k_null", "system", [](Json& d) { d["materials"][0]["k"] = nullptr; }, {"material \"tissue\"", "2x2"}},
      {"system_negative_omega", "system", [](Json& d) { d["materials"][0]["omega"] = -1; }, {"material \"tissue\").omega", ">= 0"}},
      {"system_duplicate_material", "system", [](Json& d) { d["materials"][1]["id"] = 1; }, {"materials[1]", "appears twice"}},
      {"system_unknown_group", "system", [](Json& d) { d["boundary_conditions"][0]["group"] = 9; },
       {"boundary_conditions[0].group", "boundary group 9 is not listed"}},
      {"system_bc_group_name", "system", [](Json& d) { d["boundary_conditions"][0]["group_name"] = "core"; },
       {"boundary_conditions[0].group_name", "'core', but group 1 is 'skin' in \"groups\""}},
      {"system_bad_bc_type", "system", [](Json& d) { d["boundary_conditions"][1]["type"] = "cauchy"; },
       {"boundary_conditions[1].type", "boundary condition: unknown type 'cauchy'"}},
      {"system_bad_source_type", "system", [](Json& d) { d["sources"][0]["type"] = "ring"; },
       {"sources[0].type", "source: unknown type 'ring' (area, disc or point)"}},
      // The old spelling of the time mode would read as steady: refused, naming the new one.
      {"system_old_transient_key", "system", [](Json& d) { d["time"]["transient"] = true; },
       {"time.transient", "\"mode\": \"transient\""}},
      {"system_bad_time_mode", "system", [](Json& d) { d["time"]["mode"] = "unsteady"; },
       {"time.mode", "time mode 'unsteady' is steady or transient"}},
      {"system_bad_expression", "system", [](Json& d) { d["boundary_conditions"][0]["value"] = "x + z"; },
       {"boundary_conditions[0].value", "invalid expression \"x + z\""}},
      {"system_null_strength", "system", [](Json& d) { d["sources"][0]["strength"] = nullptr; },
       {"sources[0].strength", "expected a number or an expression"}},
      {"system_source_material", "system", [](Json& d) { d["sources"][0]["material"] = "bone"; },
       {"sources[0].material", "\"bone\" is not listed"}},
      {"system_disc_radius", "system", [](Json& d) { d["sources"][1]["radius"] = -0.1; }, {"sources[1].radius", "must be > 0"}},
      {"system_missing_materials", "system", [](Json& d) { d.erase("materials"); }, {"missing required key \"materials\""}},
      {"system_theta", "system", [](Json& d) { d["time"]["theta"] = 1.5; }, {"time.theta", "[0, 1]"}},
      {"system_negative_dt", "system", [](Json& d) { d["time"]["dt"] = -0.01; }, {"time.dt", "must be > 0"}},
      // Geometry.
      {"geometry_segment_range", "geometry", [](Json& d) { d["segments"][2][1] = 100; }, {"segments[2]", "point index 100 out of range (8 points)"}},
      {"geometry_spacing_length", "geometry", [](Json& d) { d["spacing"].erase(0); }, {"spacing", "has 7 entries, expected 8"}},
      {"geometry_negative_h0", "geometry", [](Json& d) { d["h0"] = -0.1; }, {"h0", "must be finite and > 0"}},
      {"geometry_negative_spacing", "geometry", [](Json& d) { d["spacing"][5] = -1; }, {"spacing[5]", "must be finite and > 0"}},
      {"geometry_unknown_group", "geometry", [](Json& d) { d["segments"][0][2] = 3; }, {"segments[0]", "boundary group 3 is not listed"}},
      {"geometry_missing_points", "geometry", [](Json& d) { d.erase("points"); }, {"missing required key \"points\""}},
      {"geometry_region_without_seed", "geometry", [](Json& d) { d["regions"][0].erase("seed"); }, {"regions[0]", "\"seed\""}},
      {"geometry_material_twice", "geometry", [](Json& d) { d["materials"][1]["id"] = 2; }, {"materials[1]", "id 2 appears twice"}},
      {"geometry_material_name_twice", "geometry", [](Json& d) { d["materials"][1]["name"] = "steel"; }, {"materials[1]", "'steel' appears twice"}},
      {"geometry_material_unlisted", "geometry", [](Json& d) { d["regions"][0]["material"] = "gold"; }, {"regions[0].material", "'gold' is not listed in \"materials\""}},
      {"geometry_default_material_unlisted", "geometry", [](Json& d) { d["default_material"] = "vacuum"; }, {"default_material", "'vacuum' is not listed"}},
      {"geometry_fixed_point_range", "geometry", [](Json& d) { d["fixed_points"][0] = 8; }, {"fixed_points[0]", "out of range"}},
      // Boundary.
      {"boundary_negative_spacing", "boundary", [](Json& d) { d["loops"][0]["spacing"][1] = -1; }, {"loops[0].spacing[1]", "must be finite and > 0"}},
      {"boundary_negative_h0", "boundary", [](Json& d) { d["h0"] = -1; }, {"h0", "> 0"}},
      {"boundary_outer_ccw", "boundary",
       [](Json& d) {
         auto& loop = d["loops"][0];
         std::reverse(loop["points"].begin(), loop["points"].end());
         std::reverse(loop["point_ids"].begin(), loop["point_ids"].end());
       },
       {"loops[0]", "outer loop must be clockwise"}},
      {"boundary_hole_cw", "boundary",
       [](Json& d) { std::reverse(d["loops"][1]["points"].begin(), d["loops"][1]["points"].end()); },
       {"loops[1]", "hole loop must be counter-clockwise"}},
      {"boundary_unknown_group", "boundary", [](Json& d) { d["loops"][1]["groups"][2] = 5; }, {"loops[1].groups[2]", "boundary group 5"}},
      {"boundary_groups_per_segment", "boundary", [](Json& d) { d["loops"][0]["groups"].erase(0); }, {"loops[0].groups", "one group per segment"}},
      {"boundary_slit_groups", "boundary", [](Json& d) { d["slits"][0]["groups"].push_back(2); }, {"slits[0].groups", "expected 2"}},
      {"boundary_missing_h0", "boundary", [](Json& d) { d.erase("h0"); }, {"missing required key \"h0\""}},
      {"boundary_two_outer", "boundary", [](Json& d) { d["loops"][1]["outer"] = true; }, {"loops[1].outer"}},
      {"boundary_null_point", "boundary", [](Json& d) { d["loops"][1]["points"][0][1] = nullptr; }, {"loops[1].points[0][1]", "got null"}},
      // Region mesh.
      {"region_mesh_no_boundary_edges", "region-mesh", [](Json& d) { d["boundary_edges"] = Json::array(); },
       {"boundary_edges", "border edge (0, 1)", "is not listed"}},
      {"region_mesh_duplicate_triangle", "region-mesh", [](Json& d) { d["triangles"].push_back(d["triangles"][0]); },
       {"triangles[4]", "repeats triangles[0]"}},
      {"region_mesh_origin", "region-mesh", [](Json& d) { d["origin"][4] = 7; }, {"origin[4]", "node origin 7"}},
      {"region_mesh_triangle_range", "region-mesh", [](Json& d) { d["triangles"][3][0] = 5; }, {"triangles[3]", "node index 5 out of range (5 nodes)"}},
      {"region_mesh_layer_length", "region-mesh", [](Json& d) { d["layer"].push_back(2); }, {"layer", "has 6 entries, expected 5"}},
      {"region_mesh_missing_material", "region-mesh", [](Json& d) { d.erase("material"); }, {"missing required key \"material\""}},
  };
  return all;
}

class ReaderRejects : public ::testing::TestWithParam<RejectionCase> {};

TEST_P(ReaderRejects, NamingFileAndEntity) {
  const RejectionCase& c = GetParam();
  const std::string dir = scratch_dir("formats_reject_" + c.label);
  const std::string good = dir + "/good.json";
  write_sample(c.kind, good);
  Json doc = read_json_file(good);
  c.break_it(doc);
  const std::string bad = dir + "/" + c.label + ".json";
  write_json_text(bad, doc);
  try {
    read_with(c.kind, bad);
    FAIL() << c.label << ": the reader accepted the broken file";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(bad), std::string::npos) << "the message does not name the file: " << message;
    for (const auto& part : c.expected) EXPECT_NE(message.find(part), std::string::npos) << "missing \"" << part << "\" in: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, ReaderRejects, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<RejectionCase>& info) { return info.param.label; });

void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    FAIL() << "no error";
  } catch (const InputError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "missing \"" << p << "\" in: " << e.what();
  }
}

TEST(ReaderRejects, InfiniteNumberText) {
  // JSON has no NaN or Infinity; an overflowing literal must not sneak an infinity in.
  const std::string path = scratch_dir("formats_reject_inf") + "/density.json";
  {
    std::ofstream out(path);
    out << R"({"format":"offsetmesh-density","version":1,"nodes":[[0,0],[1,0],[0,1e999]],"triangles":[[0,1,2]],"h":[1,1,1]})";
  }
  expect_input_error([&] { read_density_file(path); }, {path});
}

TEST(ReaderRejects, SyntaxErrorNamesLine) {
  const std::string path = scratch_dir("formats_reject_syntax") + "/grid.json";
  {
    std::ofstream out(path);
    out << "{\"format\": \"offsetmesh-grid\",\n \"version\": 1,\n \"nodes\": [[0, 0],, ]}";
  }
  expect_input_error([&] { read_grid_file(path); }, {path + ":3:"});
}

TEST(ReaderRejects, MissingFile) {
  expect_input_error([] { read_grid_file("/nonexistent/grid.json"); }, {"/nonexistent/grid.json", "cannot open"});
}

TEST(WriterRefuses, InvalidDataLeavesNoFile) {
  const std::string dir = scratch_dir("formats_atomic_refuse");
  const std::string path = dir + "/grid.json";
  Grid g = sample_grid();
  g.nodes[3].x = std::nan("");
  expect_input_error([&] { write_grid_file(path, g); }, {path, "not written", "nodes[3]", "not finite"});
  DensityField d = sample_density();
  d.h[2] = -1;
  expect_input_error([&] { write_density_file(dir + "/density.json", d); }, {"density.json", "h[2]"});
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a refused write left a file behind";
}

TEST(WriterRefuses, ExpressionMarkedConstant) {
  SystemFile s = sample_system();
  s.sources[0].strength = {"1e5 * x", true, 0};  // is_constant left at its default
  const std::string path = scratch_dir("formats_refuse_expr") + "/system.json";
  expect_input_error([&] { write_system_file(path, s); }, {path, "sources[0].strength", "is_constant"});
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(WriterRefuses, FailedWriteKeepsPreviousFileAndLeavesNoTemporary) {
  const std::string dir = scratch_dir("formats_atomic_keep");
  const std::string path = dir + "/solution.json";
  write_solution_file(path, sample_solution());
  const auto before = std::filesystem::file_size(path);
  Solution broken = sample_solution();
  broken.steps[1].T.pop_back();
  expect_input_error([&] { write_solution_file(path, broken); }, {path, "steps[1].T"});
  EXPECT_EQ(std::filesystem::file_size(path), before);
  EXPECT_NO_THROW(read_solution_file(path));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u) << "a temporary file was left beside " << path;
}

TEST(WriterRefuses, UnwritableFolder) {
  // A folder that cannot be created: the error names the path, no partial file anywhere.
  const std::string dir = scratch_dir("formats_atomic_unwritable");
  { std::ofstream(dir + "/not-a-folder") << "x"; }
  EXPECT_ANY_THROW(write_grid_file(dir + "/not-a-folder/grid.json", sample_grid()));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace offsetmesh::test
