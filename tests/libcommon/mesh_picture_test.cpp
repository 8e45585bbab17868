// libcommon/mesh_picture's dense-mesh path (PictureOptions::raster_above_triangles): the pixels it
// fills and inks itself must look like cairo's drawing of the same mesh, leave no gap inside the
// domain however small the triangles, colour nothing outside it, and give the same bytes on every
// run.
#include <gtest/gtest.h>

#include <cairo.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "libcommon/mesh_picture.hpp"

using namespace offsetmesh;

namespace {

// A rectangle [0, 2] x [0, 1] of nx x ny cells, two triangles each, the interior nodes moved by up
// to a quarter cell (a fixed pattern), so that edges run at all angles. Material 1 on the left
// half, 2 on the right.
struct TestMesh {
  std::vector<Vec2> nodes;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> material;
  std::vector<std::pair<int, int>> boundary;
};

TestMesh jittered_rectangle(int nx, int ny) {
  TestMesh m;
  const double hx = 2.0 / nx, hy = 1.0 / ny;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      double x = i * hx, y = j * hy;
      if (i > 0 && i < nx && j > 0 && j < ny) {
        x += 0.25 * hx * std::sin(12.9898 * i + 78.233 * j);
        y += 0.25 * hy * std::cos(39.3468 * i + 11.135 * j);
      }
      m.nodes.push_back({x, y});
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int mat = i < nx / 2 ? 1 : 2;
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.material.push_back(mat);
      m.material.push_back(mat);
    }
  for (int i = 0; i < nx; ++i) m.boundary.push_back({id(i, 0), id(i + 1, 0)}), m.boundary.push_back({id(i, ny), id(i + 1, ny)});
  for (int j = 0; j < ny; ++j) m.boundary.push_back({id(0, j), id(0, j + 1)}), m.boundary.push_back({id(nx, j), id(nx, j + 1)});
  return m;
}

MeshDrawing drawing_of(const TestMesh& m, bool with_boundary) {
  MeshDrawing d;
  d.nodes = m.nodes;
  d.triangles = m.triangles;
  d.triangle_material = m.material;
  if (with_boundary) d.boundary_edges = m.boundary;
  return d;
}

// Decoded RGB pixels of a PNG.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint32_t> rgb;
  std::uint32_t at(int x, int y) const { return rgb[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

Image decode(const std::string& png) {
  struct Reader {
    const std::string* data;
    std::size_t at = 0;
  } reader{&png};
  auto read = [](void* closure, unsigned char* out, unsigned int length) -> cairo_status_t {
    auto* r = static_cast<Reader*>(closure);
    if (r->at + length > r->data->size()) return CAIRO_STATUS_READ_ERROR;
    std::copy_n(r->data->data() + r->at, length, out);
    r->at += length;
    return CAIRO_STATUS_SUCCESS;
  };
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read, &reader);
  Image image;
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  image.width = cairo_image_surface_get_width(s);
  image.height = cairo_image_surface_get_height(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      image.rgb.push_back(reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * stride)[x] & 0xffffffu);
  cairo_surface_destroy(s);
  return image;
}

int channel(std::uint32_t p, int c) { return int((p >> (16 - 8 * c)) & 0xffu); }

// The largest difference of any channel's mean over blocks of `block` x `block` pixels: what an
// eye sees of two pictures at a glance.
double block_mean_difference(const Image& a, const Image& b, int block) {
  double worst = 0;
  for (int y0 = 0; y0 + block <= a.height; y0 += block)
    for (int x0 = 0; x0 + block <= a.width; x0 += block)
      for (int c = 0; c < 3; ++c) {
        double sa = 0, sb = 0;
        for (int y = y0; y < y0 + block; ++y)
          for (int x = x0; x < x0 + block; ++x) sa += channel(a.at(x, y), c), sb += channel(b.at(x, y), c);
        worst = std::max(worst, std::abs(sa - sb) / (block * block));
      }
  return worst;
}

std::uint32_t packed(const std::array<double, 3>& c) {
  auto byte = [](double v) { return std::uint32_t(std::lround(v * 255)); };
  return byte(c[0]) << 16 | byte(c[1]) << 8 | byte(c[2]);
}

bool near_colour(std::uint32_t p, std::uint32_t q) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(channel(p, c) - channel(q, c)) > 1) return false;
  return true;
}

}  // namespace

