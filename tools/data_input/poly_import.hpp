// Import of Triangle's .poly files (and the .node file a .poly with an empty vertex section names),
// with the meaning `triangle -p` gives them: segments with boundary markers become boundary groups
// "marker-<m>", holes become hole seeds, regional attributes become regions of material "attr-<a>"
// with seeds, regional area constraints a maximum edge length sqrt(4 area / sqrt(3)) (the edge of
// the equilateral triangle of that area), and vertices on no segment become fixed mesh nodes.
#pragma once

#include <string>

#include "formats/system_file.hpp"
#include "tools/data_input/boundary_model.hpp"

namespace offsetmesh::data_input {

struct PolyImport {
  BoundaryModel model;
  SystemFile system;
};

// Reads `path`; `text` is its content (so tests can parse strings). Throws InputError naming the
// file, the line and the entity.
PolyImport import_poly(const std::string& path, const std::string& text);
PolyImport import_poly_file(const std::string& path);

}  // namespace offsetmesh::data_input
