// Import of a Gmsh 1D mesh (`gmsh -1 shape.geo`, MSH 2.2 or 4.1 ASCII) as boundary input: the
// 2-node (and 3-node, ends only) line elements are the boundary segments, chained into closed loops;
// each line's physical group name becomes its boundary group ("group-TAG" for an unnamed physical
// group, "outer"/"holes" by nesting when the file has none). Nesting is even-odd.
#pragma once

#include <string>

#include "tools/data_input/imported_loops.hpp"

namespace offsetmesh::data_input {

// Line ends closer than this fraction of the bounding-box diagonal are one vertex.
constexpr double gmsh_relative_tolerance = 1e-9;

LoopImport import_gmsh(const std::string& path, const std::string& text);

}  // namespace offsetmesh::data_input
