// Import of the paths of an SVG drawing (as Inkscape writes it): path data M/L/H/V/C/S/Q/T/A/Z,
// absolute and relative; transforms on groups and paths (translate, scale, rotate, matrix, skewX/Y);
// every curve is evaluated exactly (elliptical arcs and Beziers through their transforms). SVG's y
// axis points down: the import maps (x, y) to (x, -y). The fill rule (fill-rule attribute or style,
// of the first path that sets one; SVG's default nonzero otherwise) decides which nested loops are
// material and which are holes. Every subpath must be closed.
#pragma once

#include <string>

#include "tools/data_input/imported_loops.hpp"

namespace offsetmesh::data_input {

// Subpath ends closer than this fraction of the drawing's extent are one vertex.
constexpr double svg_relative_tolerance = 1e-7;

LoopImport import_svg(const std::string& path, const std::string& text);

}  // namespace offsetmesh::data_input
