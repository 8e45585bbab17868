#include "libcommon/mesh_picture.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <sstream>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"

namespace offsetmesh {
namespace {

// Title band height and colour-bar geometry, in pixels.
constexpr double title_band_px = 36.0;
constexpr double colour_bar_band_px = 56.0;
// Below this many pixels of mean edge length the triangle edges would blacken the picture, so the
// edge width scales down with it (never below min_edge_width_px).
constexpr double dense_mesh_edge_px = 6.0;
constexpr double min_edge_width_px = 0.15;
// At most this many isolines; a smaller interval than that is widened (a picture of solid ink
// helps nobody).
constexpr int max_isolines = 200;
// Colour bands of a filled scalar field: enough that the bands read as a continuous field.
constexpr int scalar_fill_levels = 96;
// Edges shorter than this on the picture are not drawn one by one: the mesh would be solid ink.
constexpr double invisible_edge_px = 0.75;
// Triangles per cairo path when filling.
constexpr std::size_t fill_batch = 200000;

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

void validate(const MeshDrawing& d, const std::string& name) {
  const auto n = static_cast<long>(d.nodes.size());
  for (std::size_t t = 0; t < d.triangles.size(); ++t)
    for (int v : d.triangles[t])
      if (v < 0 || v >= n)
        throw InputError(name + ": triangle " + std::to_string(t) + " refers to node " + std::to_string(v) +
                         " but the mesh has " + std::to_string(n) + " nodes");
  if (!d.triangle_material.empty() && d.triangle_material.size() != d.triangles.size())
    throw InputError(name + ": " + std::to_string(d.triangle_material.size()) + " material ids for " +
                     std::to_string(d.triangles.size()) + " triangles");
  if (!d.nodal_scalar.empty() && d.nodal_scalar.size() != d.nodes.size())
    throw InputError(name + ": " + std::to_string(d.nodal_scalar.size()) + " scalar values for " +
                     std::to_string(d.nodes.size()) + " nodes");
  for (std::size_t e = 0; e < d.boundary_edges.size(); ++e) {
    const auto [a, b] = d.boundary_edges[e];
    if (a < 0 || a >= n || b < 0 || b >= n)
      throw InputError(name + ": boundary edge " + std::to_string(e) + " refers to a node out of range");
  }
}

// Maps mesh coordinates to image pixels (y flipped so the mesh's y points up).
struct Viewport {
  double scale = 1, x0 = 0, y0 = 0, left = 0, top = 0;
  double px(Vec2 p) const { return left + (p.x - x0) * scale; }
  double py(Vec2 p) const { return top - (p.y - y0) * scale; }
};

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void set_rgb(cairo_t* cr, const std::array<double, 3>& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

void draw_isolines(cairo_t* cr, const MeshDrawing& d, const Viewport& vp, double lo, double hi, double interval) {
  if (!(interval > 0) || !(hi > lo)) return;
  if ((hi - lo) / interval > max_isolines) interval = (hi - lo) / max_isolines;
  const long first = static_cast<long>(std::ceil(lo / interval));
  const long last = static_cast<long>(std::floor(hi / interval));
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  cairo_set_line_width(cr, 1.0);
  std::size_t segments = 0;
  constexpr std::size_t stroke_batch = 20000;  // segments per cairo path
  // One pass over triangles; per triangle only the levels inside its value range (marching triangles).
  for (const auto& tri : d.triangles) {
    const Vec2 p[3] = {d.nodes[tri[0]], d.nodes[tri[1]], d.nodes[tri[2]]};
    const double f[3] = {d.nodal_scalar[tri[0]], d.nodal_scalar[tri[1]], d.nodal_scalar[tri[2]]};
    const double tmin = std::min({f[0], f[1], f[2]}), tmax = std::max({f[0], f[1], f[2]});
    for (long k = std::max(first, static_cast<long>(std::ceil(tmin / interval)));
         k <= std::min(last, static_cast<long>(std::floor(tmax / interval))); ++k) {
      const double level = double(k) * interval;
      Vec2 cut[3];
      int cuts = 0;
      for (int e = 0; e < 3 && cuts < 2; ++e) {
        const int i = e, j = (e + 1) % 3;
        const bool below_i = f[i] < level, below_j = f[j] < level;
        if (below_i == below_j) continue;
        const double s = (level - f[i]) / (f[j] - f[i]);
        cut[cuts++] = p[i] + (p[j] - p[i]) * s;
      }
      if (cuts == 2) {
        cairo_move_to(cr, vp.px(cut[0]), vp.py(cut[0]));
        cairo_line_to(cr, vp.px(cut[1]), vp.py(cut[1]));
        if (++segments % stroke_batch == 0) cairo_stroke(cr);
      }
    }
  }
  cairo_stroke(cr);
}

void draw_colour_bar(cairo_t* cr, double left, double top, double width, double lo, double hi) {
  constexpr int steps = 128;
  constexpr double bar_height_px = 14.0;
  for (int i = 0; i < steps; ++i) {
    set_rgb(cr, scalar_colour((i + 0.5) / steps));
    cairo_rectangle(cr, left + width * i / steps, top, width / steps + 0.5, bar_height_px);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, left, top, width, bar_height_px);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13.0);
  auto label = [&](double value, double x, bool right_align) {
    std::ostringstream s;
    s.precision(4);
    s << value;
    cairo_text_extents_t ext;
    cairo_text_extents(cr, s.str().c_str(), &ext);
    cairo_move_to(cr, right_align ? x - ext.x_advance : x, top + bar_height_px + 16.0);
    cairo_show_text(cr, s.str().c_str());
  };
  label(lo, left, false);
  label(hi, left + width, true);
}

}  // namespace

std::array<double, 3> material_colour(int material_id) {
  // Pastels, so black edges and isolines stay readable on top of them.
  static constexpr std::array<std::array<double, 3>, 10> palette{{
      {0.69, 0.80, 0.93}, {0.99, 0.80, 0.60}, {0.70, 0.89, 0.67}, {0.98, 0.71, 0.72}, {0.80, 0.74, 0.90},
      {0.86, 0.78, 0.68}, {0.97, 0.78, 0.89}, {0.85, 0.85, 0.85}, {0.90, 0.92, 0.62}, {0.64, 0.88, 0.90}}};
  const int n = static_cast<int>(palette.size());
  return palette[static_cast<std::size_t>(((material_id % n) + n) % n)];
}

std::array<double, 3> scalar_colour(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  // Piecewise linear through blue, cyan, yellow, red.
  static constexpr std::array<std::array<double, 3>, 4> stops{{{0.19, 0.21, 0.78}, {0.20, 0.80, 0.85},
                                                               {0.98, 0.90, 0.25}, {0.80, 0.10, 0.10}}};
  const double s = t * 3.0;
  const int i = std::min(2, static_cast<int>(s));
  const double w = s - i;
  return {stops[i][0] * (1 - w) + stops[i + 1][0] * w, stops[i][1] * (1 - w) + stops[i + 1][1] * w,
          stops[i][2] * (1 - w) + stops[i + 1][2] * w};
}

std::string render_mesh_png(const MeshDrawing& d, const PictureOptions& o, const std::string& name) {
  validate(d, name);
  if (o.width_px < 16 || o.width_px > 20000) throw InputError(name + ": picture width must be 16..20000 pixels");
  BoundingBox box;
  for (const auto& t : d.triangles)
    for (int v : t) box.add(d.nodes[v]);
  for (const auto& [a, b] : d.boundary_edges) {
    box.add(d.nodes[a]);
    box.add(d.nodes[b]);
  }
  if (box.empty()) box.add({0, 0}), box.add({1, 1});
  const double extent_x = std::max(box.width(), 1e-300), extent_y = std::max(box.height(), 1e-300);

  const bool has_scalar = !d.nodal_scalar.empty();
  const double margin = o.margin_fraction * o.width_px;
  const double top_band = o.title.empty() ? 0.0 : title_band_px;
  const double bottom_band = (has_scalar && o.fill_scalar && o.colour_bar) ? colour_bar_band_px : 0.0;
  double draw_w = o.width_px - 2 * margin;
  double scale = draw_w / extent_x;
  double draw_h = extent_y * scale;
  const double max_draw_h = o.max_height_px - 2 * margin - top_band - bottom_band;
  if (draw_h > max_draw_h) {
    scale = max_draw_h / extent_y;
    draw_h = max_draw_h;
    draw_w = extent_x * scale;
  }
  const int width = o.width_px;
  const int height = static_cast<int>(std::ceil(draw_h + 2 * margin + top_band + bottom_band));
  Viewport vp;
  vp.scale = scale;
  vp.x0 = box.min.x;
  vp.y0 = box.min.y;
  vp.left = (width - draw_w) / 2;
  vp.top = top_band + margin + draw_h;

  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), &cairo_surface_destroy);
  ContextPtr cr_holder(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* cr = cr_holder.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);

  double lo = 0, hi = 0;
  if (has_scalar) {
    lo = INFINITY, hi = -INFINITY;
    for (double v : d.nodal_scalar)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(lo <= hi)) lo = hi = 0;
  }

  // 1. Fill: one path per colour (material, or scalar band), filled once with the nonzero rule,
  //    so neighbouring triangles of one colour show no antialiasing seams and a mesh of millions
  //    of triangles costs a few fills. The scalar fill uses the triangle's mean value quantised
  //    to scalar_fill_levels bands.
  {
    std::map<int, std::vector<std::size_t>> by_colour;
    for (std::size_t t = 0; t < d.triangles.size(); ++t) {
      const auto& tri = d.triangles[t];
      int key = 0;
      if (has_scalar && o.fill_scalar) {
        const double mean = (d.nodal_scalar[tri[0]] + d.nodal_scalar[tri[1]] + d.nodal_scalar[tri[2]]) / 3.0;
        const double u = hi > lo ? (mean - lo) / (hi - lo) : 0.5;
        key = std::clamp(static_cast<int>(u * scalar_fill_levels), 0, scalar_fill_levels - 1);
      } else {
        key = d.triangle_material.empty() ? 0 : d.triangle_material[t];
      }
      by_colour[key].push_back(t);
    }
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    // A path of millions of triangles exhausts cairo: large meshes are filled in batches, without
    // antialiasing so that batch borders leave no seams.
    const bool batched = d.triangles.size() > fill_batch;
    if (batched) cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (const auto& [key, list] : by_colour) {
      if (has_scalar && o.fill_scalar) set_rgb(cr, scalar_colour((key + 0.5) / scalar_fill_levels));
      else set_rgb(cr, material_colour(key));
      for (std::size_t k = 0; k < list.size(); ++k) {
        const std::size_t t = list[k];
        const auto& tri = d.triangles[t];
        // Counter-clockwise or not, every triangle must wind the same way for the union.
        const bool ccw = orient2d(d.nodes[tri[0]], d.nodes[tri[1]], d.nodes[tri[2]]) >= 0;
        const int b = ccw ? tri[1] : tri[2], c = ccw ? tri[2] : tri[1];
        cairo_move_to(cr, vp.px(d.nodes[tri[0]]), vp.py(d.nodes[tri[0]]));
        cairo_line_to(cr, vp.px(d.nodes[b]), vp.py(d.nodes[b]));
        cairo_line_to(cr, vp.px(d.nodes[c]), vp.py(d.nodes[c]));
        cairo_close_path(cr);
        if ((k + 1) % fill_batch == 0) cairo_fill(cr);
      }
      cairo_fill(cr);
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  }

  // 2. Triangle edges, thinner on dense meshes.
  if (o.draw_edges && !d.triangles.empty()) {
    double total_px = 0;
    for (const auto& tri : d.triangles) total_px += distance(d.nodes[tri[0]], d.nodes[tri[1]]) * scale;
    const double mean_edge_px = total_px / double(d.triangles.size());
    const double width_px = std::max(min_edge_width_px, o.edge_width_px * std::min(1.0, mean_edge_px / dense_mesh_edge_px));
    if (mean_edge_px >= invisible_edge_px) {
      // Each edge once (an interior edge belongs to two triangles), as separate segments: no
      // joins to compute, stroked in batches to keep cairo's path small.
      std::vector<std::uint64_t> edges;
      edges.reserve(d.triangles.size() * 3);
      for (const auto& tri : d.triangles)
        for (int k = 0; k < 3; ++k) {
          const auto a = static_cast<std::uint64_t>(std::min(tri[k], tri[(k + 1) % 3]));
          const auto b = static_cast<std::uint64_t>(std::max(tri[k], tri[(k + 1) % 3]));
          edges.push_back((a << 32) | b);
        }
      std::sort(edges.begin(), edges.end());
      edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
      cairo_set_source_rgb(cr, 0.15, 0.15, 0.20);
      cairo_set_line_width(cr, width_px);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);  // round caps on a million segments cost seconds
      constexpr std::size_t stroke_batch = 20000;
      for (std::size_t i = 0; i < edges.size(); ++i) {
        const Vec2 a = d.nodes[edges[i] >> 32], b = d.nodes[edges[i] & 0xffffffffu];
        cairo_move_to(cr, vp.px(a), vp.py(a));
        cairo_line_to(cr, vp.px(b), vp.py(b));
        if ((i + 1) % stroke_batch == 0 || i + 1 == edges.size()) cairo_stroke(cr);
      }
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    }
  }

  // 3. Isolines.
  if (has_scalar && o.isoline_interval) draw_isolines(cr, d, vp, lo, hi, *o.isoline_interval);

  // 4. Boundary and interface edges on top.
  if (!d.boundary_edges.empty()) {
    for (const auto& [a, b] : d.boundary_edges) {
      cairo_move_to(cr, vp.px(d.nodes[a]), vp.py(d.nodes[a]));
      cairo_line_to(cr, vp.px(d.nodes[b]), vp.py(d.nodes[b]));
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, o.boundary_width_px);
    cairo_stroke(cr);
  }

  // 5. Title and colour bar.
  if (!o.title.empty()) {
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, 18.0);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, o.title.c_str(), &ext);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, std::max(4.0, (width - ext.x_advance) / 2), 25.0);
    cairo_show_text(cr, o.title.c_str());
  }
  if (bottom_band > 0) draw_colour_bar(cr, width * 0.2, height - bottom_band + 8.0, width * 0.6, lo, hi);

  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    throw InputError(name + ": drawing failed: " + cairo_status_to_string(cairo_status(cr)));
  cairo_surface_flush(surface.get());
  std::string png;
  if (cairo_surface_write_to_png_stream(surface.get(), append_to_string, &png) != CAIRO_STATUS_SUCCESS)
    throw InputError(name + ": cairo could not encode the PNG picture");
  return png;
}

void draw_mesh_png(const std::string& path, const MeshDrawing& drawing, const PictureOptions& options) {
  const std::string png = render_mesh_png(drawing, options, path);
  write_file_atomic(path, png);
}

}  // namespace offsetmesh
