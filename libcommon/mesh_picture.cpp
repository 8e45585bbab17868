#include "libcommon/mesh_picture.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <sstream>
#include <utility>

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
// Isolines: 1 px, near black.
constexpr double isoline_width_px = 1.0;
constexpr std::array<double, 3> isoline_colour{0.05, 0.05, 0.05};
// Colour bands of a filled scalar field: enough that the bands read as a continuous field.
constexpr int scalar_fill_levels = 96;
// Edges shorter than this on the picture are not drawn one by one: the mesh would be solid ink.
constexpr double invisible_edge_px = 0.75;
// Triangles per cairo path when filling.
constexpr std::size_t fill_batch = 200000;
// The built-in rasteriser's sub-pixel grid: vertices are snapped to 1/256 pixel, so that the
// edge tests are exact integer arithmetic and triangles sharing an edge leave no gap.
constexpr int raster_subpixel = 256;
// A thin edge is laid down as pieces of at most this many pixels, each inking the pixel of its
// midpoint with its share of the edge's area (width x length).
constexpr double ink_piece_px = 0.5;
// The share of the edges' summed ink area that their union covers (see PixelRaster::apply_ink).
constexpr double ink_union_share = 0.9;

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

// The dense-mesh path (PictureOptions::raster_above_triangles): triangles are filled and their
// edges inked straight into the image's pixels instead of through cairo paths, where every
// triangle of a million, most far below a pixel, costs cairo a path segment and a span.
//  - Fill: a pixel takes the colour of the triangle that holds its centre (the top-left rule
//    gives a centre on a shared edge to exactly one triangle), which is what cairo's fill without
//    antialiasing draws too.
//  - Edges: each edge adds its ink area (line width x length) to the pixels it crosses, which is
//    the area coverage cairo's antialiased stroke of a sub-pixel-wide line gives; a pixel's ink
//    (less the overlaps at vertices) blends the edge colour over the fill.
class PixelRaster {
 public:
  explicit PixelRaster(cairo_surface_t* surface)
      : data_(cairo_image_surface_get_data(surface)),
        stride_(cairo_image_surface_get_stride(surface)),
        width_(cairo_image_surface_get_width(surface)),
        height_(cairo_image_surface_get_height(surface)) {}

  int width() const { return width_; }
  int height() const { return height_; }
  std::uint32_t& pixel(int x, int y) {
    return reinterpret_cast<std::uint32_t*>(data_ + std::ptrdiff_t(y) * stride_)[x];
  }

  struct Point {
    std::int64_t x, y;  // 1/raster_subpixel pixels
  };
  // Every node maps into the picture; a coordinate that is not finite goes to the corner (the
  // integer arithmetic below must never overflow).
  static Point snap(double px, double py) {
    if (!std::isfinite(px) || !std::isfinite(py)) px = py = 0;
    return {std::llround(px * raster_subpixel), std::llround(py * raster_subpixel)};
  }

