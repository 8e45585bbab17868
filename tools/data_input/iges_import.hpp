// Import of an IGES file through OpenCASCADE: every edge of the model (lines, circular arcs, conics,
// rational B-splines, composite curves; free wires or the boundaries of trimmed planar faces) is
// taken as a boundary curve, evaluated exactly by OCCT; the curves are chained into closed loops by
// endpoint matching, and the loops' nesting (even-odd) decides the material and the holes. The
// geometry must lie in a plane z = const; open chains and non-planar curves are InputErrors naming
// the edge.
#pragma once

#include <string>

#include "tools/data_input/imported_loops.hpp"

namespace offsetmesh::data_input {

// Ends closer than this fraction of the model's bounding-box diagonal are one vertex, and a curve
// whose z strays more than this fraction from the first curve's plane is not planar.
constexpr double iges_relative_tolerance = 1e-6;

LoopImport import_iges(const std::string& path);

}  // namespace offsetmesh::data_input
