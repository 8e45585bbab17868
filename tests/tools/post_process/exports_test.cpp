// Exports read back: MSH 4.1 (by our own reader of its sections and by gmsh reloading it), VTU,
// medit (and FreeFem++ readmesh), and the PNG picture.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "libcommon/atomic_file.hpp"
#include "libcommon/error.hpp"
#include "libcommon/mesh_picture.hpp"
#include "tests/support/test_paths.hpp"
#include "tests/tools/post_process/gmsh_reload.hpp"
#include "tests/tools/post_process/lattice_regions.hpp"
#include "tools/post_process/medit_export.hpp"
#include "tools/post_process/merge_regions.hpp"
#include "tools/post_process/msh_export.hpp"
#include "tools/post_process/rcm_ordering.hpp"
#include "tools/post_process/vtu_export.hpp"

using namespace offsetmesh;

namespace {

constexpr int n = 6;

Grid two_material_grid() {
  Grid g = post_process::merge_region_meshes({test::lattice_region(1, 0, n, n, 1.0 / n, 2 * n + 1, false, true),
                                              test::lattice_region(2, n, 2 * n, n, 1.0 / n, 2 * n + 1, true, false)},
                                             {});
  post_process::reduce_bandwidth(g);
  g.materials = {{1, "steel"}, {2, "copper"}};
  return g;
}

// Section of a text file between "$Name" and "$EndName", as lines.
std::vector<std::string> msh_section(const std::string& text, const std::string& name) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line == "$" + name) inside = true;
    else if (line == "$End" + name) break;
    else if (inside) lines.push_back(line);
  }
  return lines;
}

}  // namespace

TEST(MshExport, SectionsCountsAndPhysicalNames) {
  const Grid g = two_material_grid();
  std::ostringstream out;
  post_process::write_msh(out, g);
  const std::string text = out.str();
  EXPECT_EQ(msh_section(text, "MeshFormat").at(0), "4.1 0 8");
  const auto names = msh_section(text, "PhysicalNames");
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names[0], "4");  // 2 materials + wall + interface
  EXPECT_NE(text.find("2 1 \"steel\""), std::string::npos);
  EXPECT_NE(text.find("2 2 \"copper\""), std::string::npos);
  EXPECT_NE(text.find("\"wall\""), std::string::npos);
  EXPECT_NE(text.find("\"interface\""), std::string::npos);
  std::istringstream nodes_header(msh_section(text, "Nodes").at(0));
  std::size_t blocks, nodes;
  nodes_header >> blocks >> nodes;
  EXPECT_EQ(nodes, g.nodes.size());
  std::istringstream elements_header(msh_section(text, "Elements").at(0));
  std::size_t eblocks, elements;
  elements_header >> eblocks >> elements;
  EXPECT_EQ(elements, g.triangles.size() + g.boundary_edges.size());
}

TEST(MshExport, GmshReloadsWithTheSameCounts) {
  const Grid g = two_material_grid();
  const std::string dir = test::scratch_dir("MshExport.GmshReload");
  post_process::write_msh_file(dir + "/mesh.msh", g);
  const test::GmshCounts counts = test::gmsh_reload(dir + "/mesh.msh", dir);
  ASSERT_TRUE(counts.ok) << counts.log;
  EXPECT_EQ(counts.nodes, g.nodes.size());
  EXPECT_EQ(counts.triangles, g.triangles.size());
  EXPECT_EQ(counts.lines, g.boundary_edges.size());
  EXPECT_EQ(counts.physical_surfaces, 2u);
  EXPECT_EQ(counts.physical_curves, 2u);
}

TEST(VtuExport, CountsCellDataAndPointData) {
  const Grid g = two_material_grid();
  post_process::VtuArray temperature{"temperature", 1, std::vector<double>(g.nodes.size(), 1.5)};
  post_process::VtuArray gradient{"gradient", 2, std::vector<double>(2 * g.triangles.size(), 0.25)};
  std::ostringstream out;
  post_process::write_vtu(out, g, {temperature}, {gradient});
  const std::string text = out.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("NumberOfPoints=\"(\\d+)\" NumberOfCells=\"(\\d+)\"")));
  EXPECT_EQ(std::stoul(m[1]), g.nodes.size());
  EXPECT_EQ(std::stoul(m[2]), g.triangles.size());
  for (const char* name : {"Name=\"material\"", "Name=\"region\"", "Name=\"temperature\"", "Name=\"gradient\"", "Name=\"connectivity\""})
    EXPECT_NE(text.find(name), std::string::npos) << name;
  // The material array holds one id per triangle, each 1 or 2, both present.
  const auto begin = text.find("Name=\"material\"");
  const auto data = text.find('>', begin) + 1;
  std::istringstream values(text.substr(data, text.find("</DataArray>", data) - data));
  std::map<int, std::size_t> per_material;
  int v;
  while (values >> v) ++per_material[v];
  EXPECT_EQ(per_material[1] + per_material[2], g.triangles.size());
  EXPECT_EQ(per_material[1], g.triangles.size() / 2);
  // A wrongly sized array is rejected.
  post_process::VtuArray bad{"bad", 1, {1.0}};
  std::ostringstream sink;
  EXPECT_THROW(post_process::write_vtu(sink, g, {bad}), InputError);
}