// Triangles of about 1.4 px (edges inked at ~0.15 px width): the raster path against cairo's
// antialiased fill and strokes of the same mesh. Seen in 8 x 8 pixel blocks, the two pictures
// differ by a few grey levels at most (the fill is the same; the edges' ink differs in where
// inside a pixel it lands and in the overlaps at vertices), and the whole pictures' mean colours
// by less than 2.5 grey levels.
TEST(MeshPictureRaster, LooksLikeCairosDrawing) {
  const TestMesh mesh = jittered_rectangle(240, 120);  // 57,600 triangles on a 400 px picture
  PictureOptions cairo_options;
  cairo_options.width_px = 400;
  cairo_options.title = "raster";
  PictureOptions raster_options = cairo_options;
  raster_options.raster_above_triangles = 0;
  const Image by_cairo = decode(render_mesh_png(drawing_of(mesh, true), cairo_options));
  const Image by_raster = decode(render_mesh_png(drawing_of(mesh, true), raster_options));
  ASSERT_EQ(by_cairo.width, by_raster.width);
  ASSERT_EQ(by_cairo.height, by_raster.height);
  EXPECT_LT(block_mean_difference(by_cairo, by_raster, 8), 8.0);
  double mean_cairo = 0, mean_raster = 0;
  for (std::size_t i = 0; i < by_cairo.rgb.size(); ++i)
    for (int c = 0; c < 3; ++c) mean_cairo += channel(by_cairo.rgb[i], c), mean_raster += channel(by_raster.rgb[i], c);
  EXPECT_NEAR(mean_cairo / double(by_cairo.rgb.size() * 3), mean_raster / double(by_raster.rgb.size() * 3), 2.5);

  // Without edges, the same fill colours as cairo's, to the grey level.
  cairo_options.draw_edges = raster_options.draw_edges = false;
  const Image fill_cairo = decode(render_mesh_png(drawing_of(mesh, true), cairo_options));
  const Image fill_raster = decode(render_mesh_png(drawing_of(mesh, true), raster_options));
  std::size_t differing = 0;
  for (std::size_t i = 0; i < fill_cairo.rgb.size(); ++i) differing += !near_colour(fill_cairo.rgb[i], fill_raster.rgb[i]);
  // Only antialiased pixels differ: along the boundary (drawn 2 px wide on top in both) and the
  // material interface (cairo blends the two fills there).
  EXPECT_LT(double(differing) / double(fill_cairo.rgb.size()), 0.01) << differing << " pixels differ";
}

// Triangles far below a pixel (0.14 px, 180k of them): every pixel whose centre lies inside the
// rectangle takes a material's colour (no pixel left white between triangles), every pixel
// outside stays white, and the two materials split at the middle.
TEST(MeshPictureRaster, SubPixelTrianglesLeaveNoGapAndNoSpill) {
  const TestMesh mesh = jittered_rectangle(600, 150);
  PictureOptions o;
  o.width_px = 200;
  o.margin_fraction = 0.1;
  o.draw_edges = false;
  o.raster_above_triangles = 0;
  const std::string png = render_mesh_png(drawing_of(mesh, false), o);
  const Image image = decode(png);
  // The mesh spans x in [left, left + 160) px, 80 px tall, below a 20 px margin (no title).
  const double margin = 20, scale = 80;
  const std::uint32_t white = 0xffffff, left_colour = packed(material_colour(1)), right_colour = packed(material_colour(2));
  std::size_t gaps = 0, spills = 0, wrong_side = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double cx = x + 0.5 - margin, cy = y + 0.5 - margin;  // centre, from the mesh's top left
      const std::uint32_t p = image.at(x, y);
      const bool inside = cx > 0.01 && cx < 2 * scale - 0.01 && cy > 0.01 && cy < scale - 0.01;
      const bool outside = cx < -0.01 || cx > 2 * scale + 0.01 || cy < -0.01 || cy > scale + 0.01;
      if (outside) spills += p != white;
      if (!inside) continue;
      // Away from the jittered interface column (within a quarter cell of x = 1).
      if (cx < scale - 1) wrong_side += !near_colour(p, left_colour);
      else if (cx > scale + 1) wrong_side += !near_colour(p, right_colour);
      gaps += p == white;
    }
  EXPECT_EQ(gaps, 0u);
  EXPECT_EQ(spills, 0u);
  EXPECT_EQ(wrong_side, 0u);
  EXPECT_EQ(render_mesh_png(drawing_of(mesh, false), o), png);  // the same bytes every run
}

// Isolines on a dense mesh (1 px lines made of 0.5 px pieces, one per triangle crossed): the
// raster path's tent-filtered ink against cairo's antialiased strokes. The same lines in the same
// places: whole-picture mean within half a grey level, 8 x 8 blocks within a few levels.
TEST(MeshPictureRaster, IsolinesLookLikeCairosStrokes) {
  const TestMesh mesh = jittered_rectangle(400, 200);  // 160,000 triangles of about 0.4 px
  std::vector<double> field;
  for (const auto& p : mesh.nodes) field.push_back(std::sin(3 * p.x) + p.y * p.y);
  MeshDrawing d = drawing_of(mesh, true);
  d.nodal_scalar = field;
  PictureOptions cairo_options;
  cairo_options.width_px = 400;
  cairo_options.fill_scalar = false;
  cairo_options.draw_edges = false;  // the isolines alone over the material fill
  cairo_options.isoline_interval = 0.1;
  PictureOptions raster_options = cairo_options;
  raster_options.raster_above_triangles = 0;
  const Image by_cairo = decode(render_mesh_png(d, cairo_options));
  const Image by_raster = decode(render_mesh_png(d, raster_options));
  ASSERT_EQ(by_cairo.rgb.size(), by_raster.rgb.size());
  EXPECT_LT(block_mean_difference(by_cairo, by_raster, 8), 10.0);
  double mean_cairo = 0, mean_raster = 0;
  for (std::size_t i = 0; i < by_cairo.rgb.size(); ++i)
    for (int c = 0; c < 3; ++c) mean_cairo += channel(by_cairo.rgb[i], c), mean_raster += channel(by_raster.rgb[i], c);
  EXPECT_NEAR(mean_cairo / double(by_cairo.rgb.size() * 3), mean_raster / double(by_raster.rgb.size() * 3), 0.5);
}
