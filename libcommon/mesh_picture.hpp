// Headless pictures of triangle meshes (cairo, PNG): the mesh edges, materials shaded by id, an
// optional nodal scalar field drawn as filled colour and isolines, boundary edges emphasised, and
// a title. post_process draws mesh.png with it; assess draws contours.png and density.png.
//
// The picture keeps the mesh's aspect ratio: the image is width_px wide and as tall as the mesh's
// bounding box demands (clamped to max_height_px), with y pointing up as in the mesh.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "libcommon/geometry.hpp"

namespace offsetmesh {

// What to draw. Spans point into the caller's arrays; nothing is copied.
struct MeshDrawing {
  std::span<const Vec2> nodes;                       // #nodes
  std::span<const std::array<int, 3>> triangles;     // #triangles, node indices
  std::span<const int> triangle_material;            // #triangles material ids, or empty (one shade)
  std::span<const std::pair<int, int>> boundary_edges;  // emphasised edges (node index pairs), may be empty
  std::span<const double> nodal_scalar;              // #nodes values, or empty (no field)
};

struct PictureOptions {
  int width_px = 1200;                 // image width; height follows the mesh's aspect ratio
  int max_height_px = 2400;            // tall meshes are scaled down to fit this height
  double margin_fraction = 0.04;       // blank margin around the mesh, fraction of the width
  std::string title;                   // drawn at the top when not empty
  bool draw_edges = true;              // thin triangle edges
  double edge_width_px = 0.6;          // edges thin out further when the mesh is dense (see .cpp)
  double boundary_width_px = 2.0;      // emphasised boundary and interface edges
  bool fill_scalar = true;             // with a nodal scalar: fill triangles by the value (colour map)
  std::optional<double> isoline_interval;  // with a nodal scalar: isolines at multiples of this value
  bool colour_bar = true;              // with a filled scalar: a colour bar with min and max
  // Meshes of more triangles than this are filled and their edges inked straight into the image's
  // pixels (a pixel takes the colour of the triangle holding its centre, as cairo's fill without
  // antialiasing does) instead of through cairo paths: a million triangles, most far below a
  // pixel, in tens of milliseconds instead of a second. Smaller meshes keep cairo's antialiased
  // fill and strokes.
  std::size_t raster_above_triangles = 200000;
};

// Colour of a material id (a fixed, distinguishable pastel palette, cycling), r,g,b in [0,1].
std::array<double, 3> material_colour(int material_id);

// Colour map for t in [0,1] (blue - cyan - yellow - red, perceptually ordered enough for contours).
std::array<double, 3> scalar_colour(double t);

// Draws the mesh into a PNG file, written atomically. Throws InputError when the drawing is
// inconsistent (index out of range, array sizes that do not match) naming `path`.
void draw_mesh_png(const std::string& path, const MeshDrawing& drawing, const PictureOptions& options = {});

// Same picture, returned as PNG bytes (for tests and for callers that bundle pictures).
std::string render_mesh_png(const MeshDrawing& drawing, const PictureOptions& options = {},
                            const std::string& name_for_errors = "picture");

}  // namespace offsetmesh