  void fill_triangle(Point a, Point b, Point c, std::uint32_t colour) {
    std::int64_t area = cross(a, b, c);
    if (area == 0) return;
    if (area < 0) std::swap(b, c);
    constexpr std::int64_t s = raster_subpixel, half = raster_subpixel / 2;
    // Pixel centres (i + 1/2, j + 1/2) inside the triangle's box.
    auto first_centre = [](std::int64_t lo) { return floor_div(lo - half + s - 1, s); };
    auto last_centre = [](std::int64_t hi) { return floor_div(hi - half, s); };
    const std::int64_t i0 = std::max<std::int64_t>(0, first_centre(std::min({a.x, b.x, c.x})));
    const std::int64_t i1 = std::min<std::int64_t>(width_ - 1, last_centre(std::max({a.x, b.x, c.x})));
    const std::int64_t j0 = std::max<std::int64_t>(0, first_centre(std::min({a.y, b.y, c.y})));
    const std::int64_t j1 = std::min<std::int64_t>(height_ - 1, last_centre(std::max({a.y, b.y, c.y})));
    if (i0 > i1 || j0 > j1) return;
    // Edge functions at the first centre, stepped per pixel; a centre on an edge counts only for
    // a top or left edge (bias 0), so it is filled once.
    const Edge e[3] = {edge(b, c), edge(c, a), edge(a, b)};
    const Point p0{i0 * s + half, j0 * s + half};
    for (std::int64_t j = j0; j <= j1; ++j) {
      const Point p{p0.x, p0.y + (j - j0) * s};
      std::int64_t w0 = e[0].at(p), w1 = e[1].at(p), w2 = e[2].at(p);
      std::uint32_t* row = &pixel(0, int(j));
      for (std::int64_t i = i0; i <= i1; ++i) {
        if (w0 >= e[0].bias && w1 >= e[1].bias && w2 >= e[2].bias) row[i] = colour;
        w0 += e[0].step_x;
        w1 += e[1].step_x;
        w2 += e[2].step_x;
      }
    }
  }

  // Ink of a thin line (width_px < 1) from (ax, ay) to (bx, by), in pixels, into `ink`.
  void add_ink(std::vector<float>& ink, double ax, double ay, double bx, double by, double width_px) const {
    const double dx = bx - ax, dy = by - ay;
    const double length = std::sqrt(dx * dx + dy * dy);
    if (!(length <= width_ + height_)) return;  // not finite, or off the picture (every node maps inside)
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / ink_piece_px)));
    const auto share = static_cast<float>(width_px * length / pieces);
    for (int k = 0; k < pieces; ++k) {
      const double t = (k + 0.5) / pieces;
      const double x = std::floor(ax + dx * t), y = std::floor(ay + dy * t);
      if (x >= 0 && x < width_ && y >= 0 && y < height_)
        ink[std::size_t(y) * std::size_t(width_) + std::size_t(x)] += share;
    }
  }

  // Ink of a 1 px line (an isoline) from (ax, ay) to (bx, by): each piece's length is shared by
  // the four pixels around its midpoint by their overlap with a pixel-wide square there (the
  // tent filter), which is the area a 1 px wide line covers of each pixel.
  void add_line_ink(std::vector<float>& ink, double ax, double ay, double bx, double by) const {
    const double dx = bx - ax, dy = by - ay;
    const double length = std::sqrt(dx * dx + dy * dy);
    if (!(length <= width_ + height_)) return;
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / ink_piece_px)));
    const double share = length / pieces;
    for (int k = 0; k < pieces; ++k) {
      const double t = (k + 0.5) / pieces;
      const double x = ax + dx * t - 0.5, y = ay + dy * t - 0.5;  // from the pixel centres
      const double x0 = std::floor(x), y0 = std::floor(y);
      const double wx = x - x0, wy = y - y0;
      if (!(x0 >= -1 && x0 < width_ && y0 >= -1 && y0 < height_)) continue;
      const int i = static_cast<int>(x0), j = static_cast<int>(y0);
      auto put = [&](int pi, int pj, double w) {
        if (pi >= 0 && pi < width_ && pj >= 0 && pj < height_)
          ink[std::size_t(pj) * std::size_t(width_) + std::size_t(pi)] += static_cast<float>(share * w);
      };
      put(i, j, (1 - wx) * (1 - wy));
      put(i + 1, j, wx * (1 - wy));
      put(i, j + 1, (1 - wx) * wy);
      put(i + 1, j + 1, wx * wy);
    }
  }

  // Blends `colour` over every pixel by its ink. Where edges meet at a vertex their strokes
  // overlap, so cairo's union of them covers less than the sum of their areas: about 10% less on
  // meshes of 0.9-3.7 px edges (the width grows with the edge length, so the share stays), the
  // factor ink_union_share. With it the whole picture's mean colour is within 3 grey levels of
  // cairo's drawing of the same mesh (tests/libcommon/mesh_picture_test.cpp).
  void apply_ink(const std::vector<float>& ink, const std::array<double, 3>& colour, double union_share) {
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const float amount = ink[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
        if (amount <= 0) continue;
        const double a = std::min(1.0, union_share * double(amount));
        std::uint32_t& p = pixel(x, y);
        std::uint32_t out = 0;
        for (int c = 0; c < 3; ++c) {
          const int shift = 16 - 8 * c;
          const double under = double((p >> shift) & 0xffu);
          const double v = under * (1.0 - a) + 255.0 * colour[std::size_t(c)] * a;
          out |= std::uint32_t(std::clamp(static_cast<int>(std::lround(v)), 0, 255)) << shift;
        }
        p = out;
      }
  }

 private:
  struct Edge {
    std::int64_t ax, ay, dx, dy, bias, step_x;
    // Twice the signed area of (a, b, p): >= 0 on the inner side of a positively wound triangle.
    std::int64_t at(Point p) const { return dx * (p.y - ay) - dy * (p.x - ax); }
  };
  static Edge edge(Point a, Point b) {
    const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
    const bool top_left = dy < 0 || (dy == 0 && dx > 0);
    return {a.x, a.y, dx, dy, top_left ? 0 : 1, -dy * raster_subpixel};
  }
  static std::int64_t cross(Point a, Point b, Point c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }
  static std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

  unsigned char* data_;
  int stride_, width_, height_;
};

