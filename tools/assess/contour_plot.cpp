#include "tools/assess/contour_plot.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "libcommon/error.hpp"
#ifndef OFFSETMESH_ASSESS_NO_PICTURES
#include "libcommon/mesh_picture.hpp"
#else
#include "libcommon/log.hpp"
#endif

namespace offsetmesh::assess {

#ifndef OFFSETMESH_ASSESS_NO_PICTURES

namespace {

std::vector<std::pair<int, int>> boundary_pairs(const Grid& grid) {
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(grid.boundary_edges.size());
  for (const GroupedEdge& e : grid.boundary_edges) pairs.emplace_back(e.a, e.b);
  return pairs;
}

MeshDrawing drawing_of(const Grid& grid, const std::vector<std::pair<int, int>>& boundary,
                       const std::vector<double>& values) {
  MeshDrawing drawing;
  drawing.nodes = grid.nodes;
  drawing.triangles = grid.triangles;
  if (grid.triangle_material.size() == grid.triangles.size()) drawing.triangle_material = grid.triangle_material;
  drawing.boundary_edges = boundary;
  drawing.nodal_scalar = values;
  return drawing;
}

}  // namespace

void draw_contours_png(const std::string& path, const Grid& grid, const std::vector<double>& T, double interval,
                       const std::string& title) {
  require(interval > 0, path + ": the contour interval must be > 0 (got " + std::to_string(interval) + ")");
  const auto boundary = boundary_pairs(grid);
  PictureOptions options;
  options.width_px = picture_width_px;
  options.title = title;
  options.fill_scalar = false;  // materials shaded underneath, isolines on top
  options.colour_bar = false;
  options.edge_width_px = contour_mesh_edge_width_px;
  options.isoline_interval = interval;
  draw_mesh_png(path, drawing_of(grid, boundary, T), options);
}

void draw_density_png(const std::string& path, const Grid& grid, const std::vector<double>& h,
                      const std::string& title) {
  const auto boundary = boundary_pairs(grid);
  PictureOptions options;
  options.width_px = picture_width_px;
  options.title = title;
  options.fill_scalar = true;
  options.colour_bar = true;
  // Sizes span decades (a singular corner against a flat interior): colour by log10 h.
  std::vector<double> log_h(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) log_h[i] = std::log10(std::max(h[i], 1e-300));
  draw_mesh_png(path, drawing_of(grid, boundary, log_h), options);
}

#else
void draw_contours_png(const std::string& path, const Grid&, const std::vector<double>&, double, const std::string&) {
  log_warning("built without libcommon/mesh_picture: " + path + " not drawn");
}
void draw_density_png(const std::string& path, const Grid&, const std::vector<double>&, const std::string&) {
  log_warning("built without libcommon/mesh_picture: " + path + " not drawn");
}
#endif

}  // namespace offsetmesh::assess
