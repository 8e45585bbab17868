// P1 fields on a grid: element areas, node-to-element adjacency, the unique edges and the
// per-element temperature change; the element and recovered gradients are formats/p1_gradients.hpp.
// What every criterion of assess shares.
#pragma once

#include <vector>

#include "formats/grid_file.hpp"
#include "formats/p1_gradients.hpp"
#include "libcommon/geometry.hpp"

namespace offsetmesh::assess {

// Node -> incident triangles, in compressed-row form: triangles of node i are
// triangle[offset[i] .. offset[i+1]).
struct NodeTriangles {
  std::vector<int> offset;    // #nodes + 1
  std::vector<int> triangle;  // 3 * #triangles
};

NodeTriangles node_triangles(const Grid& grid);

// Unique undirected edges (a < b), each once.
std::vector<std::array<int, 2>> unique_edges(const Grid& grid);

// Area of each triangle (> 0 for counter-clockwise), #triangles.
std::vector<double> triangle_areas(const Grid& grid);

// Temperature change across each triangle: max - min of its three nodal values, #triangles.
std::vector<double> element_value_change(const Grid& grid, const std::vector<double>& T);

// Mesh size of a triangle as a target edge length: the edge of the equilateral triangle with the
// same area, sqrt(4 |K| / sqrt(3)). Mesh generators aim their edges at this length.
double equilateral_edge_for_area(double area);

// Lumped (P1 mass-lumped) area of each node: one third of the area of each incident triangle.
std::vector<double> lumped_node_areas(const Grid& grid, const std::vector<double>& areas);

// The largest extent of the grid's bounding box (length unit of the grid).
double grid_extent(const Grid& grid);

}  // namespace offsetmesh::assess