// The pixel value cairo itself writes for a colour on an RGB24 surface (its own rounding), so
// that raster fills match cairo's exactly.
std::uint32_t cairo_pixel(const std::array<double, 3>& colour) {
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1), &cairo_surface_destroy);
  ContextPtr cr(cairo_create(surface.get()), &cairo_destroy);
  cairo_set_source_rgb(cr.get(), colour[0], colour[1], colour[2]);
  cairo_paint(cr.get());
  cairo_surface_flush(surface.get());
  return *reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(surface.get())) & 0xffffffu;
}

// The isoline pieces (marching triangles), each as seg(a, b) in mesh coordinates: one pass over
// the triangles, per triangle only the levels inside its value range.
template <class Segment>
void isoline_segments(const MeshDrawing& d, double lo, double hi, double interval, Segment&& seg) {
  if (!(interval > 0) || !(hi > lo)) return;
  if ((hi - lo) / interval > max_isolines) interval = (hi - lo) / max_isolines;
  const long first = static_cast<long>(std::ceil(lo / interval));
  const long last = static_cast<long>(std::floor(hi / interval));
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
      if (cuts == 2) seg(cut[0], cut[1]);
    }
  }
}

void draw_isolines(cairo_t* cr, const MeshDrawing& d, const Viewport& vp, double lo, double hi, double interval) {
  cairo_set_source_rgb(cr, isoline_colour[0], isoline_colour[1], isoline_colour[2]);
  cairo_set_line_width(cr, isoline_width_px);
  std::size_t segments = 0;
  constexpr std::size_t stroke_batch = 20000;  // segments per cairo path
  isoline_segments(d, lo, hi, interval, [&](Vec2 a, Vec2 b) {
    cairo_move_to(cr, vp.px(a), vp.py(a));
    cairo_line_to(cr, vp.px(b), vp.py(b));
    if (++segments % stroke_batch == 0) cairo_stroke(cr);
  });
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

namespace {

// The picture's size in pixels and where the mesh lies in it.
struct PictureLayout {
  Viewport vp;
  int width = 0, height = 0;
  double bottom_band = 0;  // the colour bar's band, 0 without one
};

// The extent of the nodes in a triangle or a boundary edge.
BoundingBox drawn_extent(const MeshDrawing& d) {
  BoundingBox box;
  {
    // Each node in a triangle once (a node is in about six).
    std::vector<char> used(d.nodes.size(), 0);
    for (const auto& t : d.triangles) used[std::size_t(t[0])] = used[std::size_t(t[1])] = used[std::size_t(t[2])] = 1;
    for (std::size_t i = 0; i < used.size(); ++i)
      if (used[i]) box.add(d.nodes[i]);
  }
  for (const auto& [a, b] : d.boundary_edges) {
    box.add(d.nodes[a]);
    box.add(d.nodes[b]);
  }
  if (box.empty()) box.add({0, 0}), box.add({1, 1});
  return box;
}

PictureLayout picture_layout(const MeshDrawing& d, const PictureOptions& o) {
  const BoundingBox box = drawn_extent(d);
  const double extent_x = std::max(box.width(), 1e-300), extent_y = std::max(box.height(), 1e-300);
  const bool has_scalar = !d.nodal_scalar.empty();
  const double margin = o.margin_fraction * o.width_px;
  const double top_band = o.title.empty() ? 0.0 : title_band_px;
  PictureLayout layout;
  layout.bottom_band = (has_scalar && o.fill_scalar && o.colour_bar) ? colour_bar_band_px : 0.0;
  double draw_w = o.width_px - 2 * margin;
  double scale = draw_w / extent_x;
  double draw_h = extent_y * scale;
  const double max_draw_h = o.max_height_px - 2 * margin - top_band - layout.bottom_band;
  if (draw_h > max_draw_h) {
    scale = max_draw_h / extent_y;
    draw_h = max_draw_h;
    draw_w = extent_x * scale;
  }
  layout.width = o.width_px;
  layout.height = static_cast<int>(std::ceil(draw_h + 2 * margin + top_band + layout.bottom_band));
  layout.vp.scale = scale;
  layout.vp.x0 = box.min.x;
  layout.vp.y0 = box.min.y;
  layout.vp.left = (layout.width - draw_w) / 2;
  layout.vp.top = top_band + margin + draw_h;
  return layout;
}

// The finite range [lo, hi] of the nodal scalar (0, 0 without one).
std::pair<double, double> scalar_range(const MeshDrawing& d) {
  double lo = 0, hi = 0;
  if (!d.nodal_scalar.empty()) {
    lo = INFINITY, hi = -INFINITY;
    for (double v : d.nodal_scalar)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(lo <= hi)) lo = hi = 0;
  }
  return {lo, hi};
}

// Triangle edges are drawn thinner on dense meshes, and not at all when they would be solid ink.
struct EdgeStyle {
  bool draw = false;
  double width_px = 0;
};

EdgeStyle edge_style(const MeshDrawing& d, const PictureOptions& o, double scale) {
  EdgeStyle style;
  if (o.draw_edges && !d.triangles.empty()) {
    double total_px = 0;
    for (const auto& tri : d.triangles) {
      const Vec2 e = d.nodes[std::size_t(tri[1])] - d.nodes[std::size_t(tri[0])];
      total_px += std::sqrt(e.x * e.x + e.y * e.y) * scale;  // not hypot: 1M calls of it cost 20 ms
    }
    const double mean_edge_px = total_px / double(d.triangles.size());
    style.width_px = std::max(min_edge_width_px, o.edge_width_px * std::min(1.0, mean_edge_px / dense_mesh_edge_px));
    style.draw = mean_edge_px >= invisible_edge_px;
  }
  return style;
}

const std::array<double, 3> edge_colour{0.15, 0.15, 0.20};

// The colour key of a triangle: its material, or its mean value quantised to scalar_fill_levels
// bands; and the colour of a key.
struct TriangleColours {
  const MeshDrawing& d;
  bool by_scalar;
  double lo, hi;
  int key(std::size_t t) const {
    const auto& tri = d.triangles[t];
    if (by_scalar) {
      const double mean = (d.nodal_scalar[tri[0]] + d.nodal_scalar[tri[1]] + d.nodal_scalar[tri[2]]) / 3.0;
      const double u = hi > lo ? (mean - lo) / (hi - lo) : 0.5;
      return std::clamp(static_cast<int>(u * scalar_fill_levels), 0, scalar_fill_levels - 1);
    }
    return d.triangle_material.empty() ? 0 : d.triangle_material[t];
  }
  std::array<double, 3> colour(int key) const {
    return by_scalar ? scalar_colour((key + 0.5) / scalar_fill_levels) : material_colour(key);
  }
};

void raster_fill(PixelRaster& raster, const MeshDrawing& d, const Viewport& vp, const TriangleColours& colours) {
  std::map<int, std::uint32_t> pixel_of_key;
  int last_key = 0;
  std::uint32_t last_pixel = 0;
  bool have_last = false;
  std::vector<PixelRaster::Point> at(d.nodes.size());
  for (std::size_t i = 0; i < d.nodes.size(); ++i) at[i] = PixelRaster::snap(vp.px(d.nodes[i]), vp.py(d.nodes[i]));
  for (std::size_t t = 0; t < d.triangles.size(); ++t) {
    const int key = colours.key(t);
    if (!have_last || key != last_key) {
      auto it = pixel_of_key.find(key);
      if (it == pixel_of_key.end()) it = pixel_of_key.emplace(key, cairo_pixel(colours.colour(key))).first;
      last_key = key, last_pixel = it->second, have_last = true;
    }
    const auto& tri = d.triangles[t];
    raster.fill_triangle(at[std::size_t(tri[0])], at[std::size_t(tri[1])], at[std::size_t(tri[2])], last_pixel);
  }
}

// Every triangle's three edges at half ink: an interior edge, shared by two triangles, gets its
// full ink without a search for the shared ones. (Outer edges get half, under the emphasised
// boundary.)
void raster_edges(PixelRaster& raster, const MeshDrawing& d, const Viewport& vp, double edge_width_px) {
  std::vector<float> ink(std::size_t(raster.width()) * std::size_t(raster.height()), 0.0f);
  for (const auto& tri : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec2 a = d.nodes[std::size_t(tri[k])], b = d.nodes[std::size_t(tri[(k + 1) % 3])];
      raster.add_ink(ink, vp.px(a), vp.py(a), vp.px(b), vp.py(b), 0.5 * edge_width_px);
    }
  raster.apply_ink(ink, edge_colour, ink_union_share);
}

// Dense mesh: fill, edges and isolines into the pixels (PixelRaster), then cairo again for the rest.
void draw_dense(cairo_surface_t* surface, const MeshDrawing& d, const PictureOptions& o, const Viewport& vp,
                const TriangleColours& colours, const EdgeStyle& edges) {
  // 1-2. Fill and edges.
  cairo_surface_flush(surface);
  PixelRaster raster(surface);
  raster_fill(raster, d, vp, colours);
  if (edges.draw) raster_edges(raster, d, vp, edges.width_px);
  // 3. Isolines, also into the pixels (one piece per triangle they cross: on a dense mesh, as
  //    many pieces as triangles across the picture, each below a pixel).
  if (!d.nodal_scalar.empty() && o.isoline_interval) {
    std::vector<float> ink(std::size_t(raster.width()) * std::size_t(raster.height()), 0.0f);
    isoline_segments(d, colours.lo, colours.hi, *o.isoline_interval,
                     [&](Vec2 a, Vec2 b) { raster.add_line_ink(ink, vp.px(a), vp.py(a), vp.px(b), vp.py(b)); });
    raster.apply_ink(ink, isoline_colour, 1.0);
  }
  cairo_surface_mark_dirty(surface);
}

// Fill: one path per colour (material, or scalar band), filled once with the nonzero rule, so
// neighbouring triangles of one colour show no antialiasing seams.
void fill_triangles(cairo_t* cr, const MeshDrawing& d, const Viewport& vp, const TriangleColours& colours) {
  std::map<int, std::vector<std::size_t>> by_colour;
  for (std::size_t t = 0; t < d.triangles.size(); ++t) by_colour[colours.key(t)].push_back(t);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  // A path of millions of triangles exhausts cairo: large meshes are filled in batches, without
  // antialiasing so that batch borders leave no seams.
  const bool batched = d.triangles.size() > fill_batch;
  if (batched) cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (const auto& [key, list] : by_colour) {
    set_rgb(cr, colours.colour(key));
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

// Each edge once (an interior edge belongs to two triangles), as separate segments: no joins to
// compute, stroked in batches to keep cairo's path small.
void stroke_triangle_edges(cairo_t* cr, const MeshDrawing& d, const Viewport& vp, double edge_width_px) {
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
  set_rgb(cr, edge_colour);
  cairo_set_line_width(cr, edge_width_px);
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

void draw_boundary_edges(cairo_t* cr, const MeshDrawing& d, const Viewport& vp, double width_px) {
  if (d.boundary_edges.empty()) return;
  for (const auto& [a, b] : d.boundary_edges) {
    cairo_move_to(cr, vp.px(d.nodes[a]), vp.py(d.nodes[a]));
    cairo_line_to(cr, vp.px(d.nodes[b]), vp.py(d.nodes[b]));
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, width_px);
  cairo_stroke(cr);
}

void draw_title(cairo_t* cr, const std::string& title, int width) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 18.0);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, title.c_str(), &ext);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, std::max(4.0, (width - ext.x_advance) / 2), 25.0);
  cairo_show_text(cr, title.c_str());
}

