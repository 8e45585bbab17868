// The contour display of the paper's Module 6, headless: contours.png (the mesh, its materials
// shaded, temperature isolines at a chosen interval) and density.png (the new target edge length,
// filled, on the current grid). Drawn with libcommon/mesh_picture.hpp, written atomically.
#pragma once

#include <string>
#include <vector>

#include "formats/grid_file.hpp"

namespace offsetmesh::assess {

// Image width of both pictures; the height follows the domain's aspect ratio.
inline constexpr int picture_width_px = 1200;
// Mesh edges under the isolines are drawn thinner than mesh.png's so the 1 px isolines stand out.
inline constexpr double contour_mesh_edge_width_px = 0.3;

// T: #nodes; interval > 0, the temperature step between isolines.
void draw_contours_png(const std::string& path, const Grid& grid, const std::vector<double>& T, double interval,
                       const std::string& title);

// h: #nodes, the target edge length written to density.json, coloured by log10 h.
void draw_density_png(const std::string& path, const Grid& grid, const std::vector<double>& h,
                      const std::string& title);

}  // namespace offsetmesh::assess
