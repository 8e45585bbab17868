// The physics dialect: the keys a boundary condition's values, a source and the time settings are
// spelled with, the same in the problem file (data_input, formats/problem.md, where the dialect is
// described) and in the system file (fem2d, assess, formats/system.md). Each file adds its own
// layout around them (the problem names materials and groups; the system file numbers them) and
// its own checks; these readers read only the shared keys.
#pragma once

#include <string>

#include "formats/system_file.hpp"
#include "libcommon/json_file.hpp"

namespace offsetmesh::physics_json {

// Reads a scalar (a number or an expression of x, y, t): the problem folds a constant expression
// to its value, the system file keeps the JSON type.
using ScalarReader = ScalarExpr (*)(const JsonCursor&);

// "type" and its values: dirichlet "T" (or "value"), neumann "q" (or "value"), robin "h" and
// "Tamb". `label` names the condition in the message for an unknown type.
void read_bc_values(const JsonCursor& b, const std::string& label, ScalarReader scalar, BoundaryCondition& bc);

// "type", "strength" and the type's keys: area "material" (optional), disc "center" and "radius",
// point "at" (or "center"). `label` names the source in the message for an unknown type.
void read_source_values(const JsonCursor& s, const std::string& label, ScalarReader scalar, Source& src);

// The time object: "mode" ("steady" or "transient"), "theta", "dt" or "fourier", "steps" or
// "end_time", "initial", "initial_solution", "output_every", checked as formats/problem.md says.
TimeSettings read_time(const JsonCursor& t, ScalarReader scalar);

// The time object as the readers above read it.
Json time_json(const TimeSettings& t, Json (*scalar_json)(const ScalarExpr&));

}  // namespace offsetmesh::physics_json