std::string encode_png(cairo_surface_t* surface, cairo_t* cr, const std::string& name) {
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    throw InputError(name + ": drawing failed: " + cairo_status_to_string(cairo_status(cr)));
  cairo_surface_flush(surface);
  std::string png;
  if (cairo_surface_write_to_png_stream(surface, append_to_string, &png) != CAIRO_STATUS_SUCCESS)
    throw InputError(name + ": cairo could not encode the PNG picture");
  return png;
}

}  // namespace

std::string render_mesh_png(const MeshDrawing& d, const PictureOptions& o, const std::string& name) {
  validate(d, name);
  if (o.width_px < 16 || o.width_px > 20000) throw InputError(name + ": picture width must be 16..20000 pixels");
  const PictureLayout layout = picture_layout(d, o);
  const Viewport& vp = layout.vp;
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height), &cairo_surface_destroy);
  ContextPtr cr_holder(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* cr = cr_holder.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);

  const bool has_scalar = !d.nodal_scalar.empty();
  const auto [lo, hi] = scalar_range(d);
  const EdgeStyle edges = edge_style(d, o, vp.scale);
  const TriangleColours colours{d, has_scalar && o.fill_scalar, lo, hi};
  const bool raster = d.triangles.size() > o.raster_above_triangles;
  if (raster) {
    draw_dense(surface.get(), d, o, vp, colours, edges);  // 1-3. fill, edges, isolines
  } else {
    fill_triangles(cr, d, vp, colours);  // 1. fill
    if (edges.draw) stroke_triangle_edges(cr, d, vp, edges.width_px);  // 2. triangle edges
    if (has_scalar && o.isoline_interval) draw_isolines(cr, d, vp, lo, hi, *o.isoline_interval);  // 3. isolines
  }
  draw_boundary_edges(cr, d, vp, o.boundary_width_px);  // 4. boundary and interface edges on top
  if (!o.title.empty()) draw_title(cr, o.title, layout.width);  // 5. title and colour bar
  if (layout.bottom_band > 0)
    draw_colour_bar(cr, layout.width * 0.2, layout.height - layout.bottom_band + 8.0, layout.width * 0.6, lo, hi);
  return encode_png(surface.get(), cr, name);
}

void draw_mesh_png(const std::string& path, const MeshDrawing& drawing, const PictureOptions& options) {
  const std::string png = render_mesh_png(drawing, options, path);
  write_file_atomic(path, png);
}

}  // namespace offsetmesh
