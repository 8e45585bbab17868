// The data_input stage: reads a problem (native JSON, Triangle .poly, or polygon-archive contours
// JSON), discretises its boundary at the boundary resolution with local feature-size reduction, and
// produces the geometry file and the system file.
#pragma once

#include <optional>
#include <string>

#include "formats/geometry_file.hpp"
#include "formats/system_file.hpp"
#include "libcommon/json_file.hpp"
#include "tools/data_input/curve_discretisation.hpp"

namespace offsetmesh::data_input {

enum class InputKind { problem, poly, contours, iges, svg, gmsh };

// The coordinate range the stages compute in: |x|, |y| at most max_coordinate_magnitude and a
// domain extent of at least min_domain_extent and at least min_relative_extent times the largest
// |coordinate|. Beyond it, products of four coordinates (circumcircles, areas squared) overflow or
// underflow and the digits of the points are lost; 1e+-30 leaves a factor 1e30 of headroom below
// what was seen to fail (1e+-100 to 1e+-150; docs/tools/data_input.md, "Coordinate range").
inline constexpr double max_coordinate_magnitude = 1e30;
inline constexpr double min_domain_extent = 1e-30;
inline constexpr double min_relative_extent = 1e-9;

// Throws InputError naming the input file and the entity when the model's coordinates leave that
// range, and saying to rescale.
void check_coordinate_range(const BoundaryModel& model, const std::string& input);

struct DataInputOptions {
  std::string input;
  std::optional<int> boundary_resolution;  // overrides the problem's
  std::optional<int> physics_resolution;   // overrides the problem's
  bool convex_hull = false;                // --convex-hull: Triangle's -c
  DiscretisationOptions discretisation;
};

struct DataInputResult {
  InputKind kind = InputKind::problem;
  GeometryFile geometry;
  SystemFile system;
  std::optional<Json> mesh;  // the problem's "mesh" parameters, when it has them
  DiscretisationReport report;
};

// .poly, .igs/.iges, .svg, .msh by extension; otherwise JSON: an array is a contours file, an object a problem.
InputKind detect_input_kind(const std::string& path, const std::string& text);

DataInputResult run_data_input(const DataInputOptions& options);

// Writes DIR/geometry.json, DIR/system.json (and DIR/mesh.json when the problem has mesh parameters).
void write_data_input_outputs(const std::string& dir, const DataInputResult& result);

}  // namespace offsetmesh::data_input