TEST(MeditExport, ReadsBackAndFreeFemLoadsIt) {
  const Grid g = two_material_grid();
  const std::string dir = test::scratch_dir("MeditExport.ReadsBack");
  post_process::write_medit_file(dir + "/mesh.mesh", g);
  std::ifstream in(dir + "/mesh.mesh");
  std::string word;
  std::map<std::string, std::size_t> counts;
  while (in >> word) {
    if (word == "Vertices" || word == "Triangles" || word == "Edges") {
      std::size_t count;
      in >> count;
      counts[word] = count;
      const int per_line = word == "Vertices" ? 3 : word == "Triangles" ? 4 : 3;
      double x;
      for (std::size_t k = 0; k < count * per_line; ++k) ASSERT_TRUE(bool(in >> x)) << word;
    }
  }
  EXPECT_EQ(counts["Vertices"], g.nodes.size());
  EXPECT_EQ(counts["Triangles"], g.triangles.size());
  EXPECT_EQ(counts["Edges"], g.boundary_edges.size());

  // FreeFem++ reads it: vertex and triangle counts, and the area.
  const std::string script = dir + "/load.edp";
  write_file_atomic(script, "mesh Th = readmesh(\"" + dir + "/mesh.mesh\");\n"
                            "cout << \"counts \" << Th.nv << \" \" << Th.nt << \" \" << Th.area << endl;\n");
  const std::string log = dir + "/freefem.log";
  ASSERT_EQ(test::run_command("FreeFem++ -nw -v 0 '" + script + "'", log), 0) << read_file_text(log);
  std::smatch m;
  const std::string text = read_file_text(log);
  ASSERT_TRUE(std::regex_search(text, m, std::regex("counts (\\d+) (\\d+) ([0-9.eE+-]+)"))) << text;
  EXPECT_EQ(std::stoul(m[1]), g.nodes.size());
  EXPECT_EQ(std::stoul(m[2]), g.triangles.size());
  EXPECT_NEAR(std::stod(m[3]), 2.0, 1e-9);
}

namespace {
// Width and height from a PNG's IHDR chunk.
std::pair<int, int> png_size(const std::string& png) {
  auto be32 = [&](std::size_t at) {
    return (int(static_cast<unsigned char>(png[at])) << 24) | (int(static_cast<unsigned char>(png[at + 1])) << 16) |
           (int(static_cast<unsigned char>(png[at + 2])) << 8) | int(static_cast<unsigned char>(png[at + 3]));
  };
  return {be32(16), be32(20)};
}
}  // namespace

TEST(MeshPicture, MaterialsAndScalarFieldWithIsolinesRender) {
  const Grid g = two_material_grid();
  std::vector<std::pair<int, int>> edges;
  for (const auto& e : g.boundary_edges) edges.emplace_back(e.a, e.b);
  MeshDrawing d;
  d.nodes = g.nodes;
  d.triangles = g.triangles;
  d.triangle_material = g.triangle_material;
  d.boundary_edges = edges;
  PictureOptions o;
  o.width_px = 400;
  o.title = "two materials";
  const std::string png = render_mesh_png(d, o);
  ASSERT_GT(png.size(), 100u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const auto [w, h] = png_size(png);
  EXPECT_EQ(w, 400);
  // The domain is 2 x 1: the drawing area is about half as tall as wide, plus the title band.
  EXPECT_GT(h, 200);
  EXPECT_LT(h, 300);

  std::vector<double> field;
  for (const auto& p : g.nodes) field.push_back(p.x * p.x + p.y);
  d.nodal_scalar = field;
  o.isoline_interval = 0.25;
  const std::string contours = render_mesh_png(d, o);
  EXPECT_EQ(contours.substr(1, 3), "PNG");
  EXPECT_NE(contours, png);

  const std::string dir = test::scratch_dir("MeshPicture.Render");
  draw_mesh_png(dir + "/mesh.png", d, o);
  EXPECT_EQ(read_file_text(dir + "/mesh.png").substr(1, 3), "PNG");
}

TEST(MeshPicture, InconsistentDrawingIsAnError) {
  const Grid g = two_material_grid();
  std::vector<double> short_field(3, 0.0);
  MeshDrawing d;
  d.nodes = g.nodes;
  d.triangles = g.triangles;
  d.nodal_scalar = short_field;
  EXPECT_THROW(render_mesh_png(d), InputError);
}
