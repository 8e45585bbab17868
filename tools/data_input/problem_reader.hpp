// The native problem file (formats/problem.md, formats/schemas/problem.schema.json): entities
// (rectangle, circle, polyline, arc, B-spline), loops chained from them, boundary groups, material
// regions, holes, materials, boundary conditions, sources, time settings, an exact solution and
// mesh parameters. Read into a BoundaryModel for discretisation and a SystemFile for the solver.
#pragma once

#include <optional>
#include <string>

#include "formats/system_file.hpp"
#include "libcommon/json_file.hpp"
#include "tools/data_input/boundary_model.hpp"

namespace offsetmesh::data_input {

// Entity ends closer than chain_tolerance_rel * (largest extent of the entities) are one point.
constexpr double chain_tolerance_rel = 1e-7;

struct ProblemImport {
  BoundaryModel model;
  SystemFile system;
  std::optional<Json> mesh;  // the problem's "mesh" object, passed through unchanged
};

// Throws InputError naming the file, the entity and, for geometry, the coordinates.
ProblemImport read_problem(const std::string& path, const Json& document);

// Checks a muparser expression of x, y, t; returns the ScalarExpr (constant when it uses no
// variable). `where` names the entity for the error message.
ScalarExpr parse_scalar(const JsonCursor& value);

}  // namespace offsetmesh::data_input
