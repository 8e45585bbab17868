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

// Throws InputError naming the input file and the entity when the model's coordinates leave the
// range the stages compute in (libcommon/coordinate_range.hpp), and saying to rescale.
void check_coordinate_range(const BoundaryModel& model, const std::string& input);

struct DataInputOptions {
  std::string input;
  std::optional<int> boundary_resolution;  // overrides the problem's
  std::optional<int> physics_resolution;   // overrides the problem's
  bool convex_hull = false;                // --convex-hull: Triangle's -c
  DiscretisationOptions discretisation;
  // --density: the density mesh's interior nodes; those on a piece (an interface, an internal
  // curve) join discretisation.spacing_samples (boundary_resampling.hpp).
  std::vector<std::pair<Vec2, double>> density_interior_nodes;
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
