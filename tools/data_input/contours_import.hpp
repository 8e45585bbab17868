// Import of the polygon-archive contours JSON: an array of contours, each an array of [x, y]; the
// first contour is the outer boundary, the others are holes. Coordinates are pixels with y pointing
// down; the import maps (x, y) to (x, -y) so the shape stands upright, detects each contour's
// orientation from its signed area (never assumes it) and normalises it (outer counter-clockwise,
// holes clockwise), and drops a repeated closing vertex and repeated consecutive vertices.
#pragma once

#include <string>

#include "formats/system_file.hpp"
#include "libcommon/json_file.hpp"
#include "tools/data_input/boundary_model.hpp"

namespace offsetmesh::data_input {

struct ContoursImport {
  BoundaryModel model;
  SystemFile system;
  std::vector<bool> reversed;  // per contour: its orientation was flipped during normalisation
};

ContoursImport import_contours(const std::string& path, const Json& document);

}  // namespace offsetmesh::data_input
