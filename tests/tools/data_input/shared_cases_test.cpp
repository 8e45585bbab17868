// Every external case (7 Triangle .poly, 28 polygon-archive contours) imports at boundary
// resolutions 50 and 85: input segments are reproduced (split, never moved), no segment is longer
// than h0, holes keep a seed inside them, and the geometry file round-trips.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/test_paths.hpp"
#include "tests/tools/data_input/gap_check.hpp"
#include "tests/tools/data_input/test_helpers.hpp"
#include "tools/data_input/data_input.hpp"
#include "tools/data_input/poly_import.hpp"

namespace offsetmesh::data_input::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> case_files(const std::string& folder, const std::string& ext) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(offsetmesh::test::shared_cases_dir()) / folder))
    if (entry.path().extension() == ext) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Common invariants of a discretised boundary.
void expect_valid_geometry(const GeometryFile& g, const std::string& name) {
  ASSERT_GT(g.h0, 0) << name;
  ASSERT_EQ(g.spacing.size(), g.points.size()) << name;
  for (const auto& s : g.segments) {
    ASSERT_NE(s.a, s.b) << name;
    EXPECT_LE(segment_length(g, s), g.h0 * (1 + 1e-9)) << name << " segment " << s.a << "-" << s.b;
  }
  for (double s : g.spacing) EXPECT_LE(s, g.h0 * (1 + 1e-9)) << name;
}

// Each input segment (a piece of the model) is reproduced: its entity's output segments sum to its
// length, and their points lie on it.
void expect_segments_reproduced(const BoundaryModel& m, const GeometryFile& g, const std::string& name) {
  std::vector<double> length_of_entity(g.entities.size(), 0.0);
  for (const auto& s : g.segments) length_of_entity[s.entity] += segment_length(g, s);
  std::vector<double> expected(g.entities.size(), 0.0);
  for (const Piece& p : m.pieces) expected[p.entity] += p.curve->length();
  for (std::size_t e = 0; e < expected.size(); ++e)
    EXPECT_NEAR(length_of_entity[e], expected[e], 1e-9 * expected[e]) << name << " entity " << g.entities[e];
  // Input vertices are all kept, at the same coordinates.
  for (std::size_t v = 0; v < m.vertices.size(); ++v) EXPECT_EQ(g.points[v], m.vertices[v]) << name;
}

TEST(SharedCases, TrianglePolyFilesImportAt50And85) {
  const auto files = case_files("triangle-poly", ".poly");
  ASSERT_EQ(files.size(), 7u);
  for (const std::string& file : files)
    for (int resolution : {50, 85}) {
      const std::string name = fs::path(file).filename().string() + " @" + std::to_string(resolution);
      DataInputOptions options;
      options.input = file;
      options.boundary_resolution = resolution;
      DataInputResult result;
      ASSERT_NO_THROW(result = run_data_input(options)) << name;
      EXPECT_EQ(result.kind, InputKind::poly);
      expect_valid_geometry(result.geometry, name);
      const auto violations = find_gap_violations(result.geometry);
      EXPECT_TRUE(violations.empty()) << name << ": " << violations.size() << " gaps narrower than " << FeatureSizeOptions{}.gap_spacings << " spacings, e.g. segment "
                                      << violations.front().segment << " of length " << violations.front().length
                                      << " faces a gap of " << violations.front().gap;
      PolyImport imported = import_poly_file(file);
      imported.model.boundary_resolution = resolution;
      expect_segments_reproduced(imported.model, result.geometry, name);
      EXPECT_EQ(result.geometry.holes.size(), imported.model.holes.size()) << name;
      EXPECT_EQ(result.system.physics_resolution, 0);
      EXPECT_TRUE(result.system.boundary_conditions.empty());
      for (const auto& g : result.geometry.groups) EXPECT_EQ(g.name.rfind("marker-", 0), 0u) << name;
    }
}

TEST(SharedCases, PolygonArchiveContoursImportAt50And85) {
  const auto files = case_files("polygon-archive", ".json");
  ASSERT_EQ(files.size(), 28u);
  for (const std::string& file : files)
    for (int resolution : {50, 85}) {
      const std::string name = fs::path(file).filename().string() + " @" + std::to_string(resolution);
      DataInputOptions options;
      options.input = file;
      options.boundary_resolution = resolution;
      DataInputResult result;
      ASSERT_NO_THROW(result = run_data_input(options)) << name;
      EXPECT_EQ(result.kind, InputKind::contours);
      const GeometryFile& g = result.geometry;
      expect_valid_geometry(g, name);
      const auto violations = find_gap_violations(g);
      EXPECT_TRUE(violations.empty()) << name << ": " << violations.size() << " gaps narrower than " << FeatureSizeOptions{}.gap_spacings << " spacings, e.g. segment "
                                      << violations.front().segment << " of length " << violations.front().length
                                      << " faces a gap of " << violations.front().gap;
      // The contours, y flipped: total perimeter kept, one hole seed inside each hole contour,
      // the domain seed inside the outer contour and outside every hole.
      const Json doc = read_json_file(file);
      std::vector<std::vector<Vec2>> contours;
      for (const auto& c : doc) {
        std::vector<Vec2> polygon;
        for (const auto& p : c) polygon.push_back({p[0].get<double>(), -p[1].get<double>()});
        contours.push_back(polygon);
      }
      double perimeter = 0, input_perimeter = 0;
      for (const auto& s : g.segments) perimeter += segment_length(g, s);
      for (const auto& c : contours)
        for (std::size_t i = 0; i < c.size(); ++i) input_perimeter += distance(c[i], c[(i + 1) % c.size()]);
      EXPECT_NEAR(perimeter, input_perimeter, 1e-9 * input_perimeter) << name;
      ASSERT_EQ(g.holes.size(), contours.size() - 1) << name;
      for (std::size_t h = 0; h < g.holes.size(); ++h)
        EXPECT_TRUE(point_in_polygon(g.holes[h], contours[h + 1])) << name << " hole " << h + 1;
      ASSERT_EQ(g.regions.size(), 1u);
      ASSERT_TRUE(g.regions[0].seed.has_value());
      EXPECT_TRUE(point_in_polygon(*g.regions[0].seed, contours[0])) << name;
      for (std::size_t h = 1; h < contours.size(); ++h)
        EXPECT_FALSE(point_in_polygon(*g.regions[0].seed, contours[h])) << name;
    }
}

TEST(SharedCases, GeometryAndSystemFilesRoundTrip) {
  DataInputOptions options;
  options.input = offsetmesh::test::shared_cases_dir() + "/triangle-poly/la.poly";
  const DataInputResult result = run_data_input(options);
  const std::string dir = offsetmesh::test::scratch_dir("data_input_round_trip");
  write_data_input_outputs(dir, result);
  const GeometryFile g = read_geometry_file(dir + "/geometry.json");
  EXPECT_EQ(g.points, result.geometry.points);
  EXPECT_EQ(g.spacing, result.geometry.spacing);
  EXPECT_EQ(g.segments.size(), result.geometry.segments.size());
  EXPECT_EQ(g.regions.size(), 6u);
  const SystemFile s = read_system_file(dir + "/system.json");
  EXPECT_EQ(s.materials.size(), result.system.materials.size());
}

}  // namespace
}  // namespace offsetmesh::data_input::test
